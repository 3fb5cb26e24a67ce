#pragma once
// Rezavand, Zhang & Hu 2020 (J. Comput. Phys. 402, 109092): a weakly compressible SPH for
// violent multi-phase flows. Every pair, of one phase or across the interface, takes the
// pressure P* and the normal velocity U* of a low-dissipation acoustic Riemann problem
// (terms/riemann.hpp), with V_j = m_j/rho_j; within a phase at rest that is eqs. 10/11 of
// the seed paper. The light phase(s) get the transport-velocity correction, a position
// shift towards an even kernel sum once per step (detail/pair_loop.hpp). The paper allows one
// artificial sound speed for both phases (sound_speed_light = sound_speed_heavy); the scenes'
// default stays equal B. XSPH (not in the paper) within a phase.

#include "sph/formulations/formulation.hpp"
#include "sph/terms/pressure_gradient.hpp"
#include "sph/terms/riemann.hpp"
#include "sph/terms/weighting.hpp"
#include "sph/terms/xsph.hpp"

namespace sph::formulations {

struct RezavandRiemann {
  static constexpr FormulationInfo info{
      "rezavand_riemann",
      "Rezavand, Zhang & Hu's two-phase Riemann SPH: P* and U* of a low-dissipation acoustic "
      "Riemann problem per pair, transport-velocity shift of the light phase",
      "Rezavand et al. 2020 as SPHinXsys (2021) has it: a_i = -(2/rho_i) sum_j V_j P*_ij grad "
      "W_ij, "
      "drho_i/dt = 2 rho_i sum_j V_j (U* - U_L) dW/dr, limiter of Zhang, Hu & Adams 2017; "
      "equation numbers not read (docs/theory.md)",
      "Rezavand, Zhang & Hu 2020, J. Comput. Phys. 402, 109092 (arXiv 1903.09216); Zhang, Hu & "
      "Adams 2017, J. Comput. Phys. 335, 605"};
  using Weighting = terms::VolumeWeighting;
  using Density = terms::RiemannContinuity;
  using Pressure = terms::PressureGradient<terms::RiemannPressure>;
  using XsphFilter = terms::SamePhaseNeighbours;
  static constexpr bool light_phase_transport_velocity = true;
};

}  // namespace sph::formulations
