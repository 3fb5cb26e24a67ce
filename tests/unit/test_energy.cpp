// The energy budget (sph/energy.hpp): the elastic energy of eq. 2 in closed form,
// and its conservation with kinetic energy by both formulations' equations of motion.

#include <catch2/catch.hpp>
#include <cmath>

#include "sph/energy.hpp"
#include "sph/solver.hpp"
#include "test_support.hpp"

using namespace sph;

TEST_CASE("elastic energy of eq. 2: the integral of p/rho^2, in closed form", "[energy][eos]") {
  for (double gamma : {1.0, 1.4, 7.0})
    for (double background : {0.0, 0.7}) {
      const Eos e(0.8, 12.0, gamma, background);
      CHECK(e.elastic_energy(0.8) == 0.0);
      for (double rho : {0.6, 0.79, 0.8001, 0.85, 1.1}) {
        // Simpson's rule on 2000 intervals: error ~ (rho - rho0)^5 p''''/rho^2 / 2000^4,
        // negligible.
        const int m = 2000;
        const double a = 0.8, step = (rho - a) / m;
        double sum = 0.0;
        for (int k = 0; k <= m; ++k) {
          const double r = a + k * step;
          const double f = e.pressure(r) / (r * r);
          sum += (k == 0 || k == m ? 1.0 : k % 2 ? 4.0 : 2.0) * f;
        }
        const double quadrature = sum * step / 3.0;
        INFO("gamma " << gamma << ", background " << background << ", rho " << rho);
        CHECK(e.elastic_energy(rho) == Approx(quadrature).epsilon(1e-10).margin(1e-14));
        // de/drho = p/rho^2 (central difference, O(eps^2) = 1e-12 relative).
        const double eps = 1e-6 * rho;
        CHECK((e.elastic_energy(rho + eps) - e.elastic_energy(rho - eps)) / (2.0 * eps) ==
              Approx(e.pressure(rho) / (rho * rho)).epsilon(1e-6).margin(1e-9));
      }
    }
}

TEST_CASE("kinetic + elastic energy is conserved to the time error O(dt^2) by both formulations",
          "[energy][formulation]") {
  // A periodic two-phase box (no walls, no gravity, no dissipative term) with random
  // velocities: eqs. 6 + 8 and 10 + 11 conserve K + E exactly in continuous time, so
  // the change over a fixed time is the integrator's error, second order for Verlet:
  // halving dt divides it by 4. The observed factor must be 4 within the next
  // order's share, which we bound by a factor 2 either way (order in [1.5, 2.5] at
  // least: log2 of the factor).
  for (const char* formulation : {"monaghan", "colagrossi_landrini"}) {
    auto drift = [&](double dt) {
      Case<2> c = test::periodic_two_phase_box(0.1, 0.002, 3, formulation, 20);
      for (auto& v : c.particles.velocity) v = v * 0.3;
      c.physics.cfl = 2.0;  // the step is set by dt_max below, not the acoustic limit
      c.physics.force_dt_factor = 1e9;
      Solver<2> s(std::move(c));
      const double e0 = energy_budget(s.particles(), s.physics()).total();
      const double t_end = 0.05;
      while (s.time() < t_end * (1.0 - 1e-12)) REQUIRE(s.step(std::min(dt, t_end - s.time())));
      return std::abs(energy_budget(s.particles(), s.physics()).total() - e0);
    };
    const double dt = 2e-4;  // well inside the acoustic limit cfl h/c = 0.25 * 0.07 / 10 = 1.75e-3
    const double coarse = drift(dt), fine = drift(0.5 * dt);
    INFO(formulation << ": |dE| " << coarse << " at dt, " << fine << " at dt/2");
    CHECK(fine > 0.0);
    const double order = std::log2(coarse / fine);
    CHECK(order > 1.5);
    CHECK(order < 2.5);
  }
}
