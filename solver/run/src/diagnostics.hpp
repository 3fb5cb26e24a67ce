#pragma once
// The rows of diagnostics.csv: one per output step, the same columns for every
// scene, followed by the scene's probes:
//   step, t, t_star, dt;
//   kinetic_energy (total, then per phase), potential_energy (-sum m g.x, origin
//   x = 0), elastic_energy (sum m e(rho), e the EOS's compression energy per unit
//   mass, zero at rho0; total, then per phase), total_energy (their sum: constant
//   for an inviscid run without XSPH or re-initialisation, up to the time error);
//   max_speed, max_mach_<phase> (|u|/c0 of the phase);
//   max_density_deviation (total, then per phase, |rho/rho0 - 1| of the phase).

#include <string>
#include <vector>

#include "sph/solver.hpp"

namespace sph {

struct Diagnostics {
  std::vector<std::string> columns;
  std::string csv;

  // The header line: the shared columns for these phases, then the probes' names.
  void header(const std::vector<Phase>& phases, const std::vector<std::string>& probes);
  // One row for the solver's current state; t_star = t / time_unit.
  void row(const Solver<2>& s, double time_unit, const std::vector<double>& probe_values);
};

}  // namespace sph
