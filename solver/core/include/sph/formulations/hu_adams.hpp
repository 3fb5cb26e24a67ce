#pragma once
// Hu & Adams 2006 (J. Comput. Phys. 213, 844): the multi-phase SPH of the particle number
// density. sigma_i = sum_j W_ij over every neighbour (each phase, mirror particles, itself),
// V_i = 1/sigma_i, and the density by summation rho_i = m_i sigma_i (a pass before the loop;
// the integrators do not integrate it). A neighbour's mass never enters i's density, so a
// density jump stays sharp. Momentum (their Hamiltonian form) and the inter-particle-averaged
// viscosity:
//   a_i = -(1/m_i) sum_j (p_i V_i^2 + p_j V_j^2) grad W_ij
//         + (1/m_i) sum_j eta_ij (V_i^2 + V_j^2) (1/r)(dW/dr) u_ij,   eta_ij = 2 eta_i eta_j/(eta_i
//         + eta_j)
// and the CSF in their stress form, (T_i V_i^2 + T_j V_j^2)/m_i. XSPH (not in the paper)
// within a phase, as Colagrossi-Landrini.

#include "sph/formulations/formulation.hpp"
#include "sph/terms/continuity.hpp"
#include "sph/terms/pressure_gradient.hpp"
#include "sph/terms/viscosity.hpp"
#include "sph/terms/weighting.hpp"
#include "sph/terms/xsph.hpp"

namespace sph::formulations {

struct HuAdams {
  static constexpr FormulationInfo info{
      "hu_adams",
      "Hu & Adams' number-density SPH: rho = m sum_j W_ij by summation, (p_i V_i^2 + p_j "
      "V_j^2)/m_i "
      "with V = 1/sigma, inter-particle-averaged viscosity",
      "Hu & Adams 2006: number density sigma_i = sum_j W_ij, rho_i = m_i sigma_i; momentum with "
      "(p_i/sigma_i^2 + p_j/sigma_j^2)/m_i; viscosity with the harmonic eta and (1/sigma_i^2 + "
      "1/sigma_j^2); equation numbers not read (docs/theory.md)",
      "Hu & Adams 2006, J. Comput. Phys. 213, 844"};
  using Weighting = terms::NumberDensityWeighting;
  using Density = terms::SummationDensity;
  using Pressure = terms::PressureGradient<terms::HamiltonianPressure>;
  using Viscosity = terms::InterParticleViscosity;
  using XsphFilter = terms::SamePhaseNeighbours;
  static constexpr bool operators_density_ratio_independent = true;  // V = 1/sigma
};

}  // namespace sph::formulations
