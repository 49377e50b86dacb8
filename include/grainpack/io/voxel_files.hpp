// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Voxel images (structure/voxel_image.hpp) as files:
// - VTK XML ImageData (.vti), for ParaView: one cell array "label" (UInt32: 0 pore, else 1 +
//   the particle's dense index) and "solid" (UInt8), the grid's origin and spacing in the
//   structure's length unit.
// - A raw array (write_raw_image): the labels as little-endian UInt32, x fastest, in <path>, and
//   a small text header beside it in <path>.txt (dimensions, voxel size, origin, type, byte
//   order, what the values mean), for NumPy (numpy.fromfile(path, '<u4').reshape(nz, ny, nx)),
//   ImageJ/Fiji or ParaView's raw reader.
// - The image format of NIST's VCCTL (the successor of CEMHYD3D): a text header
//     Version: 7.0
//     X_Size: <nx>
//     Y_Size: <ny>
//     Z_Size: <nz>
//     Image_Resolution: <voxel edge in micrometres, two decimals>
//   then one integer per line, x fastest, then y, then z (the loop order of VCCTL's genmic and
//   its readers). The phase image holds VCCTL phase ids (vcctl_phase: 0 porosity, 1 C3S, ...,
//   11 inert, 13 inert aggregate; the ids of VCCTL's vcctl.h); the particle image (.pimg in
//   VCCTL) holds 0 for pore and 1 + the particle's dense index, as genmic writes its particle
//   ids. VCCTL images are cubes of 1 um voxels by default (100^3); any size is written.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "grainpack/detail/validate.hpp"
#include "grainpack/io/detail/files.hpp"
#include "grainpack/io/vtk.hpp"
#include "grainpack/structure/voxel_image.hpp"

namespace grainpack {

/// Phase ids of VCCTL's images (vcctl.h), the ones a packing of grains maps to.
namespace vcctl_phase {
inline constexpr int porosity = 0;
inline constexpr int c3s = 1;   ///< tricalcium silicate, the bulk of a Portland cement clinker
inline constexpr int c2s = 2;
inline constexpr int c3a = 3;
inline constexpr int c4af = 4;
inline constexpr int gypsum = 7;
inline constexpr int inert = 11;
inline constexpr int inert_aggregate = 13;
}  // namespace vcctl_phase

/// Writes `image` as VTK ImageData to `path` (.vti; raw appended binary unless `encoding` is
/// ascii). Throws std::runtime_error naming the path if it cannot be written, and
/// std::invalid_argument if the labels do not match the grid.
inline void write_vti(const std::filesystem::path& path, const PhaseImage& image,
                      VtkEncoding encoding = VtkEncoding::raw_appended) {
  constexpr const char* where = "write_vti";
  detail::require_labels(image, where);
  const VoxelGrid& g = image.grid;
  std::string extent = "0 ";
  detail::append_number(extent, g.count[0]);
  extent += " 0 ";
  detail::append_number(extent, g.count[1]);
  extent += " 0 ";
  detail::append_number(extent, g.count[2]);
  std::string xml = "<?xml version=\"1.0\"?>\n<!-- grainpack voxel image; label: 0 pore, else 1 + particle index -->\n";
  xml += "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"";
  xml += detail::byte_order();
  xml += "\" header_type=\"UInt64\">\n<ImageData WholeExtent=\"" + extent + "\" Origin=\"";
  for (int a = 0; a < 3; ++a) {
    detail::append_number(xml, g.origin[a]);
    xml += a < 2 ? " " : "\" Spacing=\"";
  }
  for (int a = 0; a < 3; ++a) {
    detail::append_number(xml, g.voxel_size);
    xml += a < 2 ? " " : "\">\n";
  }
  xml += "<Piece Extent=\"" + extent + "\">\n<CellData Scalars=\"label\">\n";
  detail::VtpBuilder builder(encoding);
  builder.array(xml, "UInt32", "label", 1, image.label);
  std::vector<std::uint8_t> solid(image.label.size());
  for (std::size_t v = 0; v < solid.size(); ++v) solid[v] = image.label[v] != 0;
  builder.array(xml, "UInt8", "solid", 1, solid);
  xml += "</CellData>\n</Piece>\n</ImageData>\n";
  detail::write_text_file(where, path, builder.finish(std::move(xml)), encoding == VtkEncoding::raw_appended);
}

namespace detail {

inline void write_vcctl_file(const char* where, const std::filesystem::path& path, const PhaseImage& image,
                             double micrometres_per_unit, const std::function<long long(std::uint32_t)>& value_of) {
  require_labels(image, where);
  const VoxelGrid& g = image.grid;
  require_positive(where, "micrometres_per_unit", micrometres_per_unit);
  const double resolution = g.voxel_size * micrometres_per_unit;
  require_positive(where, "voxel edge in micrometres", resolution);
  char number[32];
  std::snprintf(number, sizeof number, "%.2f", resolution);
  std::string text = "Version: 7.0\nX_Size: ";
  append_number(text, g.count[0]);
  text += "\nY_Size: ";
  append_number(text, g.count[1]);
  text += "\nZ_Size: ";
  append_number(text, g.count[2]);
  text += "\nImage_Resolution: ";
  text += number;
  text += '\n';
  text.reserve(text.size() + 3 * image.label.size());
  for (const std::uint32_t label : image.label) {
    append_number(text, value_of(label));
    text += '\n';
  }
  write_text_file(where, path, text, false);
}

}  // namespace detail

/// Writes the VCCTL/CEMHYD3D phase image of `image` (see the top of this file): pore voxels
/// get vcctl_phase::porosity, a particle's voxels `phase_of(particle index)`. `micrometres_per_unit`
/// converts the grid's length unit (1e6 for metres, the World's SI unit). Throws
/// std::invalid_argument for a phase id outside [0, 255], and std::runtime_error naming the
/// path if it cannot be written.
inline void write_vcctl_phase_image(const std::filesystem::path& path, const PhaseImage& image,
                                    const std::function<int(std::size_t)>& phase_of, double micrometres_per_unit = 1e6) {
  constexpr const char* where = "write_vcctl_phase_image";
  detail::write_vcctl_file(where, path, image, micrometres_per_unit, [&](std::uint32_t label) -> long long {
    if (label == 0) return vcctl_phase::porosity;
    const int phase = phase_of(label - 1);
    if (!(phase >= 0 && phase <= 255)) detail::throw_invalid(where, "phase id", phase, "[0, 255]");
    return phase;
  });
}

/// Writes the VCCTL particle image of `image` (0 pore, 1 + the particle's dense index).
inline void write_vcctl_particle_image(const std::filesystem::path& path, const PhaseImage& image,
                                       double micrometres_per_unit = 1e6) {
  detail::write_vcctl_file("write_vcctl_particle_image", path, image, micrometres_per_unit,
                           [](std::uint32_t label) { return static_cast<long long>(label); });
}

/// Writes the labels of `image` as a raw array (see the top of this file) to `path` and its
/// header to `path` + ".txt". Throws std::runtime_error naming a path that cannot be written.
inline void write_raw_image(const std::filesystem::path& path, const PhaseImage& image) {
  constexpr const char* where = "write_raw_image";
  detail::require_labels(image, where);
  const VoxelGrid& g = image.grid;
  std::string bytes;
  bytes.reserve(4 * image.label.size());
  for (const std::uint32_t label : image.label) {
    for (int b = 0; b < 4; ++b) bytes += static_cast<char>((label >> (8 * b)) & 0xffu);
  }
  detail::write_text_file(where, path, bytes, true);
  std::string header = "# grainpack voxel image: " + path.filename().string() + "\nsize_x ";
  detail::append_number(header, g.count[0]);
  header += "\nsize_y ";
  detail::append_number(header, g.count[1]);
  header += "\nsize_z ";
  detail::append_number(header, g.count[2]);
  header += "\nvoxel_size ";
  detail::append_number(header, g.voxel_size);
  header += "\norigin ";
  for (int a = 0; a < 3; ++a) {
    detail::append_number(header, g.origin[a]);
    header += a < 2 ? " " : "\n";
  }
  header += "type uint32\nbyte_order little_endian\norder x_fastest\n"
            "values 0 pore, else 1 + the particle's dense index\n";
  std::filesystem::path header_path = path;
  header_path += ".txt";
  detail::write_text_file(where, header_path, header, false);
}

}  // namespace grainpack
