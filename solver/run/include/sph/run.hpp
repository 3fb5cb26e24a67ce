#pragma once
// Runs a scene and writes its result folder (DESIGN.md, "A run writes into DIR"):
// scene.toml, diagnostics.csv, summary.json, frames/*.vtu + frames.pvd.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "sph/parameters.hpp"
#include "sph/scene.hpp"

namespace sph {

struct RunOptions {
  std::filesystem::path out_dir = "out";
  int threads = 0;       // 0: OpenMP's default
  bool quiet = false;    // no progress on stderr
  bool write_files = true;
};

// Resolves the input against the scene's schema; throws InputError.
ParameterSet resolve_scene_input(const Scene& scene, std::map<std::string, RawValue> input);

// Typed values for a scene's parameters, for callers in code (verification,
// benchmarks): {"density_ratio", 0.5}, {"resolution", std::int64_t{20}}, ...
using Overrides = std::vector<std::pair<std::string, ParamValue>>;
ParameterSet resolve_scene_input(const Scene& scene, const Overrides& overrides);

// Builds the case and the solver without running; throws InputError.
void validate_scene(const Scene& scene, const ParameterSet& parameters);

// Builds and runs; returns summary.json's content. Throws InputError for bad
// input before anything is written.
nlohmann::json run_scene(const Scene& scene, const ParameterSet& parameters, const RunOptions& options);

}  // namespace sph
