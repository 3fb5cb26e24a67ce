// Surface tension (surface_tension.hpp): the CSF force on a flat and a circular
// interface, momentum conservation of both models, the cohesion calibration.

#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <random>

#include "sph/solver.hpp"
#include "sph/surface_tension.hpp"
#include "sph/formulations/formulation.hpp"
#include "test_support.hpp"

using namespace sph;

namespace {
// Every registered formulation that has a CSF form.
std::vector<std::string> csf_formulations() {
  std::vector<std::string> names;
  for (const FormulationEntry& f : all_formulations())
    if (f.make_csf) names.emplace_back(f.info.name);
  return names;
}
}  // namespace

namespace {

constexpr double pi = std::numbers::pi;

// A periodic unit square on the lattice of spacing 1/n (optionally jittered);
// phase 0 where inside(x, y), with densities rho0 (phase 0) and ratio * rho0.
Case<2> lattice_box(int n, double ratio, const std::function<bool(double, double)>& inside,
                    double sigma, SurfaceTensionModel model, const std::string& formulation,
                    double jitter = 0.0, unsigned seed = 1, double h_over_dx = 1.4) {
  Case<2> c;
  const double dx = 1.0 / n;
  c.physics.formulation = formulation;
  c.physics.dx = dx;
  c.physics.h = h_over_dx * dx;
  c.physics.surface_tension = sigma;
  c.physics.surface_tension_model = model;
  c.physics.phases = {Phase{"heavy", Eos(1.0, 10.0, 7.0, 0.0)},
                      Phase{"light", Eos(ratio, 10.0, 1.4, 0.0)}};
  c.boundaries.domain = {Vec2{{0.0, 0.0}}, Vec2{{1.0, 1.0}}};
  c.boundaries.side[0] = {SideKind::Periodic, SideKind::Periodic};
  c.boundaries.side[1] = {SideKind::Periodic, SideKind::Periodic};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter * dx, jitter * dx);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      const PhaseId ph = inside(x, y) ? 0 : 1;
      const double rho = c.physics.phases[ph].eos.rho0();
      c.particles.add(Vec2{{x + u(rng), y + u(rng)}}, Vec2{}, rho, rho * dx * dx, ph);
    }
  return c;
}

struct SurfaceResult {
  std::vector<Vec2> acceleration;  // of the surface force alone
  std::vector<Vec2> colour_gradient;
};

SurfaceResult surface_force(Case<2>& c) {
  Particles<2>& p = c.particles;
  const double radius = c.physics.interaction_support();
  CellGrid<2> grid(c.boundaries.domain, radius, c.boundaries.periodic_axes());
  grid.build(p.position.data(), p.size());
  NeighbourList<2> list;
  list.build(grid, p.position.data(), p.fluid_count, radius);
  GhostGenerator<2> ghosts(c.boundaries, radius, c.physics.gravity);
  auto st = make_surface_tension(c.physics);
  REQUIRE(st);
  Rates<2> rates;
  rates.resize(p.fluid_count, false);
  for (auto& a : rates.acceleration) a = Vec2{};
  // The number-density formulations' CSF weights by V = 1/sigma (and their density is m sigma).
  std::vector<double> sigma;
  if (formulation(c.physics.formulation).traits.number_density) {
    make_pair_forces(c.physics)->number_density({p, list}, sigma);
    if (formulation(c.physics.formulation).traits.density_by_summation)
      for (std::size_t i = 0; i < p.fluid_count; ++i) p.density[i] = p.mass[i] * sigma[i];
  }
  st->add({p, list, nullptr, sigma.empty() ? nullptr : sigma.data()}, ghosts, rates);
  return {rates.acceleration, st->colour_gradient()};
}

}  // namespace

TEST_CASE("no surface tension object when sigma = 0", "[surface_tension]") {
  PhysicsConfig<2> c;
  c.h = 0.1;
  c.phases = {Phase{"a", Eos(1.0, 10.0, 7.0, 0.0)}};
  CHECK(make_surface_tension(c) == nullptr);
  CHECK(c.interaction_support() == c.support());
}

TEST_CASE("CSF force on a flat lattice interface vanishes", "[surface_tension]") {
  for (const std::string& formulation : csf_formulations())
    for (double ratio : {1.0, 0.1}) {
      Case<2> c = lattice_box(
          32, ratio, [](double, double y) { return y < 0.5; }, 1.0, SurfaceTensionModel::Csf,
          formulation);
      const SurfaceResult r = surface_force(c);
      double max_a = 0.0, max_n = 0.0;
      for (std::size_t i = 0; i < r.acceleration.size(); ++i) {
        max_a = std::max(max_a, norm(r.acceleration[i]));
        max_n = std::max(max_n, norm(r.colour_gradient[i]));
      }
      INFO("ratio " << ratio);
      // The colour gradient is of order 1/h there; the force is zero up to rounding
      // (the stress is tangential, uniform along each lattice row).
      CHECK(max_n > 0.3 / c.physics.h);
      CHECK(max_a < 1e-9 * 1.0 / (ratio * c.physics.h * c.physics.h));
    }
}

TEST_CASE("CSF on a circle: total inward force 2 pi sigma, i.e. curvature 1/R",
          "[surface_tension]") {
  // The inward force integrated over the plane is sigma int kappa delta dA = 2 pi sigma
  // for any interface profile. Its discrete value, as an effective curvature
  // kappa_eff = sum_i m_i a_i.(-e_r) / (2 pi R sigma), against 1/R (R = 0.25).
  // Measured: at h/dx = 1.4, kappa_eff R = 0.966-0.971 for R/dx = 8..32, a deficit that
  // does not fall with R/dx: the lattice sum sum_j V_j x_ij grad W_ij differs from -I
  // by ~3% at h/dx = 1.4 (it integrates |n| across a flat interface to 0.97); at
  // h/dx = 2.5, 0.985 (R/dx = 8) to 0.997 (R/dx = 32). Bands: 4% at h/dx = 1.4,
  // 1% at h/dx = 2.5 from R/dx = 16.
  const double R = 0.25;
  struct Level {
    int n;
    double h_over_dx, tolerance;
  };
  for (const Level level : {Level{32, 1.4, 0.04}, Level{64, 1.4, 0.04}, Level{128, 1.4, 0.04},
                            Level{64, 2.5, 0.01}, Level{128, 2.5, 0.01}}) {
    Case<2> c = lattice_box(
        level.n, 1.0,
        [&](double x, double y) { return (x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) < R * R; },
        1.0, SurfaceTensionModel::Csf, std::string("colagrossi_landrini"), 0.0, 1,
        level.h_over_dx);
    const SurfaceResult r = surface_force(c);
    const Particles<2>& p = c.particles;
    double inward = 0.0;
    Vec2 total{};
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      const Vec2 e = p.position[i] - Vec2{{0.5, 0.5}};
      inward -= p.mass[i] * dot(r.acceleration[i], e) / norm(e);
      total += p.mass[i] * r.acceleration[i];
    }
    const double kappa_eff = inward / (2.0 * pi * R * 1.0);
    INFO("R/dx = " << R * level.n << ", h/dx = " << level.h_over_dx
                   << ": kappa_eff R = " << kappa_eff * R);
    CHECK(kappa_eff * R == Approx(1.0).epsilon(level.tolerance));
    CHECK(norm(total) < 1e-12 * inward);
  }
}

TEST_CASE("both surface tension models conserve momentum on a disordered drop",
          "[surface_tension]") {
  for (auto model : {SurfaceTensionModel::Csf, SurfaceTensionModel::Cohesion})
    for (const std::string& formulation : csf_formulations()) {
      Case<2> c = lattice_box(
          30, 0.2,
          [](double x, double y) { return (x - 0.4) * (x - 0.4) + (y - 0.55) * (y - 0.55) < 0.06; },
          0.7, model, formulation, 0.25, 3);
      // Densities off their rest values, so that the formulations' weights differ.
      std::mt19937 rng(5);
      std::uniform_real_distribution<double> u(-0.02, 0.02);
      for (auto& rho : c.particles.density) rho *= 1.0 + u(rng);
      const SurfaceResult r = surface_force(c);
      Vec2 total{};
      double scale = 0.0;
      for (std::size_t i = 0; i < c.particles.fluid_count; ++i) {
        total += c.particles.mass[i] * r.acceleration[i];
        scale += c.particles.mass[i] * norm(r.acceleration[i]);
      }
      INFO("model " << static_cast<int>(model) << " formulation " << formulation);
      CHECK(scale > 0.0);
      CHECK(norm(total) < 1e-12 * scale);
    }
}

TEST_CASE("cohesion: flat interface force is normal and pulls each phase to itself",
          "[surface_tension]") {
  Case<2> c = lattice_box(
      32, 0.5, [](double, double y) { return y < 0.5; }, 1.0, SurfaceTensionModel::Cohesion,
      std::string("colagrossi_landrini"));
  const SurfaceResult r = surface_force(c);
  const Particles<2>& p = c.particles;
  double max_tangential = 0.0, max_normal = 0.0;
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    max_tangential = std::max(max_tangential, std::abs(r.acceleration[i][0]));
    max_normal = std::max(max_normal, std::abs(r.acceleration[i][1]));
    const double y = p.position[i][1];
    // Near the interface y = 0.5, phase 0 (below) is pulled down, phase 1 up.
    if (std::abs(y - 0.5) < 0.5 / 32 + 1e-12)
      CHECK((p.phase[i] == 0 ? -1.0 : 1.0) * r.acceleration[i][1] > 0.0);
  }
  CHECK(max_normal > 0.0);
  CHECK(max_tangential < 1e-9 * max_normal);
}

TEST_CASE("cohesion first moment M1 = 4 int r^2 W dr", "[surface_tension]") {
  // Wendland C2 in 2D, support 2H: int_0^2H r^2 W dr = (7/(4 pi)) H int_0^2 q^2 (1-q/2)^4 (2q+1) dq
  // = (7/(4 pi)) H (4/21) (the polynomial integrated exactly), so M1 = 4 H / (3 pi).
  const double H = 0.3;
  CHECK(cohesion_first_moment(KernelKind::WendlandC2, H) ==
        Approx(4.0 * H / (3.0 * pi)).epsilon(1e-9));
  // Cubic spline: the same scaling with H.
  CHECK(cohesion_first_moment(KernelKind::CubicSpline, 2.0 * H) ==
        Approx(2.0 * cohesion_first_moment(KernelKind::CubicSpline, H)).epsilon(1e-9));
}

TEST_CASE("with surface tension one and two threads give bitwise identical results",
          "[surface_tension][solver]") {
  for (auto model : {SurfaceTensionModel::Csf, SurfaceTensionModel::Cohesion}) {
    auto run = [&](int threads) {
      omp_set_num_threads(threads);
      Case<2> c = lattice_box(
          24, 0.1,
          [](double x, double y) { return std::abs(x - 0.5) < 0.2 && std::abs(y - 0.5) < 0.2; },
          0.05, model, std::string("colagrossi_landrini"), 0.1, 7);
      Solver<2> s(std::move(c));
      for (int k = 0; k < 40; ++k) s.step(1e9);
      return s.particles();
    };
    const Particles<2> one = run(1), two = run(2);
    const std::size_t n = one.fluid_count;
    CHECK(std::memcmp(one.position.data(), two.position.data(), n * sizeof(Vec2)) == 0);
    CHECK(std::memcmp(one.velocity.data(), two.velocity.data(), n * sizeof(Vec2)) == 0);
    CHECK(std::memcmp(one.density.data(), two.density.data(), n * sizeof(double)) == 0);
  }
  omp_set_num_threads(omp_get_num_procs());
}
