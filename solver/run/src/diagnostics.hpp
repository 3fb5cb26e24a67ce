#pragma once
// The rows of diagnostics.csv: one per output step, the same columns for every
// scene (time, kinetic energy per phase, max speed, density deviation per
// phase) followed by the scene's probes.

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
