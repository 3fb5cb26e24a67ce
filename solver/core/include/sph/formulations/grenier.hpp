#pragma once
// Grenier, Antuono, Colagrossi, Le Touze & Alessandrini 2009 (J. Comput. Phys. 228, 8380):
// the Hamiltonian interface formulation. The volumes of the number density, V_i = 1/sigma_i,
// sigma_i = sum_j W_ij over every neighbour; the density from the continuity equation of the
// particle volume (GPUSPH's SPH_GRENIER: d ln omega_i/dt = -(1/sigma_i) sum_j u_ij . grad W_ij,
// rho = m/omega), written for rho:
//   d rho_i/dt = rho_i V_i sum_j u_ij . grad W_ij
// the Hamiltonian momentum with the interface term between different phases (chi_ij = 1):
//   a_i = -(1/m_i) sum_j [p_i V_i^2 + p_j V_j^2 + eps chi_ij (|p_i| V_i^2 + |p_j| V_j^2)] grad W_ij
// and the inter-particle-averaged viscosity of Hu & Adams. eps = interface_epsilon (0.05,
// GPUSPH's default). XSPH within a phase. The paper's own text could not be read: what is
// the paper's and what is GPUSPH's (and the one change made here: the conservative
// Hamiltonian weights) is in docs/theory.md.

#include "sph/formulations/formulation.hpp"
#include "sph/terms/continuity.hpp"
#include "sph/terms/pressure_gradient.hpp"
#include "sph/terms/viscosity.hpp"
#include "sph/terms/weighting.hpp"
#include "sph/terms/xsph.hpp"

namespace sph::formulations {

struct Grenier {
  static constexpr FormulationInfo info{
      "grenier",
      "Grenier et al.'s Hamiltonian interface SPH: V = 1/sum_j W_ij volumes, density from the "
      "volume's continuity equation, an interface repulsion eps (|p_i| V_i^2 + |p_j| V_j^2)",
      "Grenier et al. 2009 as GPUSPH (SPH_GRENIER) implements it: d rho_i/dt = rho_i V_i sum_j "
      "u_ij.grad W_ij, momentum (p_i V_i^2 + p_j V_j^2)/m_i plus the interface term; equation "
      "numbers not read (docs/theory.md)",
      "Grenier, Antuono, Colagrossi, Le Touze & Alessandrini 2009, J. Comput. Phys. 228, 8380"};
  using Weighting = terms::NumberDensityWeighting;
  using Density = terms::NumberDensityContinuity;
  using Pressure = terms::PressureGradient<terms::GrenierPressure>;
  using Viscosity = terms::InterParticleViscosity;
  using XsphFilter = terms::SamePhaseNeighbours;
  static constexpr bool operators_density_ratio_independent = true;  // V = 1/sigma
};

}  // namespace sph::formulations
