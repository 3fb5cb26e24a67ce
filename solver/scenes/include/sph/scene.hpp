#pragma once
// A scene builds a case from its parameters and knows what to measure in it.
// Scenes are nondimensional by default; `time_unit` converts the scene's
// dimensionless time t_star into solver time: t = t_star * time_unit.

#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sph/case.hpp"
#include "sph/checkpoint.hpp"
#include "sph/parameters.hpp"
#include "sph/solver.hpp"

namespace sph {

// Probes and metrics of one run. The runner calls sample() at every
// diagnostics row and metrics() once at the end (also after an instability).
// What sample() accumulates for the metrics (maxima, means, time series) is
// saved in a checkpoint by save() and read back by restore(), so that a resumed
// run ends with the metrics of an uninterrupted one: every probe that keeps
// state between samples overrides both.
class SceneProbes {
 public:
  virtual ~SceneProbes() = default;
  virtual std::vector<std::string> names() const { return {}; }
  virtual void sample(const Solver<2>& /*solver*/, double /*t_star*/, std::vector<double>& /*values*/) {}
  virtual nlohmann::json metrics(const Solver<2>& /*solver*/) { return nlohmann::json::object(); }
  virtual void save(StateWriter& /*out*/) const {}
  virtual void restore(StateReader& /*in*/) {}
};

// When a run ends and records, in t_star.
struct OutputSchedule {
  double t_end = 1.0;
  double diagnostics_interval = 0.05;
  double frame_interval = 0.0;  // 0 = no frames
};

struct BuiltScene {
  Case<2> initial;
  double time_unit = 1.0;  // t = t_star * time_unit
  OutputSchedule output;
  std::unique_ptr<SceneProbes> probes = std::make_unique<SceneProbes>();
  // The parameters that set the domain's extent along x and y, named in the
  // message when an axis is too short for the kernel ("" = none: h_over_dx is named).
  std::array<std::string, 2> extent_keys;
};

class Scene {
 public:
  virtual ~Scene() = default;
  virtual std::string name() const = 0;
  virtual std::string summary() const = 0;
  virtual std::string time_scale() const = 0;  // e.g. "t_star = t sqrt(g/H)"
  virtual ParameterSchema schema() const = 0;
  // Throws InputError for inconsistent parameters.
  virtual BuiltScene build(const ParameterSet& parameters) const = 0;
};

// Checks the case as the solver will (Solver::validate, nothing allocated):
// InputError naming the key, extent_keys for a domain too short for the kernel.
// The runner calls it on every built scene; a scene calls it before it builds
// probes whose grids need the same extents.
void validate_built(const BuiltScene& built);

const std::vector<std::unique_ptr<Scene>>& all_scenes();
const Scene* find_scene(const std::string& name);

}  // namespace sph
