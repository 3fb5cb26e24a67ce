#pragma once
// Monaghan's classical operators, as the seed paper writes them (its eqs. 6 and 8).

#include "sph/formulations/formulation.hpp"
#include "sph/terms/continuity.hpp"
#include "sph/terms/pressure_gradient.hpp"
#include "sph/terms/weighting.hpp"
#include "sph/terms/xsph.hpp"

namespace sph::formulations {

struct Monaghan {
  static constexpr FormulationInfo info{
      "monaghan",
      "Monaghan's classical SPH: m_j/rho_i in the divergence, p/rho^2 in the pressure gradient, "
      "XSPH over all neighbours",
      "seed paper eq. 6 (continuity) and eq. 8 (momentum); XSPH p. 2",
      "Monaghan 1992, Annu. Rev. Astron. Astrophys. 30, 543; Monaghan 1994, J. Comput. Phys. 110, 399"};
  using Weighting = terms::MassWeighting;
  using Density = terms::Continuity<Weighting>;
  using Pressure = terms::PressureGradient<terms::SeparablePressure<Weighting>>;
  using XsphFilter = terms::AllNeighbours;
};

}  // namespace sph::formulations
