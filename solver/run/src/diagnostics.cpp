#include "diagnostics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace sph {

void Diagnostics::header(const std::vector<Phase>& phases, const std::vector<std::string>& probes) {
  columns = {"step", "t", "t_star", "dt", "kinetic_energy"};
  for (const auto& ph : phases) columns.push_back("kinetic_energy_" + ph.name);
  columns.push_back("max_speed");
  columns.push_back("max_density_deviation");
  for (const auto& ph : phases) columns.push_back("max_density_deviation_" + ph.name);
  for (const auto& p : probes) columns.push_back(p);
  for (std::size_t k = 0; k < columns.size(); ++k) csv += (k ? "," : "") + columns[k];
  csv += "\n";
}

void Diagnostics::row(const Solver<2>& s, double time_unit, const std::vector<double>& probe_values) {
  const auto& p = s.particles();
  const auto& phases = s.physics().phases;
  std::vector<double> kinetic(phases.size(), 0.0), deviation(phases.size(), 0.0);
  double max_speed2 = 0.0;
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    const double u2 = norm2(p.velocity[i]);
    kinetic[p.phase[i]] += 0.5 * p.mass[i] * u2;
    max_speed2 = std::max(max_speed2, u2);
    const double dev = std::abs(p.density[i] / phases[p.phase[i]].eos.rho0() - 1.0);
    deviation[p.phase[i]] = std::max(deviation[p.phase[i]], dev);
  }
  double total = 0.0, max_dev = 0.0;
  for (std::size_t k = 0; k < phases.size(); ++k) {
    total += kinetic[k];
    max_dev = std::max(max_dev, deviation[k]);
  }
  std::string line = fmt::format("{},{:.10g},{:.10g},{:.6g},{:.10g}", s.step_count(), s.time(),
                                 s.time() / time_unit, s.last_time_step(), total);
  for (double k : kinetic) line += fmt::format(",{:.10g}", k);
  line += fmt::format(",{:.10g},{:.10g}", std::sqrt(max_speed2), max_dev);
  for (double d : deviation) line += fmt::format(",{:.10g}", d);
  for (double v : probe_values) line += fmt::format(",{:.10g}", v);
  csv += line + "\n";
}

}  // namespace sph
