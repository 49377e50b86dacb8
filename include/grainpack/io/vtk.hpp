// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Particle surfaces as VTK XML PolyData (.vtp), the format ParaView and VisIt read natively,
// with per-particle cell data (particle_id, shape_type, tag, volume, equivalent_diameter,
// velocity) on every triangle of a particle, so ParaView can colour or threshold by them; and a
// time series as numbered .vtp files listed in a ParaView Data (.pvd) collection. Units are SI
// (lengths in m, volumes in m^3, velocities in m/s), as in the World and the CSV particle list;
// each file says so in a comment after the XML declaration.
//
// Layout (VTK file formats, "XML File Formats", PolyData): one Piece with Points (Float64 x 3),
// Polys (connectivity and offsets, Int64) and CellData. Encodings: ascii (readable, larger), or
// raw appended binary (header_type UInt64: each array is its byte count then its bytes in the
// machine's byte order, declared in byte_order): the exact bits, read and written without
// number formatting (files are about as large as the ascii ones, whose shortest-form numbers
// are short for the small integers of the connectivity).
// Meshes are tessellated once per distinct shape and placed by each pose; a VtkSeries keeps its
// meshes across frames.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "grainpack/analysis/structure.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/io/detail/files.hpp"
#include "grainpack/io/mesh_files.hpp"

namespace grainpack {

/// How .vtp files store their arrays.
enum class VtkEncoding {
  ascii,         ///< numbers as text (shortest round-trip form)
  raw_appended,  ///< raw binary in an AppendedData section
};

struct VtkOptions {
  /// Element size of the surfaces (curved ones are then scaled to their exact volume, below).
  MeshOptions mesh{};
  VtkEncoding encoding = VtkEncoding::raw_appended;
  /// Curved surfaces (ellipsoids, spheres, host shapes) scaled to enclose their grain's exact
  /// volume, so that ParaView's integrals match the grains; false writes the inscribed mesh
  /// (its vertices on the surface, its volume short by the mesh error). Polytopes are exact.
  bool exact_volume = true;
};

namespace detail {

/// Builds the XML and the appended block of one .vtp file.
class VtpBuilder {
 public:
  explicit VtpBuilder(VtkEncoding encoding) : encoding_(encoding) {}

  template <class T>
  void array(std::string& xml, std::string_view type, std::string_view name, int components,
             const std::vector<T>& values) {
    xml += "<DataArray type=\"";
    xml += type;
    xml += '"';
    if (!name.empty()) {
      xml += " Name=\"";
      xml += name;
      xml += '"';
    }
    if (components > 1) {
      xml += " NumberOfComponents=\"";
      append_number(xml, components);
      xml += '"';
    }
    if (encoding_ == VtkEncoding::ascii) {
      xml += " format=\"ascii\">\n";
      for (std::size_t k = 0; k < values.size(); ++k) {
        if constexpr (std::is_floating_point_v<T>) {
          append_number(xml, static_cast<double>(values[k]));
        } else {
          append_number(xml, static_cast<long long>(values[k]));
        }
        xml += (k + 1) % 12 == 0 || k + 1 == values.size() ? '\n' : ' ';
      }
      xml += "</DataArray>\n";
    } else {
      xml += " format=\"appended\" offset=\"";
      append_number(xml, appended_.size());
      xml += "\"/>\n";
      const std::uint64_t bytes = values.size() * sizeof(T);
      appended_.reserve(appended_.size() + sizeof bytes + bytes);
      appended_.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
      appended_.append(reinterpret_cast<const char*>(values.data()), bytes);
    }
  }

  std::string finish(std::string xml) const {
    if (encoding_ == VtkEncoding::raw_appended) {
      xml.reserve(xml.size() + appended_.size() + 64);
      xml += "<AppendedData encoding=\"raw\">\n_";
      xml += appended_;
      xml += "\n</AppendedData>\n";
    }
    xml += "</VTKFile>\n";
    return xml;
  }

 private:
  VtkEncoding encoding_;
  std::string appended_;
};

/// The file's first comment: units, and what the surfaces' volumes are.
inline std::string vtk_units_comment(bool exact_volume) {
  return std::string("<!-- grainpack particle surfaces; units: SI (length m, volume m^3, velocity m/s); ") +
         (exact_volume ? "every surface encloses its grain's exact volume (curved ones scaled from the inscribed mesh)"
                       : "curved surfaces are inscribed meshes, short of their grain's volume; polytopes exact") +
         "; the cell array 'volume' is each grain's exact volume -->\n";
}

inline std::string_view byte_order() {
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

/// The output mesh of `shape` at MeshOptions' element size. A curved shape's mesh is inscribed,
/// so it encloses less than the grain (5.9% less for a needle at R/4): with `exact_volume` it is
/// scaled about the body origin by (V / V_mesh)^(1/3), which makes the volume exact at no cost
/// in triangles (refining to 0.5% took about 2,400 triangles a sphere, 13,000 a disc).
template <Shape S>
TriangleMesh vtk_mesh(const S& shape, const VtkOptions& options) {
  const double radius = shape.bounding_radius();
  double size = options.mesh.relative_element_size * radius;
  if (Polytope<S> && !options.mesh.refine_polytopes) size = 4.0 * radius;  // edges <= 2 R
  TriangleMesh mesh = tessellate(shape, std::max(size, min_element_size(shape)));
  if constexpr (Polytope<S>) return mesh;
  if (!options.exact_volume) return mesh;
  const double enclosed = enclosed_volume(mesh);
  if (!(enclosed > 0.0)) return mesh;  // a degenerate outline: nothing to scale
  const double scale = std::cbrt(shape.volume() / enclosed);
  for (Vec3& v : mesh.vertices) v *= scale;
  return mesh;
}

/// Output meshes of the shape types `Shapes...`, made once per distinct shape value.
template <Shape... Shapes>
class VtkMeshCache {
 public:
  explicit VtkMeshCache(const VtkOptions& options) : options_(options) {
    require_positive("VtkOptions", "mesh.relative_element_size", options_.mesh.relative_element_size);
  }
  template <class S>
  const TriangleMesh& mesh(const S& shape) {
    auto& meshes = std::get<Meshes<S>>(meshes_).by_shape;
    std::string key = shape_fingerprint(shape);
    const auto it = meshes.find(key);
    if (it != meshes.end()) return it->second;
    return meshes.emplace(std::move(key), vtk_mesh(shape, options_)).first->second;
  }
  const VtkOptions& options() const { return options_; }
  /// Distinct shapes meshed so far, over all types.
  std::size_t size() const {
    return std::apply([](const auto&... m) { return (m.by_shape.size() + ...); }, meshes_);
  }

 private:
  template <class S>
  struct Meshes {
    std::unordered_map<std::string, TriangleMesh> by_shape;
  };
  VtkOptions options_;
  std::tuple<Meshes<Shapes>...> meshes_;
};

/// The .vtp text of a structure's particle surfaces.
template <class View, class Cache>
std::string vtp_text(const View& view, Cache& cache, VtkEncoding encoding) {
  std::vector<double> points;
  std::vector<std::int64_t> connectivity, offsets, particle_id;
  std::vector<std::int32_t> shape_type;
  std::vector<std::uint32_t> tag;
  std::vector<double> volume, diameter, velocity;
  std::size_t point_count = 0, cell_count = 0;  // reserve once: large files, no regrowth
  view.for_each_particle([&](const auto& shape, const ParticleRecord&) {
    const TriangleMesh& body = cache.mesh(shape);
    point_count += body.vertices.size();
    cell_count += body.triangles.size();
  });
  points.reserve(3 * point_count);
  connectivity.reserve(3 * cell_count);
  for (auto* v : {&offsets, &particle_id}) v->reserve(cell_count);
  shape_type.reserve(cell_count);
  tag.reserve(cell_count);
  volume.reserve(cell_count);
  diameter.reserve(cell_count);
  velocity.reserve(3 * cell_count);
  view.for_each_particle([&](const auto& shape, const ParticleRecord& r) {
    const TriangleMesh& body = cache.mesh(shape);
    const auto base = static_cast<std::int64_t>(points.size() / 3);
    const Mat3 rotation = r.pose.orientation.normalized().toRotationMatrix();
    for (const Vec3& p : body.vertices) {
      const Vec3 x = r.pose.position + rotation * p;
      points.insert(points.end(), {x.x(), x.y(), x.z()});
    }
    const double v = shape.volume();
    const double d = std::cbrt(6.0 * v / std::numbers::pi);
    for (const auto& t : body.triangles) {
      for (const int i : t) connectivity.push_back(base + i);
      offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
      particle_id.push_back(static_cast<std::int64_t>(r.id));
      shape_type.push_back(static_cast<std::int32_t>(r.shape_type));
      tag.push_back(r.tag);
      volume.push_back(v);
      diameter.push_back(d);
      velocity.insert(velocity.end(), {r.velocity.x(), r.velocity.y(), r.velocity.z()});
    }
  });
  VtpBuilder builder(encoding);
  std::string xml = "<?xml version=\"1.0\"?>\n";
  xml += vtk_units_comment(cache.options().exact_volume);
  xml += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"";
  xml += byte_order();
  xml += "\" header_type=\"UInt64\">\n<PolyData>\n<Piece NumberOfPoints=\"";
  append_number(xml, points.size() / 3);
  xml += "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"";
  append_number(xml, offsets.size());
  xml += "\">\n<CellData Scalars=\"particle_id\" Vectors=\"velocity\">\n";
  builder.array(xml, "Int64", "particle_id", 1, particle_id);
  builder.array(xml, "Int32", "shape_type", 1, shape_type);
  builder.array(xml, "UInt32", "tag", 1, tag);
  builder.array(xml, "Float64", "volume", 1, volume);
  builder.array(xml, "Float64", "equivalent_diameter", 1, diameter);
  builder.array(xml, "Float64", "velocity", 3, velocity);
  xml += "</CellData>\n<Points>\n";
  builder.array(xml, "Float64", "Points", 3, points);
  xml += "</Points>\n<Polys>\n";
  builder.array(xml, "Int64", "connectivity", 1, connectivity);
  builder.array(xml, "Int64", "offsets", 1, offsets);
  xml += "</Polys>\n</Piece>\n</PolyData>\n";
  return builder.finish(std::move(xml));
}

}  // namespace detail

/// Writes the particle surfaces of `source` to the .vtp file `path`. Throws std::runtime_error
/// naming the path if it cannot be written.
template <StructureSource Source>
void write_vtp(const std::filesystem::path& path, const Source& source, const VtkOptions& options = {}) {
  const auto view = structure_of(source);
  const std::string text = [&]<Shape... Shapes>(const StructureView<Shapes...>& v) {
    detail::VtkMeshCache<Shapes...> cache(options);
    return detail::vtp_text(v, cache, options.encoding);
  }(view);
  detail::write_text_file("write_vtp", path, text, options.encoding == VtkEncoding::raw_appended);
}

/// A time series of particle surfaces for ParaView: `directory`/`base_name`_NNNNNN.vtp per
/// frame and the collection `directory`/`base_name`.pvd, rewritten after each frame so that an
/// interrupted run leaves a valid series. Meshes are cached across frames.
template <Shape... Shapes>
class VtkSeries {
 public:
  /// Creates `directory` if needed. Throws std::invalid_argument for an empty base name or one
  /// with a path separator, std::runtime_error if the directory cannot be created.
  VtkSeries(std::filesystem::path directory, std::string base_name, VtkOptions options = {})
      : directory_(std::move(directory)), base_name_(std::move(base_name)), options_(options),
        cache_(options) {
    if (base_name_.empty() || base_name_.find_first_of("/\\") != std::string::npos) {
      detail::throw_invalid("VtkSeries", "base_name '" + base_name_ + "' must be a non-empty file name");
    }
    std::error_code error;
    std::filesystem::create_directories(directory_, error);
    if (error) detail::throw_file_error("VtkSeries", directory_, "cannot create directory: " + error.message());
  }

  /// Writes the frame of `source` at `time` (finite and greater than the last frame's) and
  /// updates the collection; returns the frame's path.
  template <StructureSource Source>
  std::filesystem::path write(const Source& source, double time) {
    detail::require_finite("VtkSeries::write", "time", time);
    if (!frames_.empty() && !(time > frames_.back().first)) {
      detail::throw_invalid("VtkSeries::write", "time", time, "> the last frame's time " + detail::to_text(frames_.back().first));
    }
    const StructureView<Shapes...> view = structure_of(source);
    std::string number = std::to_string(frames_.size());
    if (number.size() < 6) number.insert(0, 6 - number.size(), '0');
    const std::string file = base_name_ + "_" + number + ".vtp";
    const std::filesystem::path path = directory_ / file;
    detail::write_text_file("VtkSeries::write", path, detail::vtp_text(view, cache_, options_.encoding),
                            options_.encoding == VtkEncoding::raw_appended);
    frames_.emplace_back(time, file);
    write_collection();
    return path;
  }

  /// Path of the .pvd collection (open this one in ParaView).
  std::filesystem::path collection() const { return directory_ / (base_name_ + ".pvd"); }
  /// Frames written so far.
  std::size_t size() const { return frames_.size(); }
  /// Distinct shapes tessellated so far.
  std::size_t meshed_shapes() const { return cache_.size(); }

 private:
  void write_collection() const {
    std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"";
    xml += detail::byte_order();
    xml += "\">\n<Collection>\n";
    for (const auto& [time, file] : frames_) {
      xml += "<DataSet timestep=\"";
      detail::append_number(xml, time);
      xml += "\" group=\"\" part=\"0\" file=\"" + detail::xml_escaped(file) + "\"/>\n";
    }
    xml += "</Collection>\n</VTKFile>\n";
    detail::write_text_file("VtkSeries", collection(), xml, false);
  }

  std::filesystem::path directory_;
  std::string base_name_;
  VtkOptions options_;
  detail::VtkMeshCache<Shapes...> cache_;
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace grainpack
