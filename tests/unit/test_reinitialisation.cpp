// Density re-initialisation (solver/core/src/reinitialisation.cpp), within each
// phase and with the mirror particles of the walls:
//   MLS (first order) reproduces a density field linear in x exactly;
//   Shepard reproduces a constant field exactly, and on a linear field errs by
//   exactly grad rho . delta_i, delta_i = sum_j V_j W_ij (x_j - x_i) / sum_j V_j W_ij,
//   the centroid offset of the kernel over the particle's own phase: zero where
//   that neighbourhood is symmetric, about h/2 at a phase interface (the limit
//   that repeated Shepard re-initialisation meets in a hydrostatic column,
//   docs/verification/ablation.md).

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <random>

#include "sph/boundaries.hpp"
#include "sph/cell_grid.hpp"
#include "sph/neighbour_list.hpp"
#include "sph/rates.hpp"

using namespace sph;

namespace {

constexpr int n = 24;
constexpr double dx = 1.0 / n, interface_y = 0.5;

using Field = std::function<double(const Vec2&, PhaseId)>;

struct Setup {
  PhysicsConfig<2> physics;
  Boundaries<2> boundaries;
  Particles<2> particles;
  NeighbourList<2> list;
};

// Jittered lattice in the unit box, walls on all sides (free slip), phase 0 below
// y = 0.5 and phase 1 above; density from `field`, masses with a spread so that
// the volumes V_j = m_j/rho_j differ from particle to particle.
Setup make_setup(const Field& field, DensityReinit method) {
  Setup s;
  s.physics.kernel = KernelKind::WendlandC2;
  s.physics.dx = dx;
  s.physics.h = 1.5 * dx;
  s.physics.density_reinit = method;
  s.physics.phases = {Phase{"heavy", Eos(1.0, 10.0, 7.0, 0.0)},
                      Phase{"light", Eos(0.1, 30.0, 1.4, 0.0)}};
  s.boundaries.domain = {Vec2{{0.0, 0.0}}, Vec2{{1.0, 1.0}}};
  s.boundaries.side[0] = {SideKind::FreeSlip, SideKind::FreeSlip};
  s.boundaries.side[1] = {SideKind::FreeSlip, SideKind::FreeSlip};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.2 * dx, 0.2 * dx), spread(0.9, 1.1);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 x{{(i + 0.5) * dx + jitter(rng), (j + 0.5) * dx + jitter(rng)}};
      const PhaseId ph = x[1] < interface_y ? 0 : 1;
      const double rho = field(x, ph);
      s.particles.add(x, Vec2{}, rho, rho * dx * dx * spread(rng), ph);
    }
  Particles<2>& p = s.particles;
  for (std::size_t i = 0; i < p.fluid_count; ++i)
    p.pressure[i] = s.physics.phases[p.phase[i]].eos.pressure(p.density[i]);
  // Mirror particles as the solver makes them (no gravity: a mirror carries its source's density).
  const double radius = s.physics.support() * 1.2;
  GhostGenerator<2> ghosts(s.boundaries, radius, Vec2{});
  std::vector<Eos> eos;
  for (const auto& ph : s.physics.phases) eos.push_back(ph.eos);
  ghosts.generate(p, eos);
  Box<2> region = s.boundaries.domain;
  for (int a = 0; a < 2; ++a) {
    region.lo[a] -= radius;
    region.hi[a] += radius;
  }
  CellGrid<2> grid(region, radius, s.boundaries.periodic_axes());
  grid.build(p.position.data(), p.size());
  s.list.build(grid, p.position.data(), p.fluid_count, radius);
  return s;
}

std::vector<double> reinitialised(Setup& s) {
  std::vector<double> out;
  reinitialise_density(s.physics, NeighbourContext<2>{s.particles, s.list}, out);
  return out;
}

double distance_to_side_walls(const Vec2& x) {
  return std::min(x[0], 1.0 - x[0]);
}

// The kernel-weighted centroid offset over the particle's own phase, mirrors included.
Vec2 centroid_offset(const Setup& s, std::size_t i) {
  const Particles<2>& p = s.particles;
  Vec2 sum{};
  double weight = 0.0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.phase[j] != p.phase[i]) continue;
    const Vec2 d = p.position[j] - p.position[i];
    const double r = std::sqrt(norm2(d));
    if (r >= s.physics.support()) continue;
    const double h = s.physics.h, q = r / h;
    const double W =
        std::pow(1.0 - 0.5 * q, 4) * (2.0 * q + 1.0);  // Wendland C2 up to its constant
    const double V = p.mass[j] / p.density[j];
    sum = sum + d * (V * W);
    weight += V * W;
  }
  return sum * (1.0 / weight);
}

}  // namespace

TEST_CASE("MLS re-initialisation is exact on a density field linear in x, mirrors included",
          "[reinitialisation]") {
  // Linear in x only: the mirror particles of the bottom and top walls carry the
  // field's own value at their position, so particles next to those walls count.
  const Field field = [](const Vec2& x, PhaseId ph) {
    return (ph == 0 ? 1.0 : 0.1) * (1.0 + 0.05 * (x[0] - 0.5));
  };
  Setup s = make_setup(field, DensityReinit::Mls);
  REQUIRE(s.particles.ghost_count() > 0);
  const std::vector<double> rho = reinitialised(s);
  int checked = 0, next_to_bottom_or_top = 0;
  for (std::size_t i = 0; i < s.particles.fluid_count; ++i) {
    const Vec2& x = s.particles.position[i];
    if (distance_to_side_walls(x) < s.physics.support())
      continue;  // mirrors there carry the mirrored x
    const double exact = field(x, s.particles.phase[i]);
    INFO("particle at " << x[0] << ", " << x[1]);
    CHECK(rho[i] == Approx(exact).epsilon(1e-12));
    ++checked;
    next_to_bottom_or_top += std::min(x[1], 1.0 - x[1]) < s.physics.support();
  }
  CHECK(checked > 300);
  CHECK(next_to_bottom_or_top > 60);
}

TEST_CASE("MLS re-initialisation is exact on a linear field at a phase interface",
          "[reinitialisation]") {
  // Linear in x and y, with a jump between the phases: the neighbourhood of an
  // interface particle is one-sided (own phase only), and first-order MLS is still exact.
  const Field field = [](const Vec2& x, PhaseId ph) {
    return (ph == 0 ? 1.0 : 0.1) * (1.0 + 0.05 * (x[0] - 0.5) - 0.08 * (x[1] - 0.5));
  };
  Setup s = make_setup(field, DensityReinit::Mls);
  const std::vector<double> rho = reinitialised(s);
  int at_interface = 0;
  for (std::size_t i = 0; i < s.particles.fluid_count; ++i) {
    const Vec2& x = s.particles.position[i];
    const double wall = std::min(distance_to_side_walls(x), std::min(x[1], 1.0 - x[1]));
    if (wall < s.physics.support()) continue;  // the mirrors carry mirrored, not extended, values
    CHECK(rho[i] == Approx(field(x, s.particles.phase[i])).epsilon(1e-12));
    at_interface += std::abs(x[1] - interface_y) < s.physics.support();
  }
  CHECK(at_interface > 50);
}

TEST_CASE(
    "Shepard re-initialisation: exact on a constant field, off by grad rho . delta on a linear one",
    "[reinitialisation]") {
  SECTION("constant per phase, everywhere, mirrors included") {
    const Field field = [](const Vec2&, PhaseId ph) { return ph == 0 ? 1.0 : 0.1; };
    Setup s = make_setup(field, DensityReinit::Shepard);
    const std::vector<double> rho = reinitialised(s);
    for (std::size_t i = 0; i < s.particles.fluid_count; ++i)
      CHECK(rho[i] == Approx(field(s.particles.position[i], s.particles.phase[i])).epsilon(1e-13));
  }
  SECTION("linear: the error is the centroid offset's, large at the interface") {
    const Vec2 gradient{{0.05, -0.08}};
    const Field field = [&](const Vec2& x, PhaseId ph) {
      return (ph == 0 ? 1.0 : 0.1) *
             (1.0 + gradient[0] * (x[0] - 0.5) + gradient[1] * (x[1] - 0.5));
    };
    Setup s = make_setup(field, DensityReinit::Shepard);
    const std::vector<double> rho = reinitialised(s);
    double largest_interface_offset = 0.0;
    for (std::size_t i = 0; i < s.particles.fluid_count; ++i) {
      const Vec2& x = s.particles.position[i];
      const double wall = std::min(distance_to_side_walls(x), std::min(x[1], 1.0 - x[1]));
      if (wall < s.physics.support()) continue;
      const PhaseId ph = s.particles.phase[i];
      const double scale = ph == 0 ? 1.0 : 0.1;
      const Vec2 delta = centroid_offset(s, i);
      const double predicted =
          field(x, ph) + scale * (gradient[0] * delta[0] + gradient[1] * delta[1]);
      CHECK(rho[i] == Approx(predicted).epsilon(1e-12));
      if (std::abs(x[1] - interface_y) < dx)
        largest_interface_offset = std::max(largest_interface_offset, std::abs(delta[1]));
    }
    // At the interface the own-phase neighbourhood is a half disc: its centroid lies
    // about 4/(3 pi) of the support radius 2h = 3 dx away, ~1.3 dx; a tenth of that is a safe
    // floor.
    CHECK(largest_interface_offset > 0.13 * dx);
  }
}
