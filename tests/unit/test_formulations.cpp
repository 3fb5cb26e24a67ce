// Properties of the formulations' pair terms: the seed paper's two compared,
// and every registered formulation checked for what any must satisfy.

#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "sph/formulations/formulation.hpp"
#include "sph/solver.hpp"
#include "test_support.hpp"

using namespace sph;

TEST_CASE("at a uniform density both formulations give the same rates", "[formulation]") {
  // With rho_i = rho_j = rho everywhere, m_j/rho_i = m_j/rho_j and
  // p/rho^2 (m_j) = (p/rho)(m_j/rho): eqs. 6/10 and 8/11 coincide term by term.
  // Jittered particles, so the pressure term sum p (m/rho^2) grad W does not vanish.
  {
    Case<2> m = test::periodic_two_phase_box(1.0, 0.0, 11, std::string("monaghan"));
    Case<2> cl = test::periodic_two_phase_box(1.0, 0.0, 11, std::string("colagrossi_landrini"));
    m.physics.artificial_viscosity_alpha = cl.physics.artificial_viscosity_alpha = 0.1;
    const Rates<2> a = test::evaluate_rates(m), b = test::evaluate_rates(cl);
    double max_acc = 0.0, max_rate = 0.0, diff_acc = 0.0, diff_rate = 0.0;
    for (std::size_t i = 0; i < a.acceleration.size(); ++i) {
      max_acc = std::max(max_acc, norm(a.acceleration[i]));
      max_rate = std::max(max_rate, std::abs(a.density_rate[i]));
      diff_acc = std::max(diff_acc, norm(a.acceleration[i] - b.acceleration[i]));
      diff_rate = std::max(diff_rate, std::abs(a.density_rate[i] - b.density_rate[i]));
    }
    REQUIRE(max_acc > 0.0);
    REQUIRE(max_rate > 0.0);
    CHECK(diff_acc <= 1e-13 * max_acc);
    CHECK(diff_rate <= 1e-13 * max_rate);
  }
}

TEST_CASE("the formulations differ in proportion to the density variation", "[formulation]") {
  // Both discretise the same operators; away from a density jump their
  // difference is first order in the density variation.
  auto difference = [](double noise) {
    Case<2> m = test::periodic_two_phase_box(1.0, noise, 5, std::string("monaghan"));
    Case<2> cl = test::periodic_two_phase_box(1.0, noise, 5, std::string("colagrossi_landrini"));
    const Rates<2> a = test::evaluate_rates(m, RatePart::Continuity);
    const Rates<2> b = test::evaluate_rates(cl, RatePart::Continuity);
    double d = 0.0, s = 0.0;
    for (std::size_t i = 0; i < a.density_rate.size(); ++i) {
      d += std::pow(a.density_rate[i] - b.density_rate[i], 2);
      s += std::pow(a.density_rate[i], 2);
    }
    return std::sqrt(d / s);
  };
  const double d1 = difference(1e-3), d2 = difference(2e-3);
  CHECK(d1 > 0.0);
  CHECK(d2 / d1 == Approx(2.0).epsilon(0.05));
}

TEST_CASE("pair forces conserve momentum in a periodic box", "[formulation][registry]") {
  // Every registered formulation: pair forces are antisymmetric, so sum_i m_i a_i = 0.
  for (const std::string& formulation : formulation_names()) {
    Case<2> c = test::periodic_two_phase_box(0.1, 0.02, 3, formulation);
    c.physics.artificial_viscosity_alpha = 0.1;
    c.physics.artificial_viscosity_beta = 0.2;
    c.physics.phases[0].kinematic_viscosity = 0.01;
    c.physics.phases[1].kinematic_viscosity = 0.05;
    const Rates<2> r = test::evaluate_rates(c);
    Vec2 total{};
    double scale = 0.0;
    for (std::size_t i = 0; i < r.acceleration.size(); ++i) {
      total += c.particles.mass[i] * r.acceleration[i];
      scale += c.particles.mass[i] * norm(r.acceleration[i]);
    }
    INFO("formulation " << formulation);
    REQUIRE(scale > 0.0);
    CHECK(norm(total) <= 1e-13 * scale);
  }
}

TEST_CASE("Colagrossi-Landrini XSPH ignores the other phase, Monaghan's does not", "[formulation]") {
  auto max_cross_phase_effect = [](const std::string& f) {
    Case<2> c = test::periodic_two_phase_box(0.5, 0.0, 9, f);
    c.physics.xsph_epsilon = 0.5;
    // Light particles at rest, heavy particles moving: any XSPH velocity of a
    // light particle comes from heavy neighbours.
    for (std::size_t i = 0; i < c.particles.fluid_count; ++i)
      if (c.particles.phase[i] == 1) c.particles.velocity[i] = Vec2{};
    const Rates<2> r = test::evaluate_rates(c, RatePart::Continuity);
    double m = 0.0;
    for (std::size_t i = 0; i < r.xsph_velocity.size(); ++i)
      if (c.particles.phase[i] == 1) m = std::max(m, norm(r.xsph_velocity[i]));
    return m;
  };
  CHECK(max_cross_phase_effect(std::string("colagrossi_landrini")) == 0.0);
  CHECK(max_cross_phase_effect(std::string("monaghan")) > 1e-3);
}

TEST_CASE("every registered formulation gives zero force on a uniform state at rest", "[formulation][registry]") {
  // A periodic lattice at one density, at rest, no gravity: by symmetry every pair sum
  // vanishes (each neighbour x_ij has its opposite -x_ij); what remains is round-off,
  // bounded by the size of one term times the neighbour count.
  for (const std::string& formulation : formulation_names()) {
    Case<2> c = test::periodic_two_phase_box(1.0, 0.0, 1, formulation);
    for (std::size_t i = 0; i < c.particles.fluid_count; ++i) {
      const double dx = c.physics.dx;
      const int col = static_cast<int>(i % 24), row = static_cast<int>(i / 24);
      c.particles.position[i] = Vec2{{(col + 0.5) * dx, (row + 0.5) * dx}};
      c.particles.velocity[i] = Vec2{};
      c.particles.phase[i] = 0;
      c.particles.density[i] = 1.0;
      c.particles.mass[i] = dx * dx;
    }
    c.physics.artificial_viscosity_alpha = 0.1;
    c.physics.xsph_epsilon = 0.5;
    const Rates<2> r = test::evaluate_rates(c);
    // |one term| ~ (p_i + p_j) V |grad W| / rho ~ 2 |p| / h (p = p_b = 0.3 at rho = 1); 30
    // neighbours, 1e-15 each.
    double p_max = 0.0;
    for (std::size_t i = 0; i < c.particles.fluid_count; ++i)
      p_max = std::max(p_max, std::abs(c.particles.pressure[i]));
    double bound = 30 * 2.0 * p_max / c.physics.h * 1e-15;
    // A density by summation (rho = m sigma) carries the rounding of its sum, |d sigma|/sigma <=
    // n eps (Higham, n = 30 terms), which the EOS turns into |dp| <= rho c^2 n eps from particle
    // to particle: n such differences of V |grad W|/rho ~ 1/h each add n (c^2 n eps)/h.
    if (sph::formulation(formulation).traits.density_by_summation) {
      const double c0 = c.physics.phases[0].eos.sound_speed0(),
                   eps = std::numeric_limits<double>::epsilon();
      bound += 30 * (c0 * c0 * 30 * eps) / c.physics.h;
    }
    double max_acc = 0.0, max_rate = 0.0, max_xsph = 0.0;
    for (std::size_t i = 0; i < r.acceleration.size(); ++i) {
      max_acc = std::max(max_acc, norm(r.acceleration[i]));
      max_rate = std::max(max_rate, std::abs(r.density_rate[i]));
      max_xsph = std::max(max_xsph, norm(r.xsph_velocity[i]));
    }
    INFO("formulation " << formulation << ": max |a| " << max_acc << ", bound " << bound);
    CHECK(max_acc <= bound);
    CHECK(max_rate == 0.0);  // u_ij = 0 in every term
    CHECK(max_xsph == 0.0);
  }
}

TEST_CASE("every registered formulation is bitwise independent of the thread count", "[formulation][registry]") {
  // Gather form with a fixed neighbour order: a few steps of a disordered two-phase
  // box with every optional term on give the same bits on one and two threads.
  for (const std::string& formulation : formulation_names()) {
    auto run = [&](int threads) {
      omp_set_num_threads(threads);
      Case<2> c = test::periodic_two_phase_box(0.1, 0.01, 5, formulation);
      c.physics.artificial_viscosity_alpha = 0.05;
      c.physics.xsph_epsilon = 0.5;
      c.physics.phases[0].kinematic_viscosity = 0.01;
      c.physics.phases[1].kinematic_viscosity = 0.02;
      for (auto& v : c.particles.velocity) v *= 0.1;
      Solver<2> s(std::move(c));
      for (int k = 0; k < 5; ++k) s.step(1e9);
      return s.particles();
    };
    const Particles<2> one = run(1), two = run(2);
    omp_set_num_threads(2);
    INFO("formulation " << formulation);
    CHECK(one.position == two.position);
    CHECK(one.velocity == two.velocity);
    CHECK(one.density == two.density);
  }
}
