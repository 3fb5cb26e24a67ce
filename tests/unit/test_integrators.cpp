// The time integrators on ordinary differential equations, through the same Stepping the
// solver hands them: exactness where the scheme is exact, the order where it is not, and the
// two-step Verlet's carried state (reorder, restart, checkpoint).

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include "sph/checkpoint.hpp"
#include "sph/integrators/integrator.hpp"

using namespace sph;

namespace {

// n free particles; `rhs` sets their rates from the state (the solver's evaluation).
template <class Rhs>
struct System {
  Particles<2> p;
  Rates<2> r;
  Rhs rhs;

  System(std::size_t n, Rhs f) : rhs(f) {
    for (std::size_t i = 0; i < n; ++i)
      p.add(Vec2{{0.1 * double(i) + 1.0, -0.05 * double(i)}}, Vec2{{0.3, 0.2 * double(i)}},
            1.0 + 0.01 * double(i), 1.0, 0);
    p.fluid_count = n;
    r.resize(n, false);
  }
  void evaluate(RatePart) { rhs(p, r); }
  // One step as the solver takes it: rates at the start where the scheme needs them.
  void step(Integrator<2>& integrator, double dt) {
    Stepping<2> s{p, r, [this](RatePart part) { evaluate(part); }};
    if (integrator.needs_rates_at_start()) evaluate(RatePart::All);
    integrator.step(s, dt);
  }
};

template <class Rhs>
System<Rhs> make_system(std::size_t n, Rhs f) {
  return System<Rhs>(n, f);
}

// dt varying from step to step, as the solver's stable step does.
double varying_dt(int k) {
  return 0.01 * (1.0 + 0.3 * std::sin(0.7 * k));
}

}  // namespace

TEST_CASE("every integrator is exact for a constant acceleration and density rate, at a varying dt",
          "[integrator]") {
  // x = x0 + v0 t + g t^2/2, v = v0 + g t, rho = rho0 + c t: a polynomial of degree two that
  // each scheme reproduces (Verlet's drifts average v_n and v_{n+1}; the two-step Verlet's
  // centred difference over dt_{n-1} + dt_n is exact for a linear v). Rounding only:
  // 100 steps of O(1) values, 1e-12.
  const Vec2 g{{0.5, -9.81}};
  const double c = 0.3;
  for (const IntegratorInfo& info : integrators()) {
    INFO(info.name);
    auto sys = make_system(3, [&](Particles<2>& p, Rates<2>& r) {
      for (std::size_t i = 0; i < p.fluid_count; ++i) {
        r.acceleration[i] = g;
        r.density_rate[i] = c;
      }
    });
    const Particles<2> start = sys.p;
    auto integrator = info.make();
    if (!integrator->needs_rates_at_start()) sys.evaluate(RatePart::All);
    double t = 0.0;
    for (int k = 0; k < 100; ++k) {
      const double dt = varying_dt(k);
      sys.step(*integrator, dt);
      t += dt;
    }
    for (std::size_t i = 0; i < 3; ++i)
      for (int a = 0; a < 2; ++a) {
        const double x = start.position[i][a] + start.velocity[i][a] * t + 0.5 * g[a] * t * t;
        CHECK(sys.p.position[i][a] == Approx(x).margin(1e-12));
        CHECK(sys.p.velocity[i][a] == Approx(start.velocity[i][a] + g[a] * t).margin(1e-12));
      }
    for (std::size_t i = 0; i < 3; ++i)
      CHECK(sys.p.density[i] == Approx(start.density[i] + c * t).margin(1e-12));
  }
}

TEST_CASE("every integrator converges at its order on an oscillator", "[integrator]") {
  // x'' = -x in each component, rho' = u_x (so rho - x stays constant): the error at t = 4
  // with dt and dt/2 gives the observed order log2(e(dt)/e(dt/2)). Nominal orders: Verlet and
  // the midpoint rule 2, RK4 4; the two-step Verlet is second order between its Euler steps
  // and first order through them, so its order lies between 1 and 2. The window is the
  // nominal range widened by half an order either way for the next order's share (at dt =
  // 0.02 the first neglected term is (omega dt)^2 = 4e-4 of the leading one for the
  // one-step schemes; the two-step Verlet's two terms are of a similar size).
  const std::map<std::string, std::pair<double, double>> nominal = {{"verlet", {2, 2}},
                                                                    {"predictor_corrector", {2, 2}},
                                                                    {"rk4", {4, 4}},
                                                                    {"verlet_leapfrog", {1, 2}}};
  for (const IntegratorInfo& info : integrators()) {
    INFO(info.name);
    REQUIRE(nominal.count(std::string(info.name)) == 1);  // a new scheme names its order here
    const auto error = [&](double dt) {
      auto sys = make_system(2, [](Particles<2>& p, Rates<2>& r) {
        for (std::size_t i = 0; i < p.fluid_count; ++i) {
          r.acceleration[i] = -1.0 * p.position[i];
          r.density_rate[i] = p.velocity[i][0];
        }
      });
      const Particles<2> start = sys.p;
      auto integrator = info.make();
      if (!integrator->needs_rates_at_start()) sys.evaluate(RatePart::All);
      const double t_end = 4.0;
      const int steps = static_cast<int>(std::lround(t_end / dt));
      for (int k = 0; k < steps; ++k) sys.step(*integrator, dt);
      double e = 0.0;
      for (std::size_t i = 0; i < 2; ++i) {
        for (int a = 0; a < 2; ++a) {
          const double x0 = start.position[i][a], v0 = start.velocity[i][a];
          e = std::max(
              e, std::abs(sys.p.position[i][a] - (x0 * std::cos(t_end) + v0 * std::sin(t_end))));
          e = std::max(
              e, std::abs(sys.p.velocity[i][a] - (v0 * std::cos(t_end) - x0 * std::sin(t_end))));
        }
        const double rho = start.density[i] + sys.p.position[i][0] - start.position[i][0];
        e = std::max(e, std::abs(sys.p.density[i] - rho));
      }
      return e;
    };
    const double coarse = error(0.02), fine = error(0.01);
    const double order = std::log2(coarse / fine);
    INFO("error " << coarse << " at dt 0.02, " << fine << " at 0.01: order " << order);
    const auto [low, high] = nominal.at(std::string(info.name));
    CHECK(order > low - 0.5);
    CHECK(order < high + 0.5);
  }
}

TEST_CASE(
    "the two-step Verlet carries its previous state through reorders, restarts and checkpoints",
    "[integrator]") {
  const auto oscillator = [](Particles<2>& p, Rates<2>& r) {
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      r.acceleration[i] = -1.0 * p.position[i];
      r.density_rate[i] = p.velocity[i][0];
    }
  };
  const IntegratorInfo& info = integrator("verlet_leapfrog");
  const int steps = 57;  // past the Euler step at 40

  auto reference = make_system(4, oscillator);
  auto straight = info.make();
  for (int k = 0; k < steps; ++k) reference.step(*straight, varying_dt(k));

  SECTION("reordered with the particles, the same sums for each particle") {
    auto sys = make_system(4, oscillator);
    auto scheme = info.make();
    const std::uint32_t perm[4] = {2, 0, 3, 1};  // new k holds old perm[k]
    std::vector<Vec2> scratch;
    for (int k = 0; k < steps; ++k) {
      if (k == 23) {
        apply_permutation(perm, 4, sys.p.position, scratch);
        apply_permutation(perm, 4, sys.p.velocity, scratch);
        apply_permutation(perm, 4, sys.p.density, scratch);
        scheme->reorder(perm, 4, scratch);
      }
      sys.step(*scheme, varying_dt(k));
    }
    for (std::size_t k = 0; k < 4; ++k) {
      CHECK(sys.p.position[k] == reference.p.position[perm[k]]);
      CHECK(sys.p.velocity[k] == reference.p.velocity[perm[k]]);
      CHECK(sys.p.density[k] == reference.p.density[perm[k]]);
    }
  }
  SECTION("a restart makes the next step an Euler step") {
    // After a restart at step 23, v_24 = v_23 + dt a_23 (Euler) instead of v_22 + 2 dt a_23.
    auto sys = make_system(4, oscillator);
    auto scheme = info.make();
    for (int k = 0; k < 23; ++k) sys.step(*scheme, varying_dt(k));
    const Particles<2> before = sys.p;
    scheme->restart();
    sys.step(*scheme, varying_dt(23));
    // (Approx: whether the compiler fuses the multiply-add may differ between here and there.)
    for (std::size_t i = 0; i < 4; ++i)
      for (int a = 0; a < 2; ++a)
        CHECK(
            sys.p.velocity[i][a] ==
            Approx(before.velocity[i][a] - varying_dt(23) * before.position[i][a]).epsilon(1e-14));
  }
  SECTION("a checkpoint continues bitwise") {
    auto sys = make_system(4, oscillator);
    auto scheme = info.make();
    for (int k = 0; k < 23; ++k) sys.step(*scheme, varying_dt(k));
    StateWriter w;
    scheme->write_state(w);
    const std::string state = w.take();
    auto restored = info.make();
    StateReader r(state);
    restored->read_state(r, 4);
    CHECK(r.remaining() == 0);
    for (int k = 23; k < steps; ++k) sys.step(*restored, varying_dt(k));
    for (std::size_t i = 0; i < 4; ++i) {
      CHECK(sys.p.position[i] == reference.p.position[i]);
      CHECK(sys.p.velocity[i] == reference.p.velocity[i]);
      CHECK(sys.p.density[i] == reference.p.density[i]);
    }
  }
}

TEST_CASE("the two-step Verlet's Euler steps hold a decaying mode only while lambda dt is small",
          "[integrator]") {
  // rho' = -lambda rho, the density diffusion's mode (about 0, not 1, so that the deviation
  // is not a small difference). The centred difference has the
  // parasitic root z = -lambda dt - sqrt(1 + (lambda dt)^2), |z| > 1 for any lambda > 0; the
  // Euler step every 40 steps resets it. Over one cycle (the Euler step, then 39 centred
  // ones) the state (y_n, y_{n-1}) is multiplied by M = L^39 E, L = [[-2 z, 1], [1, 0]],
  // E = [[1 - z, 0], [1, 0]] (z = lambda dt). The scheme's deviation, sampled once a cycle,
  // must grow by M's spectral radius, exactly from the first cycle on: E, so M, has rank one
  // (the Euler step forgets y_{n-1}). Rounding only: 1e-9.
  for (const double z : {0.1, 0.14, 0.21}) {
    INFO("lambda dt = " << z);
    double m[2][2] = {{1.0, 0.0}, {0.0, 1.0}};  // M = L^39 E, built step by step
    const auto times = [&m](const double a[2][2]) {
      double r[2][2];
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) r[i][j] = a[i][0] * m[0][j] + a[i][1] * m[1][j];
      std::memcpy(m, r, sizeof r);
    };
    const double euler[2][2] = {{1.0 - z, 0.0}, {1.0, 0.0}},
                 centred[2][2] = {{-2.0 * z, 1.0}, {1.0, 0.0}};
    times(euler);
    for (int k = 0; k < 39; ++k) times(centred);
    const double trace = m[0][0] + m[1][1], det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    const double radius = 0.5 * (std::abs(trace) + std::sqrt(trace * trace - 4.0 * det));

    const double lambda = 1.0, dt = z / lambda;
    auto sys = make_system(1, [lambda](Particles<2>& p, Rates<2>& r) {
      r.acceleration[0] = Vec2{};
      r.density_rate[0] = -lambda * p.density[0];
    });
    sys.p.density[0] = 1.5;
    auto scheme = integrator("verlet_leapfrog").make();
    std::vector<double> at_cycle;  // |rho| before each Euler step
    for (int k = 0; k < 40 * 14; ++k) {
      if (k % 40 == 0) at_cycle.push_back(std::abs(sys.p.density[0]));
      sys.step(*scheme, dt);
    }
    const double growth = at_cycle[13] / at_cycle[12];
    INFO("cycle radius " << radius << ", observed growth a cycle " << growth);
    CHECK(growth == Approx(radius).epsilon(1e-9));
  }
}
