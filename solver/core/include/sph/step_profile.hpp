#pragma once
// Where a step's wall time goes, summed over the run: `sph bench --profile` and its
// JSON. One steady_clock read at each part's start and end (~20 ns), a handful per
// pass, so it stays on: at 10k particles a pass takes ~1 ms.

#include <array>
#include <chrono>
#include <cstddef>
#include <string_view>

namespace sph {

enum class StepPart : std::size_t {
  Rebuild,         // reorder by cell, mirror and wall particles chosen, neighbour list built
  Sources,         // pressure from the EOS, number density, mirror and wall particles' state
  Gather,          // the pair loop's source records
  PairLoop,        // the loop over the neighbours (its pre-passes, the full viscous stress)
  SurfaceTension,  // both passes of the continuum surface force
  Monitor,         // stability scan and time-step limits, the skin test
  Other,           // wall reflections and crossings, the light phase's shift, re-initialisation
  Integrator,      // the integrator's own updates: the step's time not in the parts above
  count
};

constexpr std::array<std::string_view, static_cast<std::size_t>(StepPart::count)> step_part_names{
    "rebuild", "sources", "gather", "pair_loop", "surface_tension", "monitor", "other", "integrator"};

struct StepProfile {
  std::array<double, static_cast<std::size_t>(StepPart::count)> seconds{};
  double& operator[](StepPart part) { return seconds[static_cast<std::size_t>(part)]; }
  double operator[](StepPart part) const { return seconds[static_cast<std::size_t>(part)]; }
};

// Adds the time from construction to destruction to one part.
class PartTimer {
 public:
  PartTimer(double& into) : into_(into), start_(std::chrono::steady_clock::now()) {}
  ~PartTimer() { into_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  PartTimer(const PartTimer&) = delete;
  PartTimer& operator=(const PartTimer&) = delete;

 private:
  double& into_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace sph
