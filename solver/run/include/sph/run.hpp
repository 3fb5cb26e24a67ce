#pragma once
// Runs a scene and writes its result folder (DESIGN.md, "A run writes into DIR"):
// scene.toml, diagnostics.csv, summary.json, frames/*.vtu + frames.pvd, and
// checkpoint.bin while it is unfinished.
//
// How a run ends (summary.json "status", and RunOutcome::ending for the exit code):
//   completed, unstable  the run reached t_end, or the stability monitor ended it
//   interrupted          SIGINT or SIGTERM: stopped at the next step boundary with
//                        a checkpoint, the diagnostics so far and the summary
//   error                the environment failed (unwritable output, disk full, out
//                        of memory), or a measurement did; summary.json records the
//                        reason wherever it can still be written
// Bad input throws InputError before anything is written.
//
// Checkpoints (checkpoint.bin, written atomically): at every checkpoint
// interval of wall time and when interrupted; removed when the run completes or
// ends unstable. They hold a format version, a hash of the resolved scene.toml
// and everything the continuation depends on (the solver's state, the output
// schedule, the diagnostics rows so far, the probes' accumulated state), so that
// a resumed run writes the same diagnostics.csv, frames and metrics as one that
// was never interrupted.
//
// diagnostics.csv is rewritten atomically at the first row, then at the first
// step boundary at least a second after the previous write (at least 20 times
// the duration of that write, for files so long that rewriting them would cost
// more than 5% of the run), at every checkpoint and at the end.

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
  double checkpoint_interval = 0.0;  // wall seconds between checkpoints; 0: only when interrupted
  bool resume = false;               // continue from out_dir/checkpoint.bin
  bool handle_signals = true;        // SIGINT/SIGTERM stop the run with a checkpoint
};

struct RunOutcome {
  enum class Ending {
    Finished,     // completed or unstable
    Interrupted,  // by `signal`
    Environment,  // unwritable output, disk full, out of memory (exit code 3)
    Failed,       // another error (a measurement)
  };
  nlohmann::json summary;
  Ending ending = Ending::Finished;
  int signal = 0;
};

// Resolves the input against the scene's schema; throws InputError.
ParameterSet resolve_scene_input(const Scene& scene, std::map<std::string, RawValue> input);

// Typed values for a scene's parameters, for callers in code (verification,
// benchmarks): {"density_ratio", 0.5}, {"resolution", std::int64_t{20}}, ...
using Overrides = std::vector<std::pair<std::string, ParamValue>>;
ParameterSet resolve_scene_input(const Scene& scene, const Overrides& overrides);

// Builds the case and checks it as the solver will, without building a solver
// (no neighbour search, no evaluation): throws InputError naming the key.
BuiltScene build_validated(const Scene& scene, const ParameterSet& parameters);
inline void validate_scene(const Scene& scene, const ParameterSet& parameters) {
  build_validated(scene, parameters);
}

// Builds and runs. Throws InputError for bad input (nothing is written) and
// OutputError when the output folder cannot be set up; every later fault ends
// the run with a summary (see the top of this file).
RunOutcome run(const Scene& scene, const ParameterSet& parameters, const RunOptions& options);

// run(), for callers that only want summary.json's content.
inline nlohmann::json run_scene(const Scene& scene, const ParameterSet& parameters,
                                const RunOptions& options) {
  return run(scene, parameters, options).summary;
}

}  // namespace sph
