#include "sph/run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "diagnostics.hpp"
#include "sph/output.hpp"

namespace sph {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string format_duration(double s) {
  if (!std::isfinite(s)) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, t / 60 % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

// A progress line on stderr: rewritten in place on a terminal, a log line every
// few seconds otherwise, nothing when quiet.
class Progress {
 public:
  Progress(bool quiet, std::string label)
      : quiet_(quiet), tty_(::isatty(2) != 0), label_(std::move(label)) {}

  void update(double t_star, double t_end_star, std::uint64_t steps, bool force = false) {
    if (quiet_) return;
    const double now = seconds_since(start_);
    if (!force && now - last_ < (tty_ ? 0.25 : 5.0)) return;
    const double rate = (steps - last_steps_) / std::max(now - last_, 1e-9);
    last_ = now;
    last_steps_ = steps;
    const double fraction = std::clamp(t_star / t_end_star, 0.0, 1.0);
    const double eta = fraction > 0.0 ? now * (1.0 - fraction) / fraction : NAN;
    const std::string line =
        fmt::format("{} {:5.1f}%  t*={:.4g}/{:.4g}  {} steps  {:.0f} steps/s  ETA {}", label_,
                    100.0 * fraction, t_star, t_end_star, steps, rate, format_duration(eta));
    if (tty_)
      std::fprintf(stderr, "\r%s\033[K", line.c_str());
    else
      std::fprintf(stderr, "%s\n", line.c_str());
  }
  void finish() {
    if (!quiet_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool quiet_, tty_;
  std::string label_;
  Clock::time_point start_ = Clock::now();
  double last_ = -1e9;
  std::uint64_t last_steps_ = 0;
};

FrameEntry write_frame(const Solver<2>& s, const std::filesystem::path& dir, int index) {
  const auto& p = s.particles();
  const std::size_t n = p.fluid_count;
  std::vector<double> points(3 * n);
  FrameField velocity{"velocity", 3, std::vector<double>(3 * n)};
  FrameField density{"density", 1, std::vector<double>(n)};
  FrameField pressure{"pressure", 1, std::vector<double>(n)};
  FrameField phase{"phase", 1, std::vector<double>(n)};
  FrameField id{"id", 1, std::vector<double>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 2; ++a) {
      points[3 * i + a] = p.position[i][a];
      velocity.values[3 * i + a] = p.velocity[i][a];
    }
    density.values[i] = p.density[i];
    pressure.values[i] = p.pressure[i];
    phase.values[i] = p.phase[i];
    id.values[i] = p.id[i];
  }
  std::vector<FrameField> fields{std::move(velocity), std::move(density), std::move(pressure),
                                 std::move(phase), std::move(id)};
  for (const auto& tag : s.tags()) fields.push_back({tag.name, 1, tag.values});
  const std::string file = fmt::format("frame_{:06}.vtu", index);
  write_file_atomically(dir / file, vtu_document(points, fields));
  return {s.time(), file};
}

void remove_stale_outputs(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  for (const char* f : {"summary.json", "diagnostics.csv", "scene.toml"}) fs::remove(dir / f);
  const auto frames = dir / "frames";
  if (fs::is_directory(frames))
    for (const auto& e : fs::directory_iterator(frames)) {
      const auto ext = e.path().extension();
      if (ext == ".vtu" || ext == ".pvd") fs::remove(e.path());
    }
}

}  // namespace

ParameterSet resolve_scene_input(const Scene& scene, std::map<std::string, RawValue> input) {
  auto it = input.find("scene");
  if (it != input.end()) {
    const RawValue& v = it->second;
    const auto* text = std::get_if<std::string>(&v.value);
    const std::string named = text ? *text : v.text;
    if (named != scene.name())
      throw InputError(fmt::format("scene: the input names scene '{}' but '{}' was requested",
                                   named, scene.name()));
  }
  return resolve_parameters(scene.schema(), scene.name(), input);
}

ParameterSet resolve_scene_input(const Scene& scene, const Overrides& overrides) {
  std::map<std::string, RawValue> input;
  for (const auto& [key, value] : overrides) input[key] = RawValue{value, "", false};
  return resolve_scene_input(scene, std::move(input));
}

void validate_scene(const Scene& scene, const ParameterSet& parameters) {
  try {
    BuiltScene built = scene.build(parameters);
    Solver<2> solver(std::move(built.initial));
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

nlohmann::json run_scene(const Scene& scene, const ParameterSet& parameters,
                         const RunOptions& options) {
  namespace fs = std::filesystem;
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const auto wall_start = Clock::now();

  BuiltScene built;
  std::unique_ptr<Solver<2>> solver;
  try {
    built = scene.build(parameters);
    solver = std::make_unique<Solver<2>>(std::move(built.initial));
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const double time_unit = built.time_unit;
  const double t_end = built.output.t_end * time_unit;
  const double diagnostics_interval = built.output.diagnostics_interval * time_unit;
  const double frame_interval = built.output.frame_interval * time_unit;
  const bool frames_on = options.write_files && frame_interval > 0.0;

  const fs::path out = options.out_dir;
  const fs::path frames_dir = out / "frames";
  if (options.write_files) {
    fs::create_directories(out);
    remove_stale_outputs(out);
    if (frames_on) fs::create_directories(frames_dir);
    write_file_atomically(out / "scene.toml", parameters.to_toml(scene.name()));
  }

  Diagnostics diagnostics;
  diagnostics.header(solver->physics().phases, built.probes->names());
  std::vector<double> probe_values;
  std::vector<FrameEntry> frames;
  double next_diagnostics = 0.0, next_frame = 0.0;
  auto last_flush = Clock::now();

  double last_recorded = -1.0, last_frame = -1.0;  // times of the last row and frame
  auto record = [&](bool final_row) {
    const double t = solver->time();
    if (final_row || t >= next_diagnostics) {
      last_recorded = t;
      probe_values.assign(built.probes->names().size(), NAN);
      built.probes->sample(*solver, t / time_unit, probe_values);
      diagnostics.row(*solver, time_unit, probe_values);
      while (next_diagnostics <= t) next_diagnostics += diagnostics_interval;
    }
    if (frames_on && ((final_row && t != last_frame) || t >= next_frame)) {
      last_frame = t;
      frames.push_back(write_frame(*solver, frames_dir, static_cast<int>(frames.size())));
      write_file_atomically(frames_dir / "frames.pvd", pvd_document(frames));
      while (next_frame <= t) next_frame += frame_interval;
    }
    if (options.write_files && (final_row || seconds_since(last_flush) > 10.0)) {
      write_file_atomically(out / "diagnostics.csv", diagnostics.csv);
      last_flush = Clock::now();
    }
  };

  Progress progress(options.quiet, scene.name());
  std::string status = "completed", reason;
  try {
    record(false);
    while (solver->time() < t_end * (1.0 - 1e-12)) {
      if (!solver->step(t_end - solver->time())) break;
      if (solver->time() >= next_diagnostics || (frames_on && solver->time() >= next_frame))
        record(false);
      progress.update(solver->time() / time_unit, built.output.t_end, solver->step_count());
    }
    if (solver->instability()) {
      status = "unstable";
      reason = solver->instability()->reason;
    }
    if (last_recorded != solver->time() || status != "completed")
      record(true);
    else if (options.write_files)
      write_file_atomically(out / "diagnostics.csv", diagnostics.csv);
  } catch (const std::exception& e) {
    status = "error";
    reason = e.what();
  }
  progress.update(solver->time() / time_unit, built.output.t_end, solver->step_count(), true);
  progress.finish();

  nlohmann::json metrics = nlohmann::json::object();
  try {
    metrics = built.probes->metrics(*solver);
  } catch (const std::exception& e) {
    if (status != "error") {
      status = "error";
      reason = std::string("metrics: ") + e.what();
    }
  }

  const auto& cfg = solver->physics();
  const auto& limits = solver->limit_counts();
  nlohmann::json summary = {
      {"scene", scene.name()},
      {"status", status},
      {"reason", reason},
      {"t_end", built.output.t_end},
      {"t_end_reached", solver->time() / time_unit},
      {"time", solver->time()},
      {"steps", solver->step_count()},
      {"particles", solver->particles().fluid_count},
      {"wall_seconds", seconds_since(wall_start)},
      {"threads", options.threads > 0 ? options.threads : omp_get_max_threads()},
      {"formulation", cfg.formulation},
      {"integrator", cfg.integrator},
      {"kernel", kernel_name(cfg.kernel)},
      {"h", cfg.h},
      {"dx", cfg.dx},
      {"evaluations", solver->evaluations()},
      {"pair_interactions", solver->pair_interactions()},
      {"peak_particles_with_ghosts", solver->peak_particle_count()},
      {"neighbour_rebuilds", solver->neighbour_rebuilds()},
      {"wall_reflections", solver->wall_reflections()},
      {"time_step_limits", {{"acoustic", limits[0]}, {"force", limits[1]}, {"viscous", limits[2]}}},
      {"metrics", metrics},
  };
  if (solver->instability())
    summary["unstable_at_t_star"] = solver->instability()->time / time_unit;
  if (options.write_files) write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace sph
