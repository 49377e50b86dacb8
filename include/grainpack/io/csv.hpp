// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// A packed structure as a CSV particle list, one row per particle:
//   # grainpack particle list; length unit: m; size: volume-equivalent diameter (6 V / pi)^(1/3)
//   id,shape_type,shape,tag,size[m],x[m],y[m],z[m],qw,qx,qy,qz,volume[m^3],surface_area[m^2]
// Lengths are SI metres, as in the World and every other writer of io/, unless the caller asks
// for another unit (CsvOptions), which the header then names. `tag` is the particle's kind or
// class id (World::add). Numbers are the shortest text that reads back as the same double
// (std::to_chars), so a written file reads back exactly; quaternions are body -> world, unit,
// (w, x, y, z). The reader also takes lists without the tag column (tags 0).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/analysis/structure.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/io/detail/files.hpp"
#include "grainpack/structure/packing_statistics.hpp"

namespace grainpack {

/// Options of the CSV particle list.
struct CsvOptions {
  /// Unit label of lengths in the header (the numbers are the structure's, times length_scale).
  /// Keep the default, SI metres, for files that sit next to VTK and mesh output (also metres).
  std::string length_unit = "m";
  /// Factor applied to every length (1000 writes a structure in m as mm). Finite, > 0.
  double length_scale = 1.0;
  /// The size column: volume-equivalent diameter (cheap) or sieve size (a search per distinct
  /// shape, see analysis/sieve_size.hpp).
  SizeMeasure size = SizeMeasure::volume_equivalent_diameter;
  SieveSizeOptions sieve{};
};

/// One row of a particle list.
struct CsvParticle {
  std::size_t id = 0;
  std::size_t shape_type = 0;  ///< index of the shape type in the structure
  std::string shape;           ///< shape_type_name of the type
  std::uint32_t tag = 0;       ///< kind or class id (0 in lists without the tag column)
  double size = 0.0;
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double volume = 0.0;
  double surface_area = 0.0;
};

/// A particle list read back.
struct CsvParticleList {
  std::string length_unit;
  std::string size_measure;  ///< as the header states it
  std::vector<CsvParticle> particles;
};

namespace detail {

inline std::string csv_header(const CsvOptions& options) {
  const std::string& u = options.length_unit;
  std::string out = "# grainpack particle list; length unit: " + u + "; size: " +
                    std::string(name(options.size)) + "\n";
  out += "id,shape_type,shape,tag,size[" + u + "],x[" + u + "],y[" + u + "],z[" + u +
         "],qw,qx,qy,qz,volume[" + u + "^3],surface_area[" + u + "^2]\n";
  return out;
}

inline void check_csv_options(const CsvOptions& options) {
  require_positive("CsvOptions", "length_scale", options.length_scale);
  for (const char c : options.length_unit) {
    if (c == ',' || c == '\n' || c == '\r' || c == '[' || c == ']' || c == ';') {
      throw_invalid("CsvOptions", "length_unit '" + options.length_unit +
                                      "' contains one of , ; [ ] or a line break");
    }
  }
}

}  // namespace detail

/// Writes the particle list of `source` to `out` (see the top of this file for the format).
template <StructureSource Source>
void write_particle_csv(std::ostream& out, const Source& source, const CsvOptions& options = {}) {
  detail::check_csv_options(options);
  const auto view = structure_of(source);
  const ParticleSizes sizes = particle_sizes(view, options.size, options.sieve);
  const double s = options.length_scale;
  std::string text = detail::csv_header(options);
  view.for_each_particle([&](const auto& shape, const ParticleRecord& r) {
    using S = std::remove_cvref_t<decltype(shape)>;
    const Eigen::Quaterniond q = r.pose.orientation.normalized();
    detail::append_number(text, r.id);
    text += ',';
    detail::append_number(text, r.shape_type);
    text += ',';
    text += shape_type_name<S>();
    text += ',';
    detail::append_number(text, std::size_t{r.tag});
    for (const double v : {sizes.size[r.index] * s, r.pose.position.x() * s, r.pose.position.y() * s,
                           r.pose.position.z() * s, q.w(), q.x(), q.y(), q.z(),
                           sizes.volume[r.index] * s * s * s, sizes.surface_area[r.index] * s * s}) {
      text += ',';
      detail::append_number(text, v);
    }
    text += '\n';
    if (text.size() > (1u << 20)) {
      out.write(text.data(), static_cast<std::streamsize>(text.size()));
      text.clear();
    }
  });
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

/// Writes the particle list to the file `path`; std::runtime_error naming the path if it
/// cannot be opened or written.
template <StructureSource Source>
void write_particle_csv(const std::filesystem::path& path, const Source& source,
                        const CsvOptions& options = {}) {
  constexpr std::string_view where = "write_particle_csv";
  std::ofstream out = detail::open_output(where, path);
  write_particle_csv(out, source, options);
  detail::close_output(where, path, out);
}

namespace detail {

/// read_particle_csv on the text of a file; `path` names it in errors.
inline CsvParticleList parse_particle_csv(std::string_view content, const std::filesystem::path& path) {
  constexpr std::string_view where = "read_particle_csv";
  CsvParticleList list;
  std::size_t line_number = 0, begin = 0;
  bool have_columns = false;
  std::size_t tag_column = 0;  // 3 in lists with the tag column, 0 (none) in older ones
  const auto fail = [&](const std::string& what) {
    throw_file_error(where, path, "line " + std::to_string(line_number) + ": " + what);
  };
  std::string_view line;
  while (next_line(content, begin, line, line_number)) {
    if (line.empty()) continue;
    if (line.front() == '#') {
      const auto unit = line.find("length unit: ");
      if (unit != std::string_view::npos) {
        const auto stop = line.find(';', unit);
        list.length_unit = std::string(line.substr(unit + 13, stop == std::string_view::npos ? stop : stop - unit - 13));
      }
      const auto size = line.find("size: ");
      if (size != std::string_view::npos) {
        const auto stop = line.find(" (", size);
        list.size_measure = std::string(line.substr(size + 6, stop == std::string_view::npos ? stop : stop - size - 6));
      }
      continue;
    }
    if (!have_columns) {
      if (line.substr(0, 3) != "id,") fail("expected the column header 'id,shape_type,...'");
      have_columns = true;
      if (line.find(",shape,tag,") != std::string_view::npos) tag_column = 3;
      continue;
    }
    std::vector<std::string_view> fields;
    for (std::size_t start = 0;;) {
      const std::size_t comma = line.find(',', start);
      fields.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    const std::size_t expected = tag_column != 0 ? 14 : 13;
    if (fields.size() != expected) {
      fail(std::to_string(fields.size()) + " fields; expected " + std::to_string(expected));
    }
    CsvParticle p;
    if (!parse_number(fields[0], p.id)) fail("id '" + std::string(fields[0]) + "' is not a count");
    if (!parse_number(fields[1], p.shape_type)) fail("shape_type '" + std::string(fields[1]) + "' is not a count");
    p.shape = std::string(fields[2]);
    if (tag_column != 0) {
      if (!parse_number(fields[tag_column], p.tag)) {
        fail("tag '" + std::string(fields[tag_column]) + "' is not an integer in [0, 4294967295]");
      }
      fields.erase(fields.begin() + static_cast<std::ptrdiff_t>(tag_column));
    }
    // Messages number the fields as the file has them (1-based, the tag column counted).
    const int first = tag_column != 0 ? 5 : 4;  // the size field's number
    const auto field = [&](int k) {
      return "field " + std::to_string(first + k) + " '" + std::string(fields[3 + static_cast<std::size_t>(k)]) + "'";
    };
    double v[10];
    for (int k = 0; k < 10; ++k) {
      if (!parse_number(fields[3 + k], v[k]) || !std::isfinite(v[k])) fail(field(k) + " is not a finite number");
    }
    for (const int k : {0, 8, 9}) {
      if (!(v[k] > 0.0)) fail(field(k) + " is not > 0");
    }
    p.size = v[0];
    p.position = Vec3(v[1], v[2], v[3]);
    p.orientation = Eigen::Quaterniond(v[4], v[5], v[6], v[7]);
    // The writer stores unit quaternions to full precision; 1e-6 also admits 7-digit text from
    // other tools, and a zero or garbage quaternion never reaches a pose as NaN.
    if (!(std::abs(p.orientation.norm() - 1.0) <= 1e-6)) {
      fail("the quaternion (fields " + std::to_string(first + 4) + "-" + std::to_string(first + 7) + ") has norm " +
           to_text(p.orientation.norm()) + "; expected 1");
    }
    p.volume = v[8];
    p.surface_area = v[9];
    list.particles.push_back(std::move(p));
  }
  if (!have_columns) throw_file_error(where, path, "no column header line");
  return list;
}

}  // namespace detail

/// Reads a particle list written by write_particle_csv. Throws std::runtime_error naming the
/// path and line for a file that cannot be read or a malformed row (wrong field count, a number
/// that does not parse or is not finite, a size, volume or area not > 0, a quaternion not of
/// unit norm).
inline CsvParticleList read_particle_csv(const std::filesystem::path& path) {
  return detail::parse_particle_csv(detail::read_file("read_particle_csv", path, false), path);
}

}  // namespace grainpack
