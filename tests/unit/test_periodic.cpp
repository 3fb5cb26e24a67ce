// Periodic axes in the time loop: a particle that crosses a periodic side between
// two neighbour-list builds keeps its neighbours across that side.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "sph/formulations/formulation.hpp"
#include "sph/solver.hpp"

using namespace sph;

namespace {

// A perfect lattice of one phase at uniform density, translating uniformly through a
// doubly periodic box: every pair sum cancels by symmetry, so any kick comes from a
// lost or doubled pair.
Case<2> translating_lattice(const std::string& formulation, Vec2 velocity) {
  Case<2> c;
  const int n = 16;
  const double L = 1.0, dx = L / n;
  c.physics.formulation = formulation;
  c.physics.dx = dx;
  c.physics.h = 1.5 * dx;
  c.physics.phases = {Phase{"fluid", Eos(1.0, 10.0, 7.0, 2.0)}};  // p = 2 everywhere
  c.boundaries.domain = {Vec2{{0.0, 0.0}}, Vec2{{L, L}}};
  c.boundaries.side[0] = {SideKind::Periodic, SideKind::Periodic};
  c.boundaries.side[1] = {SideKind::Periodic, SideKind::Periodic};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      c.particles.add(Vec2{{(i + 0.5) * dx, (j + 0.5) * dx}}, velocity, 1.0, dx * dx, 0);
  return c;
}

}  // namespace

TEST_CASE("particles crossing a periodic side between list builds keep their neighbours",
          "[solver][periodic]") {
  for (const std::string& formulation : formulation_names()) {
    const Vec2 u0{{0.37, -0.21}};
    Solver<2> s(translating_lattice(formulation, u0));
    // Far enough for every particle to cross a side several lists apart.
    while (s.time() < 0.2) REQUIRE(s.step(1e9));
    const auto& p = s.particles();
    double dv = 0.0, drho = 0.0;
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      dv = std::max(dv, norm(p.velocity[i] - u0));
      drho = std::max(drho, std::abs(p.density[i] - 1.0));
    }
    INFO(formulation);
    CHECK(dv < 1e-10);
    CHECK(drho < 1e-10);
  }
}
