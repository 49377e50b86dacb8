// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// A plane section of a packed structure as an SVG image, the virtual counterpart of a polished
// section or a tomography slice (He et al. 2015, Figure 7(a): a random section of 1000 cement
// octahedra): every particle the plane cuts is a filled polygon (exact for polytopes; for
// spheres and ellipsoids an inscribed outline of their exact ellipse), clipped to the
// container's section, which is drawn as an outline, with a scale bar.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/analysis/clipping.hpp"
#include "grainpack/analysis/section.hpp"
#include "grainpack/analysis/structure.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/io/detail/files.hpp"

namespace grainpack {

/// Appearance of a section image. Colours are SVG colour strings.
struct SvgOptions {
  double width_px = 800.0;   ///< image width; the height follows the section's aspect ratio
  double margin_px = 24.0;   ///< free border around the section (room for the scale bar)
  std::string background = "#ffffff";
  std::string particle_fill = "#8c8c8c";
  /// Per shape type fill colours, overriding particle_fill for the types listed.
  std::vector<std::string> shape_type_fills{};
  std::string particle_stroke = "#303030";
  double particle_stroke_px = 0.5;
  std::string container_stroke = "#000000";
  double container_stroke_px = 1.5;
  bool scale_bar = true;
  /// Scale bar length in structure units; 0 picks 1, 2 or 5 times a power of ten near a fifth
  /// of the section's width.
  double scale_bar_length = 0.0;
  std::string length_unit = "m";  ///< label of the scale bar
  double length_scale = 1.0;      ///< structure length x length_scale = labelled length
  int outline_vertices = 64;      ///< polygon vertices of an elliptic section
  MeshOptions mesh{.relative_element_size = 1.0 / 16.0};  ///< for shapes drawn from meshes
};

/// What a section image shows.
struct SectionImageSummary {
  std::size_t particles_cut = 0;  ///< polygons drawn (periodic images count)
  double solid_area = 0.0;        ///< their area inside the container's section
  double window_area = 0.0;       ///< area of the container's section
  double area_fraction = 0.0;     ///< solid_area / window_area
};

namespace detail {

/// 1, 2 or 5 times a power of ten, the largest not above `target` (> 0).
inline double nice_length(double target) {
  const double power = std::pow(10.0, std::floor(std::log10(target)));
  for (const double m : {5.0, 2.0, 1.0}) {
    if (m * power <= target) return m * power;
  }
  return power;
}

inline void check_svg_options(const SvgOptions& o) {
  constexpr std::string_view where = "SvgOptions";
  require_positive(where, "width_px", o.width_px);
  require_non_negative(where, "margin_px", o.margin_px);
  if (!(2.0 * o.margin_px < o.width_px)) throw_invalid(where, "margin_px", o.margin_px, "< width_px / 2");
  require_non_negative(where, "particle_stroke_px", o.particle_stroke_px);
  require_non_negative(where, "container_stroke_px", o.container_stroke_px);
  require_non_negative(where, "scale_bar_length", o.scale_bar_length);
  require_positive(where, "length_scale", o.length_scale);
  if (o.outline_vertices < 3) throw_invalid(where, "outline_vertices", o.outline_vertices, ">= 3");
}

}  // namespace detail

/// Writes the section of `source` by `plane` inside `container` (the plane must cut it) as SVG
/// to `out`. Image x runs along the plane frame's u axis, image y against its v axis
/// (plane_frame of analysis/section.hpp), so the picture is the section seen from the side the
/// normal points to. Throws std::invalid_argument if the plane misses the container.
template <StructureSource Source>
SectionImageSummary write_section_svg(std::ostream& out, const Source& source, const SectionPlane& plane,
                                      const Eigen::AlignedBox3d& container, const SvgOptions& options = {}) {
  constexpr std::string_view where = "write_section_svg";
  detail::check_svg_options(options);
  const std::vector<Vec2> window = box_section(container, plane);
  if (window.empty()) detail::throw_invalid(where, "the plane does not cut the container");
  const PlaneFrame frame = plane_frame(plane);
  Vec2 low = window[0], high = window[0];
  for (const Vec2& p : window) low = low.cwiseMin(p), high = high.cwiseMax(p);
  const double scale = (options.width_px - 2.0 * options.margin_px) / (high.x() - low.x());
  const double height_px = (high.y() - low.y()) * scale + 2.0 * options.margin_px;
  const auto px = [&](const Vec2& p, std::string& text) {
    detail::append_number(text, std::round((options.margin_px + (p.x() - low.x()) * scale) * 100.0) / 100.0);
    text += ',';
    detail::append_number(text, std::round((options.margin_px + (high.y() - p.y()) * scale) * 100.0) / 100.0);
  };
  const auto points_attribute = [&](std::span<const Vec2> polygon, std::string& text) {
    text += " points=\"";
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      if (k > 0) text += ' ';
      px(polygon[k], text);
    }
    text += '"';
  };

  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                    "<!-- grainpack section; the scale bar's unit: structure lengths (SI metres for "
                    "a World) times SvgOptions::length_scale = ";
  detail::append_number(svg, options.length_scale);
  svg += " -->\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"";
  detail::append_number(svg, options.width_px);
  svg += "\" height=\"";
  detail::append_number(svg, std::round(height_px * 100.0) / 100.0);
  svg += "\" viewBox=\"0 0 ";
  detail::append_number(svg, options.width_px);
  svg += ' ';
  detail::append_number(svg, std::round(height_px * 100.0) / 100.0);
  svg += "\">\n<title>grainpack section: point (";
  for (int k = 0; k < 3; ++k) {
    if (k > 0) svg += ", ";
    detail::append_number(svg, plane.point[k]);
  }
  svg += "), normal (";
  for (int k = 0; k < 3; ++k) {
    if (k > 0) svg += ", ";
    detail::append_number(svg, frame.normal[k]);
  }
  svg += ")</title>\n<rect width=\"100%\" height=\"100%\" fill=\"" + detail::xml_escaped(options.background) + "\"/>\n";
  svg += "<g id=\"particles\" stroke=\"" + detail::xml_escaped(options.particle_stroke) + "\" stroke-width=\"";
  detail::append_number(svg, options.particle_stroke_px);
  svg += "\" fill=\"" + detail::xml_escaped(options.particle_fill) + "\">\n";

  SectionImageSummary summary;
  summary.window_area = detail::signed_area(window);
  const auto view = structure_of(source);
  mesh_cache_t<decltype(view)> cache(options.mesh);
  detail::CompensatedSum solid;
  view.for_each_particle([&](const auto& shape, const ParticleRecord& r) {
    using S = std::remove_cvref_t<decltype(shape)>;
    const double radius = shape.bounding_radius();
    for_each_periodic_image(view.domain(), r.pose.position, radius, container, [&](const Vec3& shift) {
      const Pose pose{r.pose.position + shift, r.pose.orientation};
      if (!(std::abs(frame.signed_distance(pose.position)) < radius)) return;
      const TriangleMesh* mesh = nullptr;
      if constexpr (!Polytope<S> && !detail::SphereOrEllipsoid<S>) mesh = &cache.mesh(shape);
      const std::optional<ClippedSection> cut =
          clipped_section(shape, pose, plane, window, mesh, options.outline_vertices);
      if (!cut || cut->outline.size() < 3) return;
      ++summary.particles_cut;
      solid.add(cut->area);
      svg += "<polygon class=\"particle\" data-id=\"";
      detail::append_number(svg, r.id);
      svg += '"';
      if (r.shape_type < options.shape_type_fills.size()) {
        svg += " fill=\"" + detail::xml_escaped(options.shape_type_fills[r.shape_type]) + '"';
      }
      points_attribute(cut->outline, svg);
      svg += "/>\n";
    });
  });
  summary.solid_area = solid.value();
  summary.area_fraction = summary.solid_area / summary.window_area;
  svg += "</g>\n<polygon id=\"container\" fill=\"none\" stroke=\"" + detail::xml_escaped(options.container_stroke) +
         "\" stroke-width=\"";
  detail::append_number(svg, options.container_stroke_px);
  svg += '"';
  points_attribute(window, svg);
  svg += "/>\n";

  if (options.scale_bar) {
    const double width = high.x() - low.x();
    const double length = options.scale_bar_length > 0.0
                              ? options.scale_bar_length
                              : detail::nice_length(0.2 * width * options.length_scale) / options.length_scale;
    const double x0 = options.margin_px, y = height_px - 0.4 * options.margin_px;
    const double x1 = x0 + length * scale;
    svg += "<g id=\"scale-bar\" stroke=\"#000000\" stroke-width=\"2\">\n<line x1=\"";
    detail::append_number(svg, x0);
    svg += "\" y1=\"";
    detail::append_number(svg, std::round(y * 100.0) / 100.0);
    svg += "\" x2=\"";
    detail::append_number(svg, std::round(x1 * 100.0) / 100.0);
    svg += "\" y2=\"";
    detail::append_number(svg, std::round(y * 100.0) / 100.0);
    svg += "\"/>\n<text x=\"";
    detail::append_number(svg, std::round((x1 + 6.0) * 100.0) / 100.0);
    svg += "\" y=\"";
    detail::append_number(svg, std::round((y + 4.0) * 100.0) / 100.0);
    svg += "\" stroke=\"none\" fill=\"#000000\" font-family=\"sans-serif\" font-size=\"12\">";
    detail::append_number(svg, length * options.length_scale);
    svg += ' ' + detail::xml_escaped(options.length_unit) + "</text>\n</g>\n";
  }
  svg += "</svg>\n";
  out.write(svg.data(), static_cast<std::streamsize>(svg.size()));
  return summary;
}

/// write_section_svg to the file `path`; std::runtime_error naming the path on failure.
template <StructureSource Source>
SectionImageSummary write_section_svg(const std::filesystem::path& path, const Source& source,
                                      const SectionPlane& plane, const Eigen::AlignedBox3d& container,
                                      const SvgOptions& options = {}) {
  constexpr std::string_view where = "write_section_svg";
  std::ofstream out = detail::open_output(where, path);
  const SectionImageSummary summary = write_section_svg(out, source, plane, container, options);
  detail::close_output(where, path, out);
  return summary;
}

}  // namespace grainpack
