#pragma once
// The seed paper's formulation (Landrini, Colagrossi & Tulin; Colagrossi &
// Landrini 2003): volumes m_j/rho_j in the divergence (eq. 10), (p_i + p_j) V_j
// in the pressure gradient (eq. 11), XSPH within a phase.

#include "sph/formulations/formulation.hpp"
#include "sph/terms/continuity.hpp"
#include "sph/terms/pressure_gradient.hpp"
#include "sph/terms/weighting.hpp"
#include "sph/terms/xsph.hpp"

namespace sph::formulations {

struct ColagrossiLandrini {
  static constexpr FormulationInfo info{
      "colagrossi_landrini",
      "the seed paper's two-phase SPH: V_j = m_j/rho_j in the divergence, (p_i + p_j) V_j in the "
      "pressure gradient, XSPH within a phase",
      "seed paper eq. 10 (continuity) and eq. 11 (momentum); XSPH restricted to the same fluid, p. 2",
      "Landrini, Colagrossi & Tulin, A novel SPH formulation for 2-phase flows; Colagrossi & "
      "Landrini 2003, J. Comput. Phys. 191, 448"};
  using Weighting = terms::VolumeWeighting;
  using Density = terms::Continuity<Weighting>;
  using Pressure = terms::PressureGradient<terms::SeparablePressure<Weighting>>;
  using XsphFilter = terms::SamePhaseNeighbours;
  static constexpr bool operators_density_ratio_independent = true;  // V_j = m_j/rho_j
};

}  // namespace sph::formulations
