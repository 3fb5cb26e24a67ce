// The full viscous stress (viscous_stress.hpp): the interface force of a shear
// across a viscosity jump, nothing where mu is uniform, momentum conservation.

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <random>

#include "sph/solver.hpp"
#include "sph/viscous_stress.hpp"

using namespace sph;

namespace {

// An n x n lattice of spacing 1 centred on the origin, phase 0 (mu_0 = 1) below y = 0 and
// phase 1 (mu_1 = mu_ratio) above, velocity u(x); open sides, or periodic ones with jitter.
Case<2> lattice(int n, double mu_ratio, const std::function<Vec2(Vec2)>& u, bool periodic = false,
                double jitter = 0.0, SideKind bottom = SideKind::Open) {
  Case<2> c;
  c.physics.dx = 1.0;
  c.physics.h = 1.5;
  c.physics.viscous_stress = ViscousStressForm::Full;
  c.physics.phases = {Phase{"heavy", Eos(1.0, 10.0, 7.0, 0.0), 1.0},
                      Phase{"light", Eos(0.5, 10.0, 1.4, 0.0), 2.0 * mu_ratio}};
  const double half = 0.5 * n;
  const SideKind side = periodic ? SideKind::Periodic : SideKind::Open;
  const double margin = periodic ? 0.0 : 1.0;
  c.boundaries.domain = {Vec2{{-half - margin, -half - margin}}, Vec2{{half + margin, half + margin}}};
  c.boundaries.side[0] = {side, side};
  c.boundaries.side[1] = {side, side};
  if (bottom != SideKind::Open) {  // a wall half a spacing below the first row
    c.boundaries.side[1][0] = bottom;
    c.boundaries.domain.lo[1] = -half;
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> shake(-jitter, jitter);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 x{{-half + i + 0.5 + shake(rng), -half + j + 0.5 + shake(rng)}};
      const PhaseId ph = x[1] < 0.0 ? 0 : 1;
      const double rho = c.physics.phases[ph].eos.rho0();
      c.particles.add(x, u(x), rho, rho, ph);
    }
  return c;
}

// The force of the term alone on the fluid particles; mirror particles for the walls of c.
std::vector<Vec2> stress_force(Case<2>& c) {
  Particles<2>& p = c.particles;
  const double radius = c.physics.support();
  GhostGenerator<2> ghosts(c.boundaries, radius, c.physics.gravity);
  const std::vector<Eos> eos{c.physics.phases[0].eos, c.physics.phases[1].eos};
  for (std::size_t i = 0; i < p.fluid_count; ++i) p.pressure[i] = eos[p.phase[i]].pressure(p.density[i]);
  ghosts.generate(p, eos);
  Box<2> region = c.boundaries.domain;
  for (int a = 0; a < 2; ++a)
    if (!c.boundaries.periodic(a)) {
      region.lo[a] -= radius;
      region.hi[a] += radius;
    }
  CellGrid<2> grid(region, radius, c.boundaries.periodic_axes());
  grid.build(p.position.data(), p.size());
  NeighbourList<2> list;
  list.build(grid, p.position.data(), p.fluid_count, radius);
  auto term = make_viscous_stress_term(c.physics);
  REQUIRE(term);
  Rates<2> rates;
  rates.resize(p.fluid_count, false);
  for (auto& a : rates.acceleration) a = Vec2{};
  const WallParticles<2> no_walls;
  term->add({p, list}, ghosts, DummyWalls<2>(no_walls, c.physics), rates);
  return rates.acceleration;
}

bool interior(const Vec2& x, double n, double room) {
  return std::abs(x[0]) < 0.5 * n - room && std::abs(x[1]) < 0.5 * n - room;
}

}  // namespace

TEST_CASE("the full viscous stress is off unless asked for and viscous", "[viscous_stress]") {
  PhysicsConfig<2> c;
  c.h = 1.0;
  c.phases = {Phase{"a", Eos(1.0, 10.0, 7.0, 0.0), 1.0}};
  CHECK(make_viscous_stress_term(c) == nullptr);  // laplacian, the default
  c.viscous_stress = ViscousStressForm::Full;
  CHECK(make_viscous_stress_term(c) != nullptr);
  c.phases[0].kinematic_viscosity = 0.0;
  CHECK(make_viscous_stress_term(c) == nullptr);  // inviscid: nothing to add
}

// u = (0, a x) across a horizontal jump of mu: the Morris term sees div(mu grad u) = 0, the
// Newtonian force is a (mu_1 - mu_0) delta(y) along x. On the lattice the renormalised
// gradient is exact, S_yx = mu a is piecewise constant, so a particle farther than the support
// from the jump feels nothing and, by the lattice's translation symmetry, the force on a
// column of particles sums to a (mu_1 - mu_0) dx M_yy exactly, with M_yy = sum_j V_j (y_j -
// y_i) d_y W_ij the lattice's own first moment (1 in the continuum): each pair across the jump
// at vertical separation s is counted s/dx times in the column.
TEST_CASE("shear across a viscosity jump: the interface force the laplacian form misses",
          "[viscous_stress]") {
  const int n = 40;
  const double a = 0.3, mu_ratio = 10.0;
  Case<2> c = lattice(n, mu_ratio, [&](Vec2 x) { return Vec2{{0.0, a * x[0]}}; });
  const std::vector<Vec2> f = stress_force(c);
  const Particles<2>& p = c.particles;
  const double support = c.physics.support();
  const KernelEvaluator<WendlandC2, 2> W(c.physics.h);
  double column = 0.0, far = 0.0, M_yy = 0.0;
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    const Vec2& x = p.position[i];
    if (!interior(x, n, 2.0 * support)) continue;
    const double force_x = p.density[i] * f[i][0];  // per unit volume
    if (std::abs(x[1]) > support + 0.5) far = std::max(far, std::abs(force_x) + std::abs(f[i][1]));
    if (x[0] == 0.5) column += force_x;  // V_i = 1
  }
  for (std::size_t j = 0; j < p.fluid_count; ++j) {  // at the particle (0.5, 0.5)
    const Vec2 d = Vec2{{0.5, 0.5}} - p.position[j];
    M_yy -= W.gradient_factor(norm(d)) * d[1] * d[1];
  }
  const double mu0 = 1.0, mu1 = mu_ratio * 0.5 * 2.0;  // rho nu of each phase
  CHECK(std::abs(M_yy - 1.0) < 0.05);  // the lattice's quadrature of a unit moment
  CHECK(column == Approx(a * (mu1 - mu0) * M_yy).epsilon(1e-10));
  CHECK(far < 1e-12);
}

// Where mu is uniform, div S = 0 for any solenoidal field. u = (y^2, x^2): S is linear, and the
// lattice's symmetric sums differentiate it exactly, so the force is zero to round-off.
TEST_CASE("no force where the viscosity is uniform", "[viscous_stress]") {
  const int n = 30;
  Case<2> c = lattice(n, 0.5 * 2.0, [](Vec2 x) { return Vec2{{x[1] * x[1], x[0] * x[0]}}; });
  // mu_1 = rho_1 nu_1 = 0.5 * 2 mu_ratio = mu_0 for mu_ratio 1: uniform.
  const std::vector<Vec2> f = stress_force(c);
  const double scale = 2.0 * 0.5 * n;  // |grad u| at the edge
  double worst = 0.0;
  for (std::size_t i = 0; i < c.particles.fluid_count; ++i)
    if (interior(c.particles.position[i], n, 2.0 * c.physics.support()))
      worst = std::max(worst, norm(f[i]));
  CHECK(worst < 1e-12 * scale);
}

// Antisymmetric pairs: sum_i m_i a_i = 0 on a jittered periodic lattice with any velocities.
TEST_CASE("the full viscous stress conserves momentum", "[viscous_stress]") {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec2> velocity;
  for (int k = 0; k < 24 * 24; ++k) velocity.push_back(Vec2{{g(rng), g(rng)}});
  std::size_t next = 0;
  Case<2> c = lattice(24, 10.0, [&](Vec2) { return velocity[next++]; }, true, 0.2);
  const std::vector<Vec2> f = stress_force(c);
  Vec2 total{};
  double scale = 0.0;
  for (std::size_t i = 0; i < c.particles.fluid_count; ++i) {
    total += c.particles.mass[i] * f[i];
    scale += c.particles.mass[i] * norm(f[i]);
  }
  REQUIRE(scale > 0.0);
  CHECK(norm(total) < 1e-13 * scale);
}

// A mirror wall whose images continue the field: no-slip images carry -u, so a field odd in
// the distance y - y0 to the wall continues through it; free-slip images (u_x, -u_y), so u_x
// even and u_y odd. With mu uniform, S is then linear across the wall and the force is zero to
// round-off next to the wall as in the bulk; a wrong sign in an image's gradient would not be.
TEST_CASE("mirror walls: the images' velocity gradient continues the field", "[viscous_stress]") {
  const int n = 24;
  const double y0 = -0.5 * n;
  struct Wall {
    SideKind kind;
    std::function<Vec2(Vec2)> u;
  };
  const Wall walls[] = {
      {SideKind::NoSlip, [&](Vec2 x) { return Vec2{{0.4 * (x[1] - y0), 0.1 * x[0] * (x[1] - y0)}}; }},
      {SideKind::FreeSlip,
       [&](Vec2 x) { return Vec2{{0.05 * (x[1] - y0) * (x[1] - y0) + 0.3 * x[0], -0.3 * (x[1] - y0)}}; }},
  };
  for (const Wall& wall : walls) {
    Case<2> c = lattice(n, 1.0, wall.u, false, 0.0, wall.kind);
    const std::vector<Vec2> f = stress_force(c);
    REQUIRE(c.particles.size() > c.particles.fluid_count);  // the images are there
    const double scale = 1.0;  // |grad u| ~ 1 over the lattice
    double worst = 0.0;
    std::size_t near_wall = 0;
    for (std::size_t i = 0; i < c.particles.fluid_count; ++i) {
      const Vec2& x = c.particles.position[i];
      if (std::abs(x[0]) > 0.5 * n - 2.0 * c.physics.support() || x[1] > 0.0) continue;
      near_wall += x[1] - y0 < c.physics.support();
      worst = std::max(worst, norm(f[i]));
    }
    CHECK(near_wall > 0);
    CHECK(worst < 1e-12 * scale);
  }
}

// Dummy wall particles below a lattice of one uniform viscosity, carrying a linear,
// solenoidal field u = (a x + b y, c x - a y) exactly (their velocities set to it, so that
// only the term's own extrapolation is tested): every fluid particle's renormalised G is the
// field's, the walls' Shepard average of it is the same constant, and the sum form then
// sees a complete lattice of equal s and gives zero force to round-off next to the wall as
// in the bulk. A wall G of zero (no extrapolation) would not: sum_j V_j F (s_i)^T d over
// the wall half of the support does not vanish where s_10 = c != 0 (checked by mutation).
TEST_CASE("dummy walls: the wall particles' velocity gradient is the fluid's, extrapolated",
          "[viscous_stress]") {
  const int n = 24;
  const double y0 = -0.5 * n, a = 0.3, b = 0.4, c_ = -0.2;
  const auto field = [&](Vec2 x) { return Vec2{{a * x[0] + b * x[1], c_ * x[0] - a * x[1]}}; };
  Case<2> c = lattice(n, 1.0, field);
  Particles<2>& p = c.particles;
  const double radius = c.physics.support();
  WallParticles<2> walls;
  for (int layer = 0; layer < 3; ++layer)
    for (int i = 0; i < n; ++i)
      walls.add(Vec2{{-0.5 * n + i + 0.5, y0 - 0.5 - layer}}, Vec2{{0.0, 1.0}}, Vec2{}, true, 1.0);
  const std::vector<Eos> eos{c.physics.phases[0].eos, c.physics.phases[1].eos};
  for (std::size_t i = 0; i < p.fluid_count; ++i) p.pressure[i] = eos[p.phase[i]].pressure(p.density[i]);
  DummyWalls<2> dummy(walls, c.physics);
  dummy.append(p);
  Box<2> region = c.boundaries.domain;
  for (int k = 0; k < 2; ++k) {
    region.lo[k] -= radius + 4.0;
    region.hi[k] += radius;
  }
  CellGrid<2> grid(region, radius, c.boundaries.periodic_axes());
  grid.build(p.position.data(), p.size());
  NeighbourList<2> list;
  list.build(grid, p.position.data(), p.fluid_count, radius);
  dummy.keep_own_phase(list, p);
  dummy.find_neighbours(grid, p, radius);
  dummy.update(p, eos, RatePart::Momentum);
  for (std::size_t j = dummy.begin(); j < p.size(); ++j) p.velocity[j] = field(p.position[j]);
  auto term = make_viscous_stress_term(c.physics);
  REQUIRE(term);
  Rates<2> rates;
  rates.resize(p.fluid_count, false);
  for (auto& f : rates.acceleration) f = Vec2{};
  const GhostGenerator<2> no_ghosts(c.boundaries, radius, c.physics.gravity);
  term->add({p, list}, no_ghosts, dummy, rates);
  double worst = 0.0;
  std::size_t near_wall = 0;
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    const Vec2& x = p.position[i];
    if (std::abs(x[0]) > 0.5 * n - 2.0 * radius || x[1] > 0.0) continue;
    near_wall += x[1] - y0 < radius;
    worst = std::max(worst, norm(rates.acceleration[i]));
  }
  CHECK(near_wall > 0);
  CHECK(worst < 1e-12);  // |grad u| ~ 0.5, mu = 1, rho = 1: forces of round-off only
}
