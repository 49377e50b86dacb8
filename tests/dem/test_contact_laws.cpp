// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "grainpack/dem/contact_laws.hpp"
#include "grainpack/dem/material.hpp"

using grainpack::ContactKinematics;
using grainpack::HertzMindlin;
using grainpack::LinearSpringDashpot;
using grainpack::Vec3;

namespace {

struct Collision {
  double restitution;
  double duration;
  double deepest = 0.0;  ///< largest overlap during the contact
};

/// Head-on collision of two point masses along x, integrated by velocity Verlet with the force
/// evaluated at the half-step velocity (the World's scheme). Returns e = -v_rel,after / v_rel,before
/// and the time with overlap > 0.
template <class Law>
Collision collide_head_on(const Law& law, double m1, double m2, double radius, double speed,
                          double time_step) {
  double x1 = -radius, x2 = radius, v1 = 0.5 * speed, v2 = -0.5 * speed;
  double f = 0.0;  // force on 2
  double contact_time = 0.0, deepest = 0.0;
  Vec3 history = Vec3::Zero();
  ContactKinematics k;
  k.effective_mass = m1 * m2 / (m1 + m2);
  k.effective_radius = 0.5 * radius;
  k.velocity_lag = 0.5 * time_step;  // the force sees the half-step velocity
  for (int step = 0; step < 10'000'000; ++step) {
    v1 -= 0.5 * time_step * f / m1;
    v2 += 0.5 * time_step * f / m2;
    x1 += time_step * v1;
    x2 += time_step * v2;
    k.overlap = 2.0 * radius - (x2 - x1);
    deepest = std::max(deepest, k.overlap);
    f = 0.0;
    if (k.overlap > 0.0) {
      k.relative_velocity = Vec3(v2 - v1, 0.0, 0.0);
      const auto out = grainpack::contact_force(k, law, history, time_step);
      history = out.tangential_displacement;
      f = out.force.x();
      contact_time += time_step;
    } else if (contact_time > 0.0) {
      break;
    }
    v1 -= 0.5 * time_step * f / m1;
    v2 += 0.5 * time_step * f / m2;
  }
  return {(v2 - v1) / speed, contact_time, deepest};
}

}  // namespace

TEST_CASE("Contact laws: damping ratio from restitution inverts e(zeta)", "[dem][laws]") {
  // Linear oscillator: e = exp(-pi zeta / sqrt(1 - zeta^2)).
  for (const double e : {0.05, 0.3, 0.5, 0.8, 0.99}) {
    const double zeta = grainpack::restitution_damping_ratio(e);
    CHECK(std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta)) == Approx(e).epsilon(1e-12));
  }
  CHECK(grainpack::restitution_damping_ratio(1.0) == 0.0);
  CHECK(grainpack::restitution_damping_ratio(0.0) == 1.0);
  CHECK_THROWS_AS(grainpack::restitution_damping_ratio(1.5), std::invalid_argument);
  CHECK_THROWS_AS(grainpack::restitution_damping_ratio(std::nan("")), std::invalid_argument);
}

TEST_CASE("Contact laws: linear spring-dashpot restitution and duration are exact", "[dem][laws]") {
  // Exact for the linear law: e = exp(-pi zeta / sqrt(1 - zeta^2)) and t_c = pi / (omega_0
  // sqrt(1 - zeta^2)) (e.g. Schwager & Poeschel 2007, PRE 75:051304). Tolerance 1%: the issue's
  // bound; the step here resolves the contact with 2000 steps, so the O(dt) error of first touch
  // is negligible and the law itself is tested.
  const double m1 = 1e-3, m2 = 2e-3, k_n = 1e4;
  const double m_eff = m1 * m2 / (m1 + m2);
  for (const double e : {0.2, 0.5, 0.9}) {
    grainpack::PairMaterial pair{1e7, 4e6, e, 0.5, 0.0};
    const auto law = LinearSpringDashpot::from(pair, k_n, 2.0 / 7.0 * k_n);
    const double t_c = grainpack::linear_contact_duration(m_eff, k_n, law.damping_ratio);
    const auto hit = collide_head_on(law, m1, m2, 1e-3, 0.1, t_c / 2000.0);
    CHECK(hit.restitution == Approx(e).epsilon(0.01));
    CHECK(hit.duration == Approx(t_c).epsilon(0.01));
  }
}

TEST_CASE("Contact laws: Hertz restitution is the input at every impact speed", "[dem][laws]") {
  // Antypov & Elliott 2011 (EPL 94:50004): with alpha = sqrt(5) zeta(e) the Tsuji damping gives
  // exactly e, whatever the speed. Tolerance 1% (the bound).
  const grainpack::Material glass{2500.0, 1e8, 0.25, 0.5, 0.3, 0.0};
  const double radius = 1e-3;
  const double mass = glass.density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  for (const double e : {0.2, 0.5, 0.9}) {
    auto material = glass;
    material.restitution = e;
    const auto law = HertzMindlin::from(grainpack::combine(material, material));
    for (const double speed : {0.01, 1.0}) {
      const double t_c = grainpack::hertz_contact_duration(0.5 * mass, 0.5 * radius,
                                                           law.effective_youngs_modulus, speed);
      const auto hit = collide_head_on(law, mass, mass, radius, speed, t_c / 2000.0);
      CHECK(hit.restitution == Approx(e).epsilon(0.01));
    }
  }
}

TEST_CASE("Contact laws: elastic Hertz impact lasts 2.87 (m*^2/(R* E*^2 v))^(1/5)", "[dem][laws]") {
  // Johnson 1985, Contact Mechanics, Sec. 11.4: t = 2.87 (m*^2 / (R* E*^2 v))^(1/5) for an
  // elastic impact. Tolerance 1%: the printed constant has three digits (2.868).
  const double radius = 5e-4, density = 2650.0;
  const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const grainpack::Material m{density, 1e7, 0.3, 1.0, 0.0, 0.0};
  const auto law = HertzMindlin::from(grainpack::combine(m, m));
  for (const double speed : {0.05, 2.0}) {
    const double expected = 2.87 * std::pow((0.5 * mass) * (0.5 * mass) /
                                                (0.5 * radius * law.effective_youngs_modulus *
                                                 law.effective_youngs_modulus * speed),
                                            0.2);
    const auto hit = collide_head_on(law, mass, mass, radius, speed, expected / 1000.0);
    CHECK(hit.duration == Approx(expected).epsilon(0.01));
    CHECK(hit.restitution == Approx(1.0).epsilon(1e-3));
  }
}

TEST_CASE("Contact laws: the modulus for a target overlap gives that overlap in an elastic impact", "[dem][laws]") {
  // youngs_modulus_for_overlap inverts delta = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (Johnson 1985,
  // Sec. 11.4); the integrated head-on impact of two like grains must reach the target. Tolerance
  // 0.5%: the step is 1/2000 of the impact, so the sampled deepest point is within 1e-6 of it, and
  // the force sees the half-step velocity.
  const double density = 2650.0, nu = 0.3;
  for (const double radius : {5e-4, 8e-3}) {
    for (const double speed : {0.1, 1.4}) {
      for (const double target : {0.01, 0.05}) {
        const double modulus = grainpack::youngs_modulus_for_overlap(radius, density, speed, target, nu);
        const grainpack::Material m{density, modulus, nu, 1.0, 0.0, 0.0};
        const auto law = HertzMindlin::from(grainpack::combine(m, m));
        const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
        CHECK(grainpack::hertz_impact_overlap(0.5 * mass, 0.5 * radius, law.effective_youngs_modulus, speed) ==
              Approx(target * radius).epsilon(1e-12));
        const double t_c = grainpack::hertz_contact_duration(0.5 * mass, 0.5 * radius, law.effective_youngs_modulus, speed);
        const auto hit = collide_head_on(law, mass, mass, radius, speed, t_c / 2000.0);
        INFO("radius " << radius << ", speed " << speed << ", target " << target);
        CHECK(hit.deepest / radius == Approx(target).epsilon(5e-3));
        // The relative overlap is the same for every radius: the inverse, to rounding.
        CHECK(grainpack::relative_hertz_impact_overlap(m, speed) == Approx(target).epsilon(1e-12));
      }
    }
  }
  CHECK_THROWS_WITH(grainpack::youngs_modulus_for_overlap(1e-3, 2650.0, 1.0, 0.0),
                    Catch::Contains("relative_overlap"));
  CHECK_THROWS_WITH(grainpack::youngs_modulus_for_overlap(1e-3, 2650.0, -1.0, 0.05),
                    Catch::Contains("impact_speed"));
  CHECK_THROWS_WITH(grainpack::relative_hertz_impact_overlap(grainpack::Material{}, -1.0),
                    Catch::Contains("impact_speed"));
}

TEST_CASE("Contact laws: Coulomb limit caps the tangential force and resets the spring", "[dem][laws]") {
  const grainpack::Material m{2650.0, 1e7, 0.3, 1.0, 0.4, 0.0};
  const auto law = HertzMindlin::from(grainpack::combine(m, m));
  ContactKinematics k;
  k.overlap = 1e-5;
  k.normal = Vec3::UnitZ();
  k.effective_mass = 1e-3;
  k.effective_radius = 5e-4;
  const double dt = 1e-6;

  // Small slip: sticks, F_t = -k_t (v_t dt) (spring only, no damping at e = 1).
  k.relative_velocity = Vec3(1e-4, 0.0, 0.0);
  auto stick = grainpack::contact_force(k, law, Vec3::Zero(), dt);
  const double k_t = 8.0 * law.effective_shear_modulus * std::sqrt(k.effective_radius * k.overlap);
  CHECK_FALSE(stick.sliding);
  CHECK(stick.force.x() == Approx(-k_t * 1e-4 * dt).epsilon(1e-12));
  CHECK(stick.tangential_displacement.x() == Approx(1e-10).epsilon(1e-12));

  // Large history: slides, |F_t| = mu F_n, opposing the spring, and the spring shrinks to match.
  const Vec3 stretched(0.0, 1e-3, 0.0);
  k.relative_velocity = Vec3::Zero();
  auto slide = grainpack::contact_force(k, law, stretched, dt);
  const Vec3 tangential = slide.force - k.normal * slide.normal_force;
  CHECK(slide.sliding);
  CHECK(tangential.norm() == Approx(0.4 * slide.normal_force).epsilon(1e-12));
  CHECK(tangential.y() < 0.0);
  CHECK(slide.tangential_displacement.norm() * k_t == Approx(0.4 * slide.normal_force).epsilon(1e-12));
}

TEST_CASE("Contact laws: the tangential spring follows the rotating contact plane", "[dem][laws]") {
  // History stretched along x with normal z; the contact turns so that n = (1, 0, 1)/sqrt 2.
  const Vec3 history(2e-6, 0.0, 0.0);
  const Vec3 n = Vec3(1.0, 0.0, 1.0).normalized();
  const Vec3 carried = grainpack::detail::rotate_into_tangent_plane(history, n);
  CHECK(carried.dot(n) == Approx(0.0).margin(1e-20).epsilon(0));
  CHECK(carried.norm() == Approx(history.norm()).epsilon(1e-14));
  CHECK(carried.x() > 0.0);
  CHECK(grainpack::detail::rotate_into_tangent_plane(Vec3(0, 0, 1e-6), Vec3::UnitZ()).norm() == 0.0);
}

TEST_CASE("Contact laws: rolling resistance opposes relative rolling, not twist", "[dem][laws]") {
  grainpack::Material m{2650.0, 1e7, 0.3, 1.0, 0.0, 0.1};
  const auto law = HertzMindlin::from(grainpack::combine(m, m));
  ContactKinematics k;
  k.overlap = 1e-5;
  k.normal = Vec3::UnitZ();
  k.effective_radius = 5e-4;
  k.relative_angular_velocity = Vec3(3.0, 0.0, 7.0);  // rolling about x, twist about z
  const auto out = grainpack::contact_force(k, law, Vec3::Zero(), 1e-6);
  CHECK(out.rolling_torque.x() == Approx(-0.1 * k.effective_radius * out.normal_force).epsilon(1e-12));
  CHECK(out.rolling_torque.y() == 0.0);
  CHECK(out.rolling_torque.z() == 0.0);
  // The inertia cap: the torque may not reverse the relative rolling within one step.
  k.effective_inertia = 1e-15;
  const auto capped = grainpack::contact_force(k, law, Vec3::Zero(), 1e-6);
  CHECK(capped.rolling_torque.norm() == Approx(1e-15 * 3.0 / 1e-6).epsilon(1e-12));
}

TEST_CASE("Contact laws: time-step estimates", "[dem][laws]") {
  // Rayleigh step for the peer scene (d = 1 mm, rho = 2650, E = 1e7, nu = 0.3): the peers'
  // params.py quotes dt = 8.9e-6 s = 0.1998 of it.
  const double g = 1e7 / (2.0 * 1.3);
  CHECK(0.1998 * grainpack::rayleigh_time_step(5e-4, 2650.0, g, 0.3) == Approx(8.9e-6).epsilon(1e-3));
  // Undamped linear: 2/omega.
  CHECK(grainpack::linear_critical_time_step(1.0, 4.0, 0.0) == Approx(1.0));
  CHECK(grainpack::linear_critical_time_step(1.0, 4.0, 0.5) < 1.0);
}

TEST_CASE("Material: validation and combination", "[dem][material]") {
  grainpack::Material bad;
  bad.poisson_ratio = 0.6;
  CHECK_THROWS_WITH(grainpack::validate(bad), Catch::Contains("poisson_ratio"));
  bad = {};
  bad.restitution = -0.1;
  CHECK_THROWS_WITH(grainpack::validate(bad), Catch::Contains("restitution"));
  grainpack::Material rigid;
  rigid.youngs_modulus = INFINITY;
  CHECK_NOTHROW(grainpack::validate(rigid));
  const grainpack::Material soft{2650.0, 1e7, 0.3, 0.5, 0.5, 0.0};
  // Same material: E* = E / (2 (1 - nu^2)); against a rigid wall: E / (1 - nu^2) (Johnson 1985).
  CHECK(grainpack::combine(soft, soft).effective_youngs_modulus == Approx(1e7 / (2.0 * 0.91)));
  CHECK(grainpack::combine(soft, rigid).effective_youngs_modulus == Approx(1e7 / 0.91));
  // G* = G / (2 (2 - nu)) for equal materials.
  CHECK(grainpack::combine(soft, soft).effective_shear_modulus ==
        Approx(grainpack::shear_modulus(soft) / (2.0 * 1.7)));
}
