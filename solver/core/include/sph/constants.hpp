#pragma once
// The numerical constants of the solver, each named once.

#include <cstddef>

namespace sph {

// eta^2 = 0.01 h^2 regularises 1/r^2 in the viscous terms (Monaghan 1992, Morris et al. 1997).
constexpr double viscous_regularisation = 0.01;

// Phases a case may have (per-phase tables are fixed arrays in the pair loop).
constexpr std::size_t max_phases = 4;

// The neighbour list is rebuilt before a step in which some particle could move
// more than half the skin: displacement since the build + this factor x dt |u|_max
// (the factor covers the speed-up within the step).
constexpr double rebuild_speed_factor = 2.0;

}  // namespace sph
