#pragma once
// The energy budget of the fluid particles: kinetic and elastic energy per phase
// and the potential energy in the gravity field,
//   K_k = sum_{i in k} m_i |u_i|^2 / 2,   E_k = sum_{i in k} m_i e_k(rho_i),   P = -sum_i m_i g .
//   x_i,
// e_k the elastic energy per unit mass of phase k's EOS (Eos::elastic_energy).
// Without dissipation (no artificial or laminar viscosity, no XSPH, no density
// re-initialisation) K + P + E is a constant of both formulations' equations of
// motion (eqs. 1, 6 + 8 and 1, 10 + 11): d E/dt = sum_i m_i p_i/rho_i^2 d rho_i/dt
// is minus the work of the pressure forces, pair by pair.

#include <vector>

#include "sph/particles.hpp"
#include "sph/physics.hpp"

namespace sph {

struct EnergyBudget {
  std::vector<double> kinetic, elastic;  // per phase
  double potential = 0.0;                // origin at x = 0

  double kinetic_total() const { return sum(kinetic); }
  double elastic_total() const { return sum(elastic); }
  double total() const { return kinetic_total() + potential + elastic_total(); }

 private:
  static double sum(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s;
  }
};

template <int D>
EnergyBudget energy_budget(const Particles<D>& p, const PhysicsConfig<D>& physics) {
  EnergyBudget e;
  e.kinetic.assign(physics.phases.size(), 0.0);
  e.elastic.assign(physics.phases.size(), 0.0);
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    const PhaseId k = p.phase[i];
    e.kinetic[k] += 0.5 * p.mass[i] * norm2(p.velocity[i]);
    e.elastic[k] += p.mass[i] * physics.phases[k].eos.elastic_energy(p.density[i]);
    double gx = 0.0;
    for (int a = 0; a < D; ++a) gx += physics.gravity[a] * p.position[i][a];
    e.potential -= p.mass[i] * gx;
  }
  return e;
}

}  // namespace sph
