// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/contact/broadphase.hpp"
#include "grainpack/contact/contact.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/contact/plane.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/dem/contact_laws.hpp"
#include "grainpack/dem/material.hpp"
#include "grainpack/dem/rigid_body.hpp"
#include "grainpack/dem/walls.hpp"
#include "grainpack/shapes/concepts.hpp"

namespace grainpack {

/// The contact force law every contact of a World uses.
enum class ContactLawKind {
  hertz_mindlin,          ///< HertzMindlin from the two materials (E, nu, e, mu, mu_r)
  linear_spring_dashpot,  ///< LinearSpringDashpot with WorldDef's stiffnesses and the materials' e, mu, mu_r
};

/// Configuration of a World, an aggregate with defaults: `WorldDef{.gravity = {0, 0, -9.81},
/// .time_step = 1e-6}`. SI units.
struct WorldDef {
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  ///< m/s^2
  /// s; 0 picks 0.2 of the Rayleigh step (Hertz) or 1/50 of the linear contact duration, from the
  /// particles present at the first step(); see World::critical_time_step().
  double time_step = 0.0;
  ContactLawKind contact_law = ContactLawKind::hertz_mindlin;
  double linear_normal_stiffness = 1.0e4;          ///< N/m (linear law only)
  double linear_tangential_stiffness_ratio = 2.0 / 7.0;  ///< k_t / k_n (linear law only)
  bool allow_tension = true;  ///< false clips the normal force at 0 (see HertzMindlin)
  /// Cundall's non-viscous local damping (Cundall 1987; Yade's NewtonIntegrator): each force and
  /// torque component is reduced by damping |F_i| when it drives the motion. In [0, 1); 0 off.
  /// For quasi-static packing only: it is not a physical dissipation, and it resists
  /// rearrangement like a friction (frictionless jams stop lower with it; see the README).
  double local_damping = 0.0;
  /// Periodic axes and their period [lower, upper); non-periodic axes are unbounded (add walls).
  /// Along a periodic axis the period must exceed 4 (1 + neighbor_skin) x the largest bounding
  /// radius, so that a pair touches through one image only.
  BroadphaseDomain domain{};
  /// Verlet skin as a fraction of each particle's bounding radius: candidate pairs are rebuilt
  /// only when a particle has moved more than half of it.
  double neighbor_skin = 0.2;
  /// Blow-up limits: overlap / (smaller volume-equivalent radius), and distance moved in one
  /// step / bounding radius. Beyond either, step() throws std::runtime_error.
  double max_overlap = 0.25;
  double max_step_displacement = 0.5;
  NarrowphaseSettings narrowphase{};
};

/// Particles of one shape type in structure-of-arrays form: hot state first (read every step),
/// then cold properties. World frame; `orientation` is body -> world, body origin at the centroid.
template <Shape S>
struct ParticleSet {
  std::vector<Vec3> position;                     ///< m
  std::vector<Eigen::Quaterniond> orientation;    ///< body -> world
  std::vector<Vec3> velocity;                     ///< m/s
  std::vector<Vec3> angular_velocity;             ///< rad/s, derived from angular_momentum
  std::vector<Vec3> angular_momentum;             ///< kg m^2/s, the integrated variable
  std::vector<Vec3> force;                        ///< N, of the last force evaluation
  std::vector<Vec3> torque;                       ///< N m, about the centroid

  std::vector<S> shape;
  std::vector<double> inverse_mass;               ///< 1/kg
  std::vector<Vec3> inverse_moments;              ///< 1 / principal moments, 1/(kg m^2)
  std::vector<Eigen::Quaterniond> principal_to_body;  ///< principal frame -> body frame
  std::vector<double> bounding_radius;            ///< m
  std::vector<double> contact_radius;             ///< volume-equivalent radius, m (Hertz R, rolling)
  std::vector<std::uint32_t> material;
  std::vector<std::size_t> id;                    ///< the id add() returned

  std::size_t size() const { return position.size(); }
};

/// One contact of the last force evaluation.
struct ContactRecord {
  std::size_t first = 0;    ///< particle id (body A)
  std::size_t second = 0;   ///< particle id (body B), or the wall index when `with_wall`
  bool with_wall = false;
  double overlap = 0.0;     ///< m
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();  ///< from A to B
  Vec3 force = Vec3::Zero();    ///< on B (the wall), N; A receives -force
};

/// Overlaps relative to particle size at one force evaluation (World::overlap_statistics).
struct OverlapStatistics {
  double max_relative = 0.0;   ///< largest overlap / smaller volume-equivalent radius
  double mean_relative = 0.0;  ///< mean of the same over the contacts
  std::size_t contacts = 0;    ///< touching pairs and particle-wall contacts
};

/// A DEM world of rigid convex particles of the shape types `Shapes...`, with walls, gravity and
/// periodic axes; velocity Verlet with the symplectic rotation of rigid_body.hpp.
///
/// Design: one ParticleSet per shape type, so the pair loop is a compile-time loop over type
/// pairs and each pair type calls the narrowphase for exactly its types: a World<Sphere> compiles
/// only the sphere-sphere and sphere-plane paths, never GJK. Any type meeting `Shape` (a host's
/// own) works unchanged. Contacts: hierarchical-grid broadphase with a Verlet skin, then
/// collide() / collide_plane(), then the contact law at the contact point, so non-spherical
/// particles get torques. Ids are given in insertion order across all types.
template <Shape... Shapes>
class World {
  static_assert(sizeof...(Shapes) >= 1, "World needs at least one shape type");
  static constexpr std::size_t type_count = sizeof...(Shapes);
  template <class S>
  static constexpr std::size_t count_of = (std::size_t{std::is_same_v<S, Shapes>} + ...);
  static_assert(((count_of<Shapes> == 1) && ...), "World: each shape type once");

 public:
  /// Index of shape type S in Shapes...
  template <class S>
  static constexpr std::size_t type_index = [] {
    static_assert(count_of<S> == 1, "World: S is not one of the World's shape types");
    std::size_t index = 0, i = 0;
    ((std::is_same_v<S, Shapes> ? (index = i, ++i) : ++i), ...);
    return index;
  }();

  /// A world with the given configuration and materials (id = position in the list).
  explicit World(WorldDef def = {}, std::vector<Material> materials = {Material{}})
      : def_(def), materials_(std::move(materials)) {
    constexpr const char* where = "WorldDef";
    detail::require_finite(where, "gravity.x", def_.gravity.x());
    detail::require_finite(where, "gravity.y", def_.gravity.y());
    detail::require_finite(where, "gravity.z", def_.gravity.z());
    detail::require_non_negative(where, "time_step", def_.time_step);
    detail::require_positive(where, "linear_normal_stiffness", def_.linear_normal_stiffness);
    detail::require_non_negative(where, "linear_tangential_stiffness_ratio",
                                 def_.linear_tangential_stiffness_ratio);
    detail::require_in_range(where, "local_damping", def_.local_damping, 0.0, 0.999);
    detail::require_positive(where, "neighbor_skin", def_.neighbor_skin);
    detail::require_positive(where, "max_overlap", def_.max_overlap);
    detail::require_positive(where, "max_step_displacement", def_.max_step_displacement);
    const auto law = static_cast<unsigned>(def_.contact_law);
    if (law > static_cast<unsigned>(ContactLawKind::linear_spring_dashpot)) {
      detail::throw_invalid(where, "contact_law", static_cast<double>(law), "hertz_mindlin or linear_spring_dashpot");
    }
    const NarrowphaseSettings& np = def_.narrowphase;
    if (static_cast<unsigned>(np.method) > static_cast<unsigned>(NarrowphaseMethod::certified)) {
      detail::throw_invalid(where, "narrowphase.method", static_cast<double>(np.method),
                            "automatic, gjk_epa, mpr or certified");
    }
    detail::require_positive(where, "narrowphase.epa_tolerance", np.epa_tolerance);
    detail::require_positive(where, "narrowphase.mpr_tolerance", np.mpr_tolerance);
    detail::require_positive(where, "narrowphase.dist_tolerance", np.dist_tolerance);
    detail::require_positive(where, "narrowphase.certified_tolerance", np.certified_tolerance);
    if (np.certified_max_calls == 0) detail::throw_invalid(where, "narrowphase.certified_max_calls", 0.0, ">= 1");
    if (np.gjk_max_iterations == 0) detail::throw_invalid(where, "narrowphase.gjk_max_iterations", 0.0, ">= 1");
    if (np.max_support_calls < 2) {
      detail::throw_invalid(where, "narrowphase.max_support_calls", static_cast<double>(np.max_support_calls), ">= 2");
    }
    for (int a = 0; a < 3; ++a) {
      if (def_.domain.periodic[a] && !(std::isfinite(def_.domain.lower[a]) && std::isfinite(def_.domain.upper[a]))) {
        detail::throw_invalid(where, "periodic domain bound", def_.domain.periodic[a] ? def_.domain.lower[a] : 0.0,
                              "finite lower and upper bounds on a periodic axis");
      }
      if (def_.domain.periodic[a] && !(def_.domain.upper[a] > def_.domain.lower[a])) {
        detail::throw_invalid(where, "periodic domain length",
                              def_.domain.upper[a] - def_.domain.lower[a], "> 0");
      }
    }
    if (materials_.empty()) detail::throw_invalid("World", "needs at least one material");
    for (const auto& m : materials_) validate(m);
  }

  // ---- building the scene -------------------------------------------------------------------

  /// Adds a material; returns its id.
  std::uint32_t add_material(const Material& material) {
    validate(material);
    materials_.push_back(material);
    tables_valid_ = false;
    pair_constants_valid_ = false;
    return static_cast<std::uint32_t>(materials_.size() - 1);
  }

  /// Adds a wall; returns its index.
  std::size_t add_wall(const Wall& wall) {
    check_material(wall.material, "add_wall");
    if (!wall.velocity.allFinite()) detail::throw_invalid("World::add_wall", "velocity must be finite");
    (void)Plane::through(wall.plane.normal * wall.plane.offset, wall.plane.normal);  // checks normal
    Wall w = wall;
    w.plane.normal.normalize();
    walls_.push_back(w);
    wall_force_.push_back(Vec3::Zero());
    wall_states_valid_ = false;
    forces_valid_ = false;
    return walls_.size() - 1;
  }
  void add_walls(const std::vector<Wall>& walls) {
    for (const auto& w : walls) add_wall(w);
  }

  /// Adds a particle of `shape` (one of Shapes...) with its centroid at pose.position, made of
  /// `material`; returns its id. Mass and inertia follow from the material density.
  template <class S>
    requires(count_of<std::remove_cvref_t<S>> == 1)
  std::size_t add(S&& shape, const Pose& pose, const Vec3& velocity = Vec3::Zero(),
                  const Vec3& angular_velocity = Vec3::Zero(), std::uint32_t material = 0) {
    using T = std::remove_cvref_t<S>;
    constexpr const char* where = "World::add";
    check_material(material, where);
    if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite() ||
        !(pose.orientation.norm() > 0.0)) {
      detail::throw_invalid(where, "pose must be finite with a non-zero quaternion");
    }
    if (!velocity.allFinite() || !angular_velocity.allFinite()) {
      detail::throw_invalid(where, "velocity and angular_velocity must be finite");
    }
    const double density = materials_[material].density;
    const double volume = detail::require_positive(where, "shape volume", shape.volume());
    const double bounding = detail::require_positive(where, "shape bounding_radius", shape.bounding_radius());
    const PrincipalFrame frame = principal_frame(density * Mat3(shape.unit_density_inertia()));

    auto& set = std::get<type_index<T>>(sets_);
    const Eigen::Quaterniond q = pose.orientation.normalized();
    const Vec3 inverse_moments = frame.moments.cwiseInverse();
    const Eigen::Quaterniond principal = q * frame.principal_to_body;
    set.position.push_back(pose.position);
    set.orientation.push_back(q);
    set.velocity.push_back(velocity);
    set.angular_velocity.push_back(angular_velocity);
    set.angular_momentum.push_back(
        angular_momentum_from_velocity(principal, angular_velocity, inverse_moments));
    set.force.push_back(Vec3::Zero());
    set.torque.push_back(Vec3::Zero());
    set.shape.push_back(std::forward<S>(shape));
    set.inverse_mass.push_back(1.0 / (density * volume));
    set.inverse_moments.push_back(inverse_moments);
    set.principal_to_body.push_back(frame.principal_to_body);
    set.bounding_radius.push_back(bounding);
    set.contact_radius.push_back(std::cbrt(3.0 * volume / (4.0 * std::numbers::pi)));
    set.material.push_back(material);
    const std::size_t id = where_.size();
    set.id.push_back(id);
    where_.push_back({static_cast<std::uint32_t>(type_index<T>),
                      static_cast<std::uint32_t>(set.size() - 1)});
    invalidate_layout();
    return id;
  }

  // ---- stepping -----------------------------------------------------------------------------

  /// Advances `steps` time steps. Throws std::runtime_error naming the particle and the step on
  /// a blow-up (non-finite state, a particle moving more than max_step_displacement of its
  /// bounding radius in one step, or an overlap beyond max_overlap); the state is then that of
  /// the failed step and must not be used as a result.
  void step(std::size_t steps = 1) {
    prepare();
    const double dt = time_step_;
    const double h = 0.5 * dt;
    for (std::size_t s = 0; s < steps; ++s) {
      const std::size_t this_step = step_count_ + 1;
      for_each_type([&](auto type) { kick_and_drift(std::get<type()>(sets_), h, dt); });
      for (auto& w : walls_) w.plane.offset += w.plane.normal.dot(w.velocity) * dt;
      if (needs_rebuild_) rebuild_neighbors();
      compute_forces(this_step);
      for_each_type([&](auto type) { final_kick(std::get<type()>(sets_), h, dt, this_step); });
      step_count_ = this_step;
      time_ += dt;
    }
  }

  // ---- state --------------------------------------------------------------------------------

  template <class S>
  const ParticleSet<S>& particles() const {
    return std::get<type_index<S>>(sets_);
  }
  std::size_t size() const { return where_.size(); }
  Pose pose(std::size_t id) const {
    Pose p;
    visit(id, [&](const auto& set, std::size_t i) { p = Pose{set.position[i], set.orientation[i]}; });
    return p;
  }
  Vec3 velocity(std::size_t id) const {
    Vec3 v;
    visit(id, [&](const auto& set, std::size_t i) { v = set.velocity[i]; });
    return v;
  }
  Vec3 angular_velocity(std::size_t id) const {
    Vec3 w;
    visit(id, [&](const auto& set, std::size_t i) { w = set.angular_velocity[i]; });
    return w;
  }
  /// Net force and torque of the last force evaluation (gravity, contacts, damping).
  Vec3 force(std::size_t id) const {
    Vec3 f;
    visit(id, [&](const auto& set, std::size_t i) { f = set.force[i]; });
    return f;
  }
  double mass(std::size_t id) const {
    double m = 0.0;
    visit(id, [&](const auto& set, std::size_t i) { m = 1.0 / set.inverse_mass[i]; });
    return m;
  }
  void set_velocity(std::size_t id, const Vec3& v) {
    if (!v.allFinite()) detail::throw_invalid("World::set_velocity", "velocity must be finite");
    visit_mutable(id, [&](auto& set, std::size_t i) { set.velocity[i] = v; });
    forces_valid_ = false;
  }
  void set_angular_velocity(std::size_t id, const Vec3& w) {
    if (!w.allFinite()) detail::throw_invalid("World::set_angular_velocity", "must be finite");
    visit_mutable(id, [&](auto& set, std::size_t i) {
      set.angular_velocity[i] = w;
      set.angular_momentum[i] = angular_momentum_from_velocity(
          set.orientation[i] * set.principal_to_body[i], w, set.inverse_moments[i]);
    });
    forces_valid_ = false;
  }
  void set_pose(std::size_t id, const Pose& p) {
    if (!p.position.allFinite() || !(p.orientation.norm() > 0.0)) {
      detail::throw_invalid("World::set_pose", "pose must be finite with a non-zero quaternion");
    }
    visit_mutable(id, [&](auto& set, std::size_t i) {
      set.position[i] = p.position;
      set.orientation[i] = p.orientation.normalized();
      // Keep the angular velocity; the world angular momentum follows the new orientation.
      set.angular_momentum[i] = angular_momentum_from_velocity(
          set.orientation[i] * set.principal_to_body[i], set.angular_velocity[i], set.inverse_moments[i]);
    });
    invalidate_layout();
  }

  const WorldDef& def() const { return def_; }
  const std::vector<Material>& materials() const { return materials_; }
  const std::vector<Wall>& walls() const { return walls_; }
  /// Force the particles exerted on wall `index` in the last force evaluation, N.
  Vec3 wall_force(std::size_t index) const { return wall_force_.at(index); }
  /// Moves a wall (e.g. to start or stop a piston).
  void set_wall_velocity(std::size_t index, const Vec3& velocity) {
    if (index >= walls_.size()) {
      detail::throw_invalid("World::set_wall_velocity", "wall index", static_cast<double>(index),
                            "< " + std::to_string(walls_.size()));
    }
    if (!velocity.allFinite()) detail::throw_invalid("World::set_wall_velocity", "must be finite");
    walls_[index].velocity = velocity;
    forces_valid_ = false;
  }

  double time() const { return time_; }
  std::size_t step_count() const { return step_count_; }
  /// The step in use (resolved from WorldDef::time_step = 0 at the first step()).
  double time_step() const { return time_step_ > 0.0 ? time_step_ : resolve_time_step(); }

  /// Stability bound of the stiffest contact: Hertz, the smallest Rayleigh step
  /// (rayleigh_time_step) over the particles; linear, linear_critical_time_step for the smallest
  /// pair mass m_min/2 and the largest damping ratio. +infinity with no particles.
  double critical_time_step() const {
    double smallest = std::numeric_limits<double>::infinity();
    if (def_.contact_law == ContactLawKind::hertz_mindlin) {
      for_each_type([&](auto type) {
        const auto& set = std::get<type()>(sets_);
        for (std::size_t i = 0; i < set.size(); ++i) {
          const Material& m = materials_[set.material[i]];
          smallest = std::min(smallest, rayleigh_time_step(set.contact_radius[i], m.density,
                                                           shear_modulus(m), m.poisson_ratio));
        }
      });
    } else {
      const double m_min = smallest_mass();
      if (std::isfinite(m_min)) {
        smallest = linear_critical_time_step(0.5 * m_min, def_.linear_normal_stiffness,
                                             largest_damping_ratio());
      }
    }
    return smallest;
  }

  /// Kinetic energy, translational + rotational, J.
  double kinetic_energy() const {
    double energy = 0.0;
    for_each_type([&](auto type) {
      const auto& set = std::get<type()>(sets_);
      for (std::size_t i = 0; i < set.size(); ++i) {
        energy += 0.5 * set.velocity[i].squaredNorm() / set.inverse_mass[i] +
                  0.5 * set.angular_momentum[i].dot(set.angular_velocity[i]);
      }
    });
    return energy;
  }
  /// Rotational part of kinetic_energy(), J.
  double rotational_kinetic_energy() const {
    double energy = 0.0;
    for_each_type([&](auto type) {
      const auto& set = std::get<type()>(sets_);
      for (std::size_t i = 0; i < set.size(); ++i) {
        energy += 0.5 * set.angular_momentum[i].dot(set.angular_velocity[i]);
      }
    });
    return energy;
  }
  /// Energy stored in the contact springs at the last force evaluation, J.
  double elastic_energy() const { return elastic_energy_; }
  /// -sum m g . x, J (zero level at the origin).
  double gravitational_energy() const {
    double energy = 0.0;
    for_each_type([&](auto type) {
      const auto& set = std::get<type()>(sets_);
      for (std::size_t i = 0; i < set.size(); ++i) {
        energy -= def_.gravity.dot(set.position[i]) / set.inverse_mass[i];
      }
    });
    return energy;
  }

  /// Number of touching pairs and particle-wall contacts at the last force evaluation.
  std::size_t contact_count() const { return contact_count_; }
  /// Narrowphase queries that did not converge, since creation. None is applied: each was
  /// answered by the other argument order, or the step stopped with an error.
  std::size_t narrowphase_failures() const { return narrowphase_failures_; }
  /// Number of candidate-pair rebuilds since creation.
  std::size_t neighbor_rebuilds() const { return neighbor_rebuilds_; }
  /// Number of candidate pairs (within the skin at the last rebuild) the narrowphase visits per
  /// force evaluation: a cost measure beside contact_count().
  std::size_t candidate_pair_count() const {
    std::size_t count = 0;
    for (const auto& list : pairs_) count += list.size();
    return count;
  }

  /// Overlaps of the last force evaluation relative to the particle size: overlap / the smaller
  /// volume-equivalent radius of the pair (the particle's own for a wall), as max_overlap.
  OverlapStatistics overlap_statistics() const {
    OverlapStatistics out;
    double sum = 0.0;
    const auto add = [&](double relative) {
      out.max_relative = std::max(out.max_relative, relative);
      sum += relative;
      ++out.contacts;
    };
    for_each_type_pair([&](auto ta, auto tb) {
      const auto& a = std::get<ta()>(sets_);
      const auto& b = std::get<tb()>(sets_);
      for (const auto& e : pairs_[ta() * type_count + tb()]) {
        if (e.touching) add(e.overlap / std::min(a.contact_radius[e.a], b.contact_radius[e.b]));
      }
    });
    for_each_type([&](auto type) {
      const auto& set = std::get<type()>(sets_);
      const auto& states = wall_states_[type()];
      for (std::size_t k = 0; k < states.size(); ++k) {
        if (states[k].touching) add(states[k].overlap / set.contact_radius[k / walls_.size()]);
      }
    });
    if (out.contacts > 0) out.mean_relative = sum / static_cast<double>(out.contacts);
    return out;
  }

  // ---- container motion -----------------------------------------------------------------------

  /// Maps the scene by the affine deformation x -> centre + scale (x - centre), per axis:
  /// particle centroids, wall planes and the periodic domain, as a container that shrinks
  /// (scale < 1) with the particles following homogeneously (the concurrent compaction of He et
  /// al. 2015; the box compression of Lubachevsky & Stillinger 1990, J. Stat. Phys. 60:561).
  /// Velocities, orientations and the forces of the last evaluation are kept: the next step
  /// starts from them, an error of the order of the strain per call. Throws
  /// std::invalid_argument unless every scale is finite and > 0 and each periodic length stays
  /// above 4 (1 + neighbor_skin) times the largest bounding radius.
  void deform(const Vec3& centre, const Vec3& scale) {
    constexpr const char* where = "World::deform";
    if (!centre.allFinite()) detail::throw_invalid(where, "centre must be finite");
    for (int a = 0; a < 3; ++a) detail::require_positive(where, "scale", scale[a]);
    double largest = 0.0;
    for_each_type([&](auto type) {
      for (double r : std::get<type()>(sets_).bounding_radius) largest = std::max(largest, r);
    });
    BroadphaseDomain domain = def_.domain;
    for (int a = 0; a < 3; ++a) {
      domain.lower[a] = centre[a] + scale[a] * (domain.lower[a] - centre[a]);
      domain.upper[a] = centre[a] + scale[a] * (domain.upper[a] - centre[a]);
      const double period = domain.upper[a] - domain.lower[a];
      if (def_.domain.periodic[a] && !(period > 4.0 * (1.0 + def_.neighbor_skin) * largest)) {
        detail::throw_invalid(where, "periodic length after the deformation", period,
                              "> 4 (1 + neighbor_skin) x the largest bounding radius = " +
                                  detail::to_text(4.0 * (1.0 + def_.neighbor_skin) * largest));
      }
    }
    def_.domain = domain;
    const auto map = [&](Vec3& x) { x = centre + scale.cwiseProduct(x - centre); };
    for_each_type([&](auto type) {
      for (Vec3& x : std::get<type()>(sets_).position) map(x);
      for (Vec3& x : reference_[type()]) map(x);  // the skin test measures non-affine motion
    });
    // n . x = o becomes m . x' = o' with m along scale^-1 n (points map, normals co-map).
    for (Wall& w : walls_) {
      const Vec3 m = w.plane.normal.cwiseQuotient(scale);
      const double length = m.norm();
      w.plane.offset = m.dot(centre) / length + (w.plane.offset - w.plane.normal.dot(centre)) / length;
      w.plane.normal = m / length;
    }
    // A pair outside the skin at the last rebuild, D >= (1 + skin)(r_i + r_j), may still be
    // reached after a contraction S: it stays apart while S (1 + skin) - skin / 2 >= 1.
    contraction_since_rebuild_ *= std::min({scale.x(), scale.y(), scale.z(), 1.0});
    const double skin = def_.neighbor_skin;
    if (contraction_since_rebuild_ * (1.0 + skin) - 0.5 * skin < 1.0) needs_rebuild_ = true;
  }

  // ---- checkpoints ----------------------------------------------------------------------------

  /// Hands every member of the dynamic state to `archive(member)` in a fixed order: particles,
  /// contact history, walls, the periodic domain, time, step and counters (io/checkpoint.hpp
  /// writes them). Scratch buffers are left out: they are rebuilt identically from the state.
  /// The rest of the configuration (WorldDef, materials) is the caller's to store.
  template <class Archive>
  void save_state(Archive& archive) const {
    visit_state(*this, archive);
  }
  /// The inverse of save_state, into a World constructed with the same WorldDef and materials:
  /// stepping on gives, bit for bit, what the saved world would have given.
  template <class Archive>
  void load_state(Archive& archive) {
    visit_state(*this, archive);
    check_loaded_state(archive);
    tables_valid_ = false;  // pure functions of the materials, rebuilt at the next step
    pair_constants_valid_ = false;  // and of the pair lists
  }

  /// The contacts of the last force evaluation.
  std::vector<ContactRecord> contacts() const {
    std::vector<ContactRecord> out;
    out.reserve(contact_count_);
    for_each_type_pair([&](auto ta, auto tb) {
      const auto& a = std::get<ta()>(sets_);
      const auto& b = std::get<tb()>(sets_);
      for (const auto& e : pairs_[ta() * type_count + tb()]) {
        if (!e.touching) continue;
        out.push_back({a.id[e.a], b.id[e.b], false, e.overlap, e.point, e.normal, e.force});
      }
    });
    for_each_type([&](auto type) {
      const auto& set = std::get<type()>(sets_);
      const auto& states = wall_states_[type()];
      for (std::size_t k = 0; k < states.size(); ++k) {
        if (!states[k].touching) continue;
        const std::size_t i = k / walls_.size(), w = k % walls_.size();
        out.push_back({set.id[i], w, true, states[k].overlap, states[k].point, states[k].normal,
                       states[k].force});
      }
    });
    return out;
  }

 private:
  /// save_state / load_state for World and const World; the archive reads or writes.
  template <class Self, class Archive>
  static void visit_state(Self& self, Archive& ar) {
    for_each_type([&](auto type) {
      auto& set = std::get<type()>(self.sets_);
      ar(set.position), ar(set.orientation), ar(set.velocity), ar(set.angular_velocity);
      ar(set.angular_momentum), ar(set.force), ar(set.torque);
      ar.shapes(set.shape);
      ar(set.inverse_mass), ar(set.inverse_moments), ar(set.principal_to_body);
      ar(set.bounding_radius), ar(set.contact_radius), ar(set.material), ar(set.id);
      ar.check_sizes(set.size(), {set.orientation.size(), set.velocity.size(),
                                  set.angular_velocity.size(), set.angular_momentum.size(),
                                  set.force.size(), set.torque.size(), set.shape.size(),
                                  set.inverse_mass.size(), set.inverse_moments.size(),
                                  set.principal_to_body.size(), set.bounding_radius.size(),
                                  set.contact_radius.size(), set.material.size(), set.id.size()});
    });
    ar.sequence(self.where_, [&](auto& at) { ar(at.type), ar(at.index); });
    for (auto& list : self.pairs_) {
      ar.sequence(list, [&](auto& e) {
        ar(e.a), ar(e.b), ar(e.touching), ar(e.overlap), ar(e.history), ar(e.point), ar(e.normal),
            ar(e.force);
      });
    }
    for (auto& list : self.wall_states_) {
      ar.sequence(list, [&](auto& e) {
        ar(e.touching), ar(e.overlap), ar(e.history), ar(e.point), ar(e.normal), ar(e.force);
      });
    }
    for (auto& list : self.reference_) ar(list);
    ar.sequence(self.walls_, [&](auto& w) {
      ar(w.plane.normal), ar(w.plane.offset), ar(w.velocity), ar(w.material);
    });
    ar(self.wall_force_);
    ar(self.def_.domain.lower), ar(self.def_.domain.upper);
    for (auto& periodic : self.def_.domain.periodic) ar(periodic);
    ar(self.wall_state_walls_), ar(self.time_step_), ar(self.time_), ar(self.step_count_);
    ar(self.elastic_energy_), ar(self.contact_count_), ar(self.narrowphase_failures_);
    ar(self.neighbor_rebuilds_), ar(self.contraction_since_rebuild_);
    ar(self.wall_states_valid_), ar(self.needs_rebuild_), ar(self.forces_valid_);
  }

  /// The loaded tables agree with each other, so that stepping never indexes out of range: a
  /// damaged or forged file that passed the checksum fails here (archive.fail names the file).
  template <class Archive>
  void check_loaded_state(Archive& ar) const {
    std::array<std::size_t, type_count> sizes{};
    for_each_type([&](auto type) { sizes[type()] = std::get<type()>(sets_).size(); });
    std::size_t total = 0;
    for (const std::size_t n : sizes) total += n;
    if (where_.size() != total) ar.fail("World state: the id table does not list every particle");
    for (std::size_t id = 0; id < where_.size(); ++id) {
      const Location at = where_[id];
      bool consistent = false;
      for_each_type([&](auto type) {
        if (at.type == type() && at.index < sizes[type()]) {
          consistent = std::get<type()>(sets_).id[at.index] == id;
        }
      });
      if (!consistent) ar.fail("World state: particle id " + std::to_string(id) + " has an invalid location");
    }
    for (std::size_t ta = 0; ta < type_count; ++ta) {
      for (std::size_t tb = 0; tb < type_count; ++tb) {
        const auto& list = pairs_[ta * type_count + tb];
        if (ta > tb && !list.empty()) ar.fail("World state: a pair list below the type diagonal is not empty");
        for (std::size_t k = 0; k < list.size(); ++k) {
          if (list[k].a >= sizes[ta] || list[k].b >= sizes[tb]) ar.fail("World state: a pair index is out of range");
          if (k > 0 && !(std::pair(list[k - 1].a, list[k - 1].b) < std::pair(list[k].a, list[k].b))) {
            ar.fail("World state: a pair list is not sorted");
          }
        }
      }
      if (wall_states_valid_ && wall_states_[ta].size() != sizes[ta] * walls_.size()) {
        ar.fail("World state: the wall contact table does not match the walls and particles");
      }
      if (!needs_rebuild_ && reference_[ta].size() != sizes[ta]) {
        ar.fail("World state: the neighbour reference positions do not match the particles");
      }
    }
    if (wall_force_.size() != walls_.size()) ar.fail("World state: the wall force table does not match the walls");
    for (const Wall& w : walls_) {
      if (w.material >= materials_.size()) ar.fail("World state: a wall's material is out of range");
      if (!(w.plane.normal.allFinite() && std::abs(w.plane.normal.norm() - 1.0) < 1e-9 &&
            std::isfinite(w.plane.offset) && w.velocity.allFinite())) {
        ar.fail("World state: a wall is not a finite plane with a unit normal and a finite velocity");
      }
    }
    if (!(time_step_ == 0.0 || (time_step_ > 0.0 && std::isfinite(time_step_))) || !std::isfinite(time_)) {
      ar.fail("World state: the time step or the time is not finite");
    }
  }

  struct PairState {
    std::uint32_t a = 0, b = 0;  // local indices in the two types
    bool touching = false;
    PairHint hint{};  // narrowphase speed only, not in checkpoints; in the padding before overlap
    double overlap = 0.0;
    Vec3 history = Vec3::Zero();
    Vec3 point = Vec3::Zero(), normal = Vec3::UnitX(), force = Vec3::Zero();
    // Not touching means a zero history (every path that clears `touching` zeroes it), so the
    // many slots that were apart already (most candidates, most particle-wall slots) are only read.
    void separate() {
      if (touching) {
        touching = false;
        history.setZero();
      }
    }
  };
  /// Per candidate pair, what the law needs that does not change while the pair exists (the
  /// same expressions the law would evaluate per step). Scratch: rebuilt from the state.
  struct PairConstants {
    double effective_mass = 0.0;     // m* = 1 / (1/mA + 1/mB)
    double effective_radius = 0.0;   // R* from the volume-equivalent radii
    double effective_inertia = 0.0;  // I* from the smallest principal moments
    detail::HertzPairTerms hertz{};
    std::uint32_t law = 0;           // index into hertz_ / linear_
  };
  struct WallState {
    bool touching = false;
    double overlap = 0.0;
    Vec3 history = Vec3::Zero();
    Vec3 point = Vec3::Zero(), normal = Vec3::UnitX(), force = Vec3::Zero();
    // Not touching means a zero history (every path that clears `touching` zeroes it), so the
    // many slots that were apart already (most candidates, most particle-wall slots) are only read.
    void separate() {
      if (touching) {
        touching = false;
        history.setZero();
      }
    }
  };
  struct Location {
    std::uint32_t type, index;
  };

  // ---- compile-time loops ---------------------------------------------------------------------

  template <class F>
  static void for_each_type(F&& f) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (f(std::integral_constant<std::size_t, I>{}), ...);
    }(std::make_index_sequence<type_count>{});
  }
  template <class F>
  static void for_each_type_pair(F&& f) {
    for_each_type([&](auto ta) {
      for_each_type([&](auto tb) {
        if constexpr (ta() <= tb()) f(ta, tb);
      });
    });
  }
  /// Calls f(set, local index) for particle `id`; Self is World or const World.
  template <class Self, class F>
  static void visit_in(Self& self, std::size_t id, F&& f) {
    if (id >= self.where_.size()) {
      detail::throw_invalid("World", "particle id", static_cast<double>(id),
                            "< " + std::to_string(self.where_.size()));
    }
    const Location at = self.where_[id];
    for_each_type([&](auto type) {
      if (type() == at.type) f(std::get<type()>(self.sets_), std::size_t{at.index});
    });
  }
  template <class F>
  void visit(std::size_t id, F&& f) const {
    visit_in(*this, id, f);
  }
  template <class F>
  void visit_mutable(std::size_t id, F&& f) {
    visit_in(*this, id, f);
  }

  // ---- bookkeeping --------------------------------------------------------------------------

  void check_material(std::uint32_t material, const char* where) const {
    if (material >= materials_.size()) {
      detail::throw_invalid(where, "material", material,
                            "< " + std::to_string(materials_.size()) + " (the material count)");
    }
  }
  void invalidate_layout() {
    needs_rebuild_ = true;
    wall_states_valid_ = false;
    forces_valid_ = false;
  }
  double smallest_mass() const {
    double m = std::numeric_limits<double>::infinity();
    for_each_type([&](auto type) {
      const auto& set = std::get<type()>(sets_);
      for (double inv : set.inverse_mass) m = std::min(m, 1.0 / inv);
    });
    return m;
  }
  double largest_damping_ratio() const {
    double zeta = 0.0;
    for (const auto& a : materials_) {
      for (const auto& b : materials_) {
        zeta = std::max(zeta, restitution_damping_ratio(combine(a, b).restitution));
      }
    }
    return zeta;
  }
  double resolve_time_step() const {
    if (def_.time_step > 0.0) return def_.time_step;
    if (def_.contact_law == ContactLawKind::hertz_mindlin) return 0.2 * critical_time_step();
    const double m_min = smallest_mass();
    return linear_contact_duration(0.5 * m_min, def_.linear_normal_stiffness,
                                   std::min(largest_damping_ratio(), 0.99)) / 50.0;
  }

  void build_tables() {
    const std::size_t m = materials_.size();
    hertz_.resize(m * m);
    linear_.resize(m * m);
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t j = 0; j < m; ++j) {
        // A rigid wall against a rigid wall never happens; particles are finite.
        if (std::isinf(materials_[i].youngs_modulus) && std::isinf(materials_[j].youngs_modulus)) continue;
        const PairMaterial pair = combine(materials_[i], materials_[j]);
        HertzMindlin h = HertzMindlin::from(pair);
        h.allow_tension = def_.allow_tension;
        hertz_[i * m + j] = h;
        LinearSpringDashpot l = LinearSpringDashpot::from(
            pair, def_.linear_normal_stiffness,
            def_.linear_normal_stiffness * def_.linear_tangential_stiffness_ratio);
        l.allow_tension = def_.allow_tension;
        linear_[i * m + j] = l;
      }
    }
    tables_valid_ = true;
  }

  void prepare() {
    if (!tables_valid_) build_tables();
    if (time_step_ == 0.0) {
      const double dt = resolve_time_step();
      if (!(dt > 0.0 && std::isfinite(dt))) {
        detail::throw_invalid("World::step", "time_step", dt,
                              "finite and > 0 (automatic needs particles)");
      }
      time_step_ = dt;
    }
    if (!wall_states_valid_) {
      // Particles are only appended, so with the same walls the histories keep their slots.
      const bool same_walls = (wall_state_walls_ == walls_.size());
      for_each_type([&](auto type) {
        const std::size_t slots = std::get<type()>(sets_).size() * walls_.size();
        if (same_walls) wall_states_[type()].resize(slots);
        else wall_states_[type()].assign(slots, WallState{});
      });
      wall_state_walls_ = walls_.size();
      wall_states_valid_ = true;
    }
    if (needs_rebuild_) rebuild_neighbors();
    if (!pair_constants_valid_) refresh_pair_constants();
    if (!forces_valid_) {
      for_each_type([&](auto type) {
        auto& set = std::get<type()>(sets_);
        update_angular_velocity(set);
      });
      compute_forces(step_count_);
    }
  }

  // ---- geometry helpers -----------------------------------------------------------------------

  /// `to` moved by whole periods to the image nearest `from`.
  Vec3 nearest_image(const Vec3& from, const Vec3& to) const {
    return def_.domain.nearest_image(from, to);
  }
  void wrap(Vec3& x) const {
    for (int a = 0; a < 3; ++a) {
      if (!def_.domain.periodic[a]) continue;
      const double lo = def_.domain.lower[a];
      const double period = def_.domain.upper[a] - lo;
      x[a] -= period * std::floor((x[a] - lo) / period);
    }
  }

  // ---- neighbours -----------------------------------------------------------------------------

  void rebuild_neighbors() {
    centres_.clear();
    radii_.clear();
    flat_.clear();
    const double inflate = 1.0 + def_.neighbor_skin;
    for_each_type([&](auto type) {
      auto& set = std::get<type()>(sets_);
      for (std::size_t i = 0; i < set.size(); ++i) {
        wrap(set.position[i]);
        centres_.push_back(set.position[i]);
        radii_.push_back(set.bounding_radius[i] * inflate);
        flat_.push_back({static_cast<std::uint32_t>(type()), static_cast<std::uint32_t>(i)});
      }
      reference_[type()].assign(set.position.begin(), set.position.end());
    });
    grid_.find_pairs(centres_, radii_, def_.domain, candidates_);
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      old_pairs_[k].swap(pairs_[k]);
      pairs_[k].clear();
    }
    for (const CandidatePair& c : candidates_) {
      const Location a = flat_[c.first], b = flat_[c.second];  // a.type <= b.type by layout
      PairState e;
      e.a = a.index;
      e.b = b.index;
      pairs_[a.type * type_count + b.type].push_back(e);
    }
    // Carry the contact history over: both lists are sorted by (a, b).
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const auto& old = old_pairs_[k];
      auto& now = pairs_[k];
      std::size_t o = 0;
      for (auto& e : now) {
        while (o < old.size() && (old[o].a < e.a || (old[o].a == e.a && old[o].b < e.b))) ++o;
        if (o < old.size() && old[o].a == e.a && old[o].b == e.b) {
          const PairState& prior = old[o];
          e.history = prior.history;
          e.touching = prior.touching;
          e.overlap = prior.overlap;
          e.point = prior.point;
          e.normal = prior.normal;
          e.force = prior.force;
          e.hint = prior.hint;
        }
      }
    }
    needs_rebuild_ = false;
    contraction_since_rebuild_ = 1.0;
    ++neighbor_rebuilds_;
    refresh_pair_constants();
  }

  void refresh_pair_constants() {
    if (!tables_valid_) build_tables();
    for_each_type_pair([&](auto ta, auto tb) {
      const auto& a = std::get<ta()>(sets_);
      const auto& b = std::get<tb()>(sets_);
      const auto& list = pairs_[ta() * type_count + tb()];
      auto& constants = pair_constants_[ta() * type_count + tb()];
      constants.resize(list.size());
      const std::size_t materials = materials_.size();
      for (std::size_t k = 0; k < list.size(); ++k) {
        const std::size_t i = list[k].a, j = list[k].b;
        PairConstants& c = constants[k];
        const double ra = a.contact_radius[i], rb = b.contact_radius[j];
        c.effective_mass = 1.0 / (a.inverse_mass[i] + b.inverse_mass[j]);
        c.effective_radius = ra * rb / (ra + rb);
        c.effective_inertia = 1.0 / (a.inverse_moments[i].maxCoeff() + b.inverse_moments[j].maxCoeff());
        c.law = static_cast<std::uint32_t>(a.material[i] * materials + b.material[j]);
        c.hertz = detail::hertz_pair_terms(hertz_[c.law], c.effective_mass, std::sqrt(c.effective_radius));
      }
    });
    pair_constants_valid_ = true;
  }

  // ---- integration ----------------------------------------------------------------------------

  template <class Set>
  void update_angular_velocity(Set& set) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      set.angular_velocity[i] = angular_velocity_from_momentum(
          set.orientation[i] * set.principal_to_body[i], set.angular_momentum[i], set.inverse_moments[i]);
    }
  }

  /// First half kick, drift, and the check whether the candidate pairs are still valid.
  template <class Set>
  [[gnu::flatten]] void kick_and_drift(Set& set, double h, double dt) {
    const double skin = 0.5 * def_.neighbor_skin;
    const bool periodic = any_periodic();
    auto& reference = reference_[type_of<Set>()];
    for (std::size_t i = 0; i < set.size(); ++i) {
      set.velocity[i] += set.force[i] * (set.inverse_mass[i] * h);
      set.angular_momentum[i] += set.torque[i] * h;
      set.position[i] += set.velocity[i] * dt;
      if (is_isotropic(set.inverse_moments[i])) {  // any frame is principal: skip the change
        detail::rotate_isotropic(set.orientation[i], set.angular_momentum[i], set.inverse_moments[i][0], dt);
        set.angular_velocity[i] = set.angular_momentum[i] * set.inverse_moments[i][0];
      } else {
        const Eigen::Quaterniond to_body = set.principal_to_body[i];
        Eigen::Quaterniond principal = set.orientation[i] * to_body;
        rotate_free(principal, set.angular_momentum[i], set.inverse_moments[i], dt);
        set.orientation[i] = principal * to_body.conjugate();
        detail::renormalize(set.orientation[i]);
        set.angular_velocity[i] =
            angular_velocity_from_momentum(principal, set.angular_momentum[i], set.inverse_moments[i]);
      }
      Vec3 moved;
      if (periodic) {
        wrap(set.position[i]);
        moved = nearest_image(reference[i], set.position[i]) - reference[i];
      } else {
        moved = set.position[i] - reference[i];
      }
      // The negated test also catches NaN: a non-finite particle forces a rebuild, and the
      // blow-up check of this step reports it.
      if (!(moved.squaredNorm() < skin * skin * set.bounding_radius[i] * set.bounding_radius[i])) {
        needs_rebuild_ = true;
      }
    }
  }

  template <class Set>
  [[gnu::flatten]] void final_kick(Set& set, double h, double dt, std::size_t this_step) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      set.velocity[i] += set.force[i] * (set.inverse_mass[i] * h);
      set.angular_momentum[i] += set.torque[i] * h;
      set.angular_velocity[i] =
          is_isotropic(set.inverse_moments[i])
              ? Vec3(set.angular_momentum[i] * set.inverse_moments[i][0])
              : angular_velocity_from_momentum(set.orientation[i] * set.principal_to_body[i],
                                               set.angular_momentum[i], set.inverse_moments[i]);
      const double reach = def_.max_step_displacement * set.bounding_radius[i];
      const bool finite = set.position[i].allFinite() && set.velocity[i].allFinite() &&
                          set.angular_momentum[i].allFinite() && set.orientation[i].coeffs().allFinite();
      if (!finite) blow_up(this_step, set.id[i], "has a non-finite position, orientation or velocity");
      // Squared, so that the square root is taken only for the message.
      if (!(set.velocity[i].squaredNorm() * (dt * dt) <= reach * reach)) {
        run_away(this_step, set.id[i], set.velocity[i].norm(), dt, set.bounding_radius[i]);
      }
    }
  }

  [[noreturn, gnu::noinline, gnu::cold]] void run_away(std::size_t this_step, std::size_t id,
                                                       double speed, double dt, double bounding) const {
    blow_up(this_step, id,
            "runs away at " + detail::to_text(speed) + " m/s, " + detail::to_text(speed * dt / bounding) +
                " of its bounding radius per step (limit " +
                detail::to_text(def_.max_step_displacement) + ")");
  }

  [[noreturn, gnu::noinline, gnu::cold]] void blow_up(std::size_t this_step, std::size_t id,
                                                      const std::string& what) const {
    throw std::runtime_error("World::step: blow-up at step " + std::to_string(this_step) +
                             ": particle " + std::to_string(id) + " " + what);
  }

  template <class Set>
  static constexpr std::size_t type_of() {
    std::size_t index = 0, i = 0;
    ((std::is_same_v<Set, ParticleSet<Shapes>> ? (index = i, ++i) : ++i), ...);
    return index;
  }

  // ---- forces ---------------------------------------------------------------------------------

  ContactForce law_force(const ContactKinematics& k, std::uint32_t ma, std::uint32_t mb,
                         const Vec3& history) const {
    const std::size_t index = ma * materials_.size() + mb;
    if (def_.contact_law == ContactLawKind::hertz_mindlin) {
      const HertzMindlin& law = hertz_[index];
      return detail::hertz_mindlin_force(
          k, law, detail::hertz_pair_terms(law, k.effective_mass, std::sqrt(k.effective_radius)),
          history, time_step_);
    }
    return contact_force(k, linear_[index], history, time_step_);
  }

  /// The law for a candidate pair from its cached constants; k.effective_* as in the constants.
  ContactForce pair_law_force(const ContactKinematics& k, const PairConstants& constants,
                              const Vec3& history) const {
    if (def_.contact_law == ContactLawKind::hertz_mindlin) {
      return detail::hertz_mindlin_force(k, hertz_[constants.law], constants.hertz, history, time_step_);
    }
    return contact_force(k, linear_[constants.law], history, time_step_);
  }

  void compute_forces(std::size_t this_step) {
    for_each_type([&](auto type) {
      auto& set = std::get<type()>(sets_);
      for (std::size_t i = 0; i < set.size(); ++i) {
        set.force[i] = def_.gravity / set.inverse_mass[i];
        set.torque[i].setZero();
      }
    });
    elastic_energy_ = 0.0;
    contact_count_ = 0;
    for (auto& f : wall_force_) f.setZero();
    for_each_type_pair([&](auto ta, auto tb) { pair_forces<ta(), tb()>(this_step); });
    for_each_type([&](auto type) { wall_forces<type()>(this_step); });
    if (def_.local_damping > 0.0) {
      const double lambda = def_.local_damping;
      for_each_type([&](auto type) {
        auto& set = std::get<type()>(sets_);
        for (std::size_t i = 0; i < set.size(); ++i) {
          for (int c = 0; c < 3; ++c) {
            set.force[i][c] -= lambda * std::abs(set.force[i][c]) * sign(set.velocity[i][c]);
            set.torque[i][c] -= lambda * std::abs(set.torque[i][c]) * sign(set.angular_velocity[i][c]);
          }
        }
      });
    }
    forces_valid_ = true;
  }
  static double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

  bool any_periodic() const {
    return def_.domain.periodic[0] || def_.domain.periodic[1] || def_.domain.periodic[2];
  }

  [[noreturn, gnu::noinline, gnu::cold]] void pair_overlap_blow_up(std::size_t this_step, std::size_t id_a,
                                                                   std::size_t id_b, double relative) const {
    throw std::runtime_error("World::step: blow-up at step " + std::to_string(this_step) +
                             ": particles " + std::to_string(id_a) + " and " + std::to_string(id_b) +
                             " overlap by " + detail::to_text(relative) +
                             " of the smaller equivalent radius (limit " +
                             detail::to_text(def_.max_overlap) + ")");
  }
  [[noreturn, gnu::noinline, gnu::cold]] void unresolved_contact(std::size_t this_step, std::size_t id_a,
                                                                 std::size_t id_b) const {
    throw std::runtime_error(
        "World::step: the contact of particles " + std::to_string(id_a) + " and " + std::to_string(id_b) +
        " at step " + std::to_string(this_step) +
        " could not be resolved in either argument order (the general GJK/EPA path did not converge); "
        "it is not applied as an overlap. Try a larger WorldDef::narrowphase.max_support_calls (libccd) "
        "or certified_max_calls (host shapes), or a "
        "smaller time step");
  }
  [[noreturn, gnu::noinline, gnu::cold]] void wall_overlap_blow_up(std::size_t this_step, std::size_t id,
                                                                   std::size_t wall, double relative) const {
    throw std::runtime_error("World::step: blow-up at step " + std::to_string(this_step) +
                             ": particle " + std::to_string(id) + " overlaps wall " +
                             std::to_string(wall) + " by " + detail::to_text(relative) +
                             " of its equivalent radius (limit " + detail::to_text(def_.max_overlap) + ")");
  }

  /// Sphere-sphere pairs: the same contact and law as the general path below, written so that
  /// it inlines: squared-distance rejection, no periodic image when no axis is periodic, and
  /// the Hertz-Mindlin law with sqrt(R*) taken once (detail::hertz_mindlin_force).
  template <std::size_t TA, std::size_t TB>
  [[gnu::flatten]] void sphere_pair_forces(std::size_t this_step) {
    auto& a = std::get<TA>(sets_);
    auto& b = std::get<TB>(sets_);
    const bool periodic = any_periodic();
    double energy = elastic_energy_;  // locals: the force writes could alias the members
    std::size_t touching = contact_count_;
    auto& pair_list = pairs_[TA * type_count + TB];
    const auto& constants_list = pair_constants_[TA * type_count + TB];
    for (PairState& e : pair_list) {
      const std::size_t i = e.a, j = e.b;
      const Vec3& xa = a.position[i];
      const Vec3 xb = periodic ? nearest_image(xa, b.position[j]) : b.position[j];
      const double ra = a.shape[i].radius(), rb = b.shape[j].radius();
      const double reach = ra + rb;
      const Vec3 delta = xb - xa;
      const double distance2 = delta.squaredNorm();
      if (!(distance2 < reach * reach)) {
        e.separate();
        continue;
      }
      // detail::sphere_sphere, without its rescaling where |delta|^2 is a normal number (the
      // rescaling guards against subnormal squares): one square root and one division.
      Contact c;
      if (distance2 > 1e-200) {
        const double distance = std::sqrt(distance2);
        c.status = ContactStatus::overlap;
        c.depth = reach - distance;
        c.normal = delta * (1.0 / distance);
        c.point = 0.5 * (xa + xb + (ra - rb) * c.normal);
      } else {
        c = detail::sphere_sphere(ra, xa, rb, xb);
      }
      if (c.status == ContactStatus::separated || !(c.depth > 0.0)) {
        e.separate();
        continue;
      }
      energy += apply_pair_contact(this_step, a, i, xa, b, j, xb, c,
                                   constants_list[&e - pair_list.data()], e);
      ++touching;
    }
    elastic_energy_ = energy;
    contact_count_ = touching;
  }

  template <std::size_t TA, std::size_t TB>
  void pair_forces(std::size_t this_step) {
    using SA = std::tuple_element_t<TA, std::tuple<Shapes...>>;
    using SB = std::tuple_element_t<TB, std::tuple<Shapes...>>;
    if constexpr (detail::is_sphere_v<SA> && detail::is_sphere_v<SB>) {
      sphere_pair_forces<TA, TB>(this_step);
    } else {
      general_pair_forces<TA, TB>(this_step);
    }
  }

  template <std::size_t TA, std::size_t TB>
  void general_pair_forces(std::size_t this_step) {
    auto& a = std::get<TA>(sets_);
    auto& b = std::get<TB>(sets_);
    auto& pair_list = pairs_[TA * type_count + TB];
    const auto& constants_list = pair_constants_[TA * type_count + TB];
    for (PairState& e : pair_list) {
      const std::size_t i = e.a, j = e.b;
      const Vec3& xa = a.position[i];
      const Vec3 xb = nearest_image(xa, b.position[j]);
      const double reach = a.bounding_radius[i] + b.bounding_radius[j];
      if (!((xb - xa).squaredNorm() < reach * reach)) {  // cheap exact rejection
        e.separate();
        continue;
      }
      Contact c = collide(a.shape[i], Pose{xa, a.orientation[i]}, b.shape[j],
                          Pose{xb, b.orientation[j]}, def_.narrowphase, &e.hint);
      if (c.status == ContactStatus::failed) {
        // A failed answer's depth is only an estimate (libccd's bound can be a whole grain):
        // never applied. The other argument order walks a different simplex.
        ++narrowphase_failures_;
        c = detail::swapped(collide(b.shape[j], Pose{xb, b.orientation[j]}, a.shape[i],
                                    Pose{xa, a.orientation[i]}, def_.narrowphase));
        if (c.status == ContactStatus::failed) unresolved_contact(this_step, a.id[i], b.id[j]);
      }
      if (c.status == ContactStatus::separated || !(c.depth > 0.0)) {
        e.separate();
        continue;
      }
      elastic_energy_ += apply_pair_contact(this_step, a, i, xa, b, j, xb, c,
                                            constants_list[&e - pair_list.data()], e);
      ++contact_count_;
    }
  }

  /// The contact law for one touching pair (xb: b's image nearest a): checks the overlap,
  /// records the contact in `e`, adds the equal and opposite forces and torques, and returns
  /// the elastic energy. Shared by the sphere and the general pair paths.
  template <class SetA, class SetB>
  [[gnu::always_inline]] double apply_pair_contact(std::size_t this_step, SetA& a, std::size_t i,
                                                   const Vec3& xa, SetB& b, std::size_t j,
                                                   const Vec3& xb, const Contact& c,
                                                   const PairConstants& constants, PairState& e) {
    const double ra = a.contact_radius[i], rb = b.contact_radius[j];
    if (!(c.depth <= def_.max_overlap * std::min(ra, rb))) {
      pair_overlap_blow_up(this_step, a.id[i], b.id[j], c.depth / std::min(ra, rb));
    }
    const Vec3 arm_a = c.point - xa, arm_b = c.point - xb;
    const Vec3& wa = a.angular_velocity[i];
    const Vec3& wb = b.angular_velocity[j];
    ContactKinematics k;
    k.overlap = c.depth;
    k.normal = c.normal;
    k.relative_velocity = b.velocity[j] + wb.cross(arm_b) - a.velocity[i] - wa.cross(arm_a);
    k.relative_angular_velocity = wb - wa;
    k.effective_mass = constants.effective_mass;
    k.effective_radius = constants.effective_radius;
    k.effective_inertia = constants.effective_inertia;
    k.velocity_lag = 0.5 * time_step_;  // velocities are at the half step
    const ContactForce f = pair_law_force(k, constants, e.history);
    e.history = f.tangential_displacement;
    e.touching = true;
    e.overlap = c.depth;
    e.point = c.point;
    e.normal = c.normal;
    e.force = f.force;
    b.force[j] += f.force;
    b.torque[j] += arm_b.cross(f.force) + f.rolling_torque;
    a.force[i] -= f.force;
    a.torque[i] -= arm_a.cross(f.force) + f.rolling_torque;
    return f.elastic_energy;
  }

  template <std::size_t T>
  [[gnu::flatten]] void wall_forces(std::size_t this_step) {
    if (walls_.empty()) return;
    auto& set = std::get<T>(sets_);
    auto& states = wall_states_[T];
    const std::size_t walls = walls_.size();
    double energy = elastic_energy_;  // locals: the force writes could alias the members
    std::size_t touching = contact_count_;
    for (std::size_t i = 0; i < set.size(); ++i) {
      for (std::size_t w = 0; w < walls; ++w) {
        WallState& state = states[i * walls + w];
        const Wall& wall = walls_[w];
        if (!(wall.plane.signed_distance(set.position[i]) < set.bounding_radius[i])) {
          state.separate();
          continue;
        }
        const Contact c = collide_plane(set.shape[i], Pose{set.position[i], set.orientation[i]}, wall.plane);
        if (c.status != ContactStatus::overlap || !(c.depth > 0.0)) {
          state.separate();
          continue;
        }
        const double r = set.contact_radius[i];
        if (!(c.depth <= def_.max_overlap * r)) wall_overlap_blow_up(this_step, set.id[i], w, c.depth / r);
        const Vec3 arm = c.point - set.position[i];
        ContactKinematics k;
        k.overlap = c.depth;
        k.normal = c.normal;  // from the particle (A) into the wall (B)
        k.relative_velocity = wall.velocity - set.velocity[i] - set.angular_velocity[i].cross(arm);
        k.relative_angular_velocity = -set.angular_velocity[i];
        k.effective_mass = 1.0 / set.inverse_mass[i];
        k.effective_radius = r;  // flat wall: 1/R* = 1/R + 0
        k.effective_inertia = 1.0 / set.inverse_moments[i].maxCoeff();
        k.velocity_lag = 0.5 * time_step_;
        const ContactForce f = law_force(k, set.material[i], wall.material, state.history);
        state.history = f.tangential_displacement;
        state.touching = true;
        state.overlap = c.depth;
        state.point = c.point;
        state.normal = c.normal;
        state.force = f.force;
        wall_force_[w] += f.force;
        set.force[i] -= f.force;
        set.torque[i] -= arm.cross(f.force) + f.rolling_torque;
        energy += f.elastic_energy;
        ++touching;
      }
    }
    elastic_energy_ = energy;
    contact_count_ = touching;
  }

  WorldDef def_;
  std::vector<Material> materials_;
  std::vector<Wall> walls_;
  std::vector<Vec3> wall_force_;
  std::tuple<ParticleSet<Shapes>...> sets_;
  std::vector<Location> where_;  // by id

  // Contact state.
  std::array<std::vector<PairState>, type_count * type_count> pairs_;
  std::array<std::vector<PairState>, type_count * type_count> old_pairs_;
  std::array<std::vector<PairConstants>, type_count * type_count> pair_constants_;  // parallel to pairs_
  bool pair_constants_valid_ = false;
  std::array<std::vector<WallState>, type_count> wall_states_;
  std::size_t wall_state_walls_ = 0;
  std::array<std::vector<Vec3>, type_count> reference_;  // positions at the last rebuild
  HierarchicalGrid grid_;
  std::vector<Vec3> centres_;
  std::vector<double> radii_;
  std::vector<Location> flat_;
  std::vector<CandidatePair> candidates_;
  std::vector<HertzMindlin> hertz_;
  std::vector<LinearSpringDashpot> linear_;

  double time_step_ = 0.0;
  double time_ = 0.0;
  std::size_t step_count_ = 0;
  double elastic_energy_ = 0.0;
  std::size_t contact_count_ = 0;
  std::size_t narrowphase_failures_ = 0;
  std::size_t neighbor_rebuilds_ = 0;
  double contraction_since_rebuild_ = 1.0;  // product of deform() contractions
  bool tables_valid_ = false;
  bool wall_states_valid_ = false;
  bool needs_rebuild_ = true;
  bool forces_valid_ = false;
};

}  // namespace grainpack
