#pragma once
// Small builders shared by the unit tests.

#include <random>

#include "sph/case.hpp"
#include "sph/cell_grid.hpp"
#include "sph/neighbour_list.hpp"
#include "sph/formulations/formulation.hpp"
#include "sph/rates.hpp"

namespace sph::test {

// A periodic square of jittered-lattice particles, two phases split at y = L/2,
// with random velocities and densities around each phase's rho0.
inline Case<2> periodic_two_phase_box(double density_ratio, double density_noise, unsigned seed,
                                      const std::string& formulation, int n = 24) {
  Case<2> c;
  const double L = 1.0, dx = L / n;
  c.physics.formulation = formulation;
  c.physics.dx = dx;
  c.physics.h = 1.4 * dx;
  const double pb = 0.3;
  c.physics.phases = {Phase{"heavy", Eos(1.0, 10.0, 7.0, pb)},
                      Phase{"light", Eos(density_ratio, 10.0, 1.4, pb)}};
  c.boundaries.domain = {Vec2{{0.0, 0.0}}, Vec2{{L, L}}};
  c.boundaries.side[0] = {SideKind::Periodic, SideKind::Periodic};
  c.boundaries.side[1] = {SideKind::Periodic, SideKind::Periodic};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2 * dx, 0.2 * dx), unit(-1.0, 1.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const PhaseId ph = j < n / 2 ? 0 : 1;
      const double rho0 = c.physics.phases[ph].eos.rho0();
      const double rho = rho0 * (1.0 + density_noise * unit(rng));
      Vec2 x{{(i + 0.5) * dx + jitter(rng), (j + 0.5) * dx + jitter(rng)}};
      c.particles.add(x, Vec2{{unit(rng), unit(rng)}}, rho, rho0 * dx * dx, ph);
    }
  return c;
}

// Rates of all fluid particles for a case without walls (pressure from the EOS).
inline Rates<2> evaluate_rates(Case<2>& c, RatePart part = RatePart::All) {
  Particles<2>& p = c.particles;
  for (std::size_t i = 0; i < p.fluid_count; ++i)
    p.pressure[i] = c.physics.phases[p.phase[i]].eos.pressure(p.density[i]);
  CellGrid<2> grid(c.boundaries.domain, c.physics.support(), c.boundaries.periodic_axes());
  grid.build(p.position.data(), p.size());
  NeighbourList<2> list;
  list.build(grid, p.position.data(), p.fluid_count, c.physics.support());
  auto forces = make_pair_forces(c.physics);
  // The number density (and the summed density) where the formulation needs it, as the solver does.
  const FormulationTraits traits = formulation(c.physics.formulation).traits;
  std::vector<double> sigma;
  if (traits.number_density) {
    forces->number_density({p, list}, sigma);
    if (traits.density_by_summation)
      for (std::size_t i = 0; i < p.fluid_count; ++i) {
        p.density[i] = p.mass[i] * sigma[i];
        p.pressure[i] = c.physics.phases[p.phase[i]].eos.pressure(p.density[i]);
      }
  }
  Rates<2> rates;
  forces->evaluate({p, list, nullptr, traits.number_density ? sigma.data() : nullptr}, rates, part);
  return rates;
}

}  // namespace sph::test
