#include "sph/run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <new>
#include <sstream>

#include "diagnostics.hpp"
#include "sph/checkpoint.hpp"
#include "sph/memory.hpp"
#include "sph/output.hpp"

namespace sph {
namespace {

namespace fs = std::filesystem;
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

// --- signals: SIGINT and SIGTERM stop the run at the next step boundary ----------

volatile std::sig_atomic_t stop_signal = 0;

void request_stop(int signal) {
  stop_signal = signal;
}

class StopOnSignals {
 public:
  explicit StopOnSignals(bool on) : on_(on) {
    if (!on_) return;
    stop_signal = 0;
    struct sigaction a {};
    a.sa_handler = request_stop;
    sigemptyset(&a.sa_mask);
    // A second signal ends the process at once (files are written atomically,
    // so the previous checkpoint stays intact).
    a.sa_flags = SA_RESTART | SA_RESETHAND;
    sigaction(SIGINT, &a, nullptr);
    sigaction(SIGTERM, &a, nullptr);
  }
  // The handlers stay installed after the run: a signal that lands between the last
  // step and the exit then finds a finished run (exit 0, its summary written) instead of
  // killing the process with nothing said (seen by test_checkpoint on quick runs).
  ~StopOnSignals() = default;
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
  int signal() const { return on_ ? static_cast<int>(stop_signal) : 0; }

 private:
  bool on_;
};

std::string signal_name(int signal) {
  return signal == SIGINT    ? "SIGINT"
         : signal == SIGTERM ? "SIGTERM"
                             : fmt::format("signal {}", signal);
}

// --- the checkpoint file -------------------------------------------------------------

constexpr std::string_view checkpoint_magic = "sph2phase checkpoint\n";
// Version 1: run schedule, diagnostics text, solver state (checkpoint.cpp), probes.
constexpr std::uint32_t checkpoint_version = 1;

std::string checkpoint_document(std::uint64_t scene_hash, const std::string& payload) {
  StateWriter w;
  w.value(checkpoint_version);
  w.value(scene_hash);
  w.text(payload);
  w.value(fnv1a64(payload));
  return std::string(checkpoint_magic) + w.take();
}

// The checkpoint's payload, once its version, scene and checksum are checked.
// InputError otherwise: the caller refuses to resume (exit code 2).
std::string read_checkpoint(const fs::path& file, std::uint64_t scene_hash) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(
        fmt::format("--resume: no checkpoint {} (a run writes one when interrupted "
                    "or with --checkpoint-interval)",
                    file.string()));
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const std::string data = bytes.str();
  if (data.compare(0, checkpoint_magic.size(), checkpoint_magic) != 0)
    throw InputError(fmt::format("checkpoint: {} is not a checkpoint of sph2phase", file.string()));
  try {
    StateReader r(std::string_view(data).substr(checkpoint_magic.size()));
    const auto version = r.value<std::uint32_t>();
    if (version != checkpoint_version)
      throw InputError(
          fmt::format("checkpoint: {} has format version {}; this sph reads version {}",
                      file.string(), version, checkpoint_version));
    if (r.value<std::uint64_t>() != scene_hash)
      throw InputError(
          fmt::format("checkpoint: {} was written for another scene than {} (changed since): "
                      "refusing to resume",
                      file.string(), (file.parent_path() / "scene.toml").string()));
    std::string payload = r.text();
    if (r.value<std::uint64_t>() != fnv1a64(payload) || r.remaining() != 0)
      throw InputError(fmt::format("checkpoint: {} is damaged (checksum mismatch)", file.string()));
    return payload;
  } catch (const CheckpointError& e) {
    throw InputError(fmt::format("checkpoint: {} is {}", file.string(), e.what()));
  }
}

// What the runner itself carries across a checkpoint.
struct Schedule {
  double next_diagnostics = 0.0, next_frame = 0.0;
  double last_recorded = -1.0, last_frame = -1.0;  // times of the last row and frame
  std::vector<FrameEntry> frames;
  double wall_seconds = 0.0;  // of the segments before this one

  void save(StateWriter& w) const {
    w.tag("run");
    for (double x : {next_diagnostics, next_frame, last_recorded, last_frame, wall_seconds})
      w.value(x);
    w.value<std::uint64_t>(frames.size());
    for (const FrameEntry& f : frames) {
      w.value(f.time);
      w.text(f.file);
    }
  }
  void restore(StateReader& r) {
    r.tag("run");
    for (double* x : {&next_diagnostics, &next_frame, &last_recorded, &last_frame, &wall_seconds})
      *x = r.value<double>();
    const auto n = r.value<std::uint64_t>();
    if (n > r.remaining()) StateReader::fail("a frame list longer than the file");
    frames.resize(n);
    for (FrameEntry& f : frames) {
      f.time = r.value<double>();
      f.file = r.text();
    }
  }
};

// --- the output folder ---------------------------------------------------------------

std::size_t frame_index(const fs::path& file) {
  const std::string stem = file.stem().string();  // frame_000012
  return stem.rfind("frame_", 0) == 0 ? std::stoul("0" + stem.substr(6)) : 0;
}

void remove_or_fail(const fs::path& file) {
  std::error_code ec;
  fs::remove(file, ec);
  if (ec) throw OutputError(fmt::format("cannot remove {}: {}", file.string(), ec.message()));
}

// The folder of a new run: created, cleared of an earlier run's results.
void prepare_new_folder(const fs::path& out, bool frames_on) {
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(out, ec)) && !fs::exists(out, ec))
    throw OutputError(
        fmt::format("cannot use {} as the output folder: it is a symbolic link to {}, "
                    "which does not exist",
                    out.string(), fs::read_symlink(out, ec).string()));
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw OutputError(
        fmt::format("cannot use {} as the output folder: it is a file", out.string()));
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw OutputError(fmt::format("cannot create the output folder {}: {}", out.string(),
                                  ec ? ec.message() : "not a folder"));
  remove_orphan_temporaries(out);
  for (const char* f : {"summary.json", "diagnostics.csv", "scene.toml", "checkpoint.bin"})
    remove_or_fail(out / f);
  const fs::path frames = out / "frames";
  if (fs::is_directory(frames, ec)) {
    remove_orphan_temporaries(frames);
    for (fs::directory_iterator it(frames, ec), end; !ec && it != end; it.increment(ec)) {
      const auto ext = it->path().extension();
      if (ext == ".vtu" || ext == ".pvd") remove_or_fail(it->path());
    }
  }
  if (frames_on) {
    fs::create_directories(frames, ec);
    if (ec) throw OutputError(fmt::format("cannot create {}: {}", frames.string(), ec.message()));
  }
}

// The folder of a resumed run: back to the state of the checkpoint.
void prepare_resumed_folder(const fs::path& out, bool frames_on, const Schedule& schedule) {
  std::error_code ec;
  remove_orphan_temporaries(out);
  remove_or_fail(out / "summary.json");  // of the interruption: the run goes on
  const fs::path frames = out / "frames";
  if (fs::is_directory(frames, ec)) {
    remove_orphan_temporaries(frames);
    // Frames written after the checkpoint are written again, identically, by the continuation.
    for (fs::directory_iterator it(frames, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".vtu" && frame_index(it->path()) >= schedule.frames.size())
        remove_or_fail(it->path());
  }
  if (frames_on) {
    fs::create_directories(frames, ec);
    if (ec) throw OutputError(fmt::format("cannot create {}: {}", frames.string(), ec.message()));
    if (!schedule.frames.empty())
      write_file_atomically(frames / "frames.pvd", pvd_document(schedule.frames));
    else
      remove_or_fail(frames / "frames.pvd");
  }
}

// diagnostics.csv: rewritten atomically, at most about once a second (run.hpp).
class DiagnosticsFile {
 public:
  DiagnosticsFile(fs::path path, bool on) : path_(std::move(path)), on_(on) {}

  void write(const std::string& csv, bool force) {
    if (!on_ || (written_ && csv.size() == size_)) return;
    if (written_ && !force && seconds_since(last_) < std::max(1.0, 20.0 * duration_)) return;
    const auto start = Clock::now();
    write_file_atomically(path_, csv);
    last_ = Clock::now();
    duration_ = seconds_since(start);
    size_ = csv.size();
    written_ = true;
  }

 private:
  fs::path path_;
  bool on_;
  bool written_ = false;
  std::size_t size_ = 0;
  Clock::time_point last_{};
  double duration_ = 0.0;
};

// Room kept on the disk for summary.json (a few KiB), so that a run that filled
// the disk can still say so.
constexpr std::size_t summary_reserve = 64 * 1024;

}  // namespace

ParameterSet resolve_scene_input(const Scene& scene, std::map<std::string, RawValue> input) {
  auto it = input.find("scene");
  if (it != input.end()) {
    const std::string named = scene_name_of(it->second);
    if (named != scene.name())
      throw InputError(fmt::format("scene: the input names scene '{}' but '{}' was requested",
                                   shown(named), scene.name()));
  }
  return resolve_parameters(scene.schema(), scene.name(), input);
}

ParameterSet resolve_scene_input(const Scene& scene, const Overrides& overrides) {
  std::map<std::string, RawValue> input;
  for (const auto& [key, value] : overrides) input[key] = RawValue{value, "", false, ""};
  return resolve_scene_input(scene, std::move(input));
}

BuiltScene build_validated(const Scene& scene, const ParameterSet& parameters) {
  BuiltScene built;
  try {
    built = scene.build(parameters);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  validate_built(built);
  // In the scene's time unit, which is known here.
  if (parameters.has("start_damping"))
    built.initial.physics.start_damping_time = parameters.real("start_damping") * built.time_unit;
  // The particle count is known now; diagnostics.csv (about 17 bytes a value) is held in memory.
  const Case<2>& c = built.initial;
  const double rows = built.output.t_end / built.output.diagnostics_interval + 2.0;
  const double columns = 6.0 + 2.0 * c.physics.phases.size() + built.probes->names().size();
  const std::string shortfall = memory_shortfall(
      c.physics, static_cast<double>(c.particles.fluid_count),
      ghost_bound(c.physics, c.boundaries.domain.length(0), c.boundaries.domain.length(1)),
      rows * columns * 17.0);
  if (!shortfall.empty()) throw InputError("resolution: " + shortfall);
  return built;
}

RunOutcome run(const Scene& scene, const ParameterSet& parameters, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const auto wall_start = Clock::now();
  const std::uint64_t scene_hash = fnv1a64(parameters.to_toml(scene.name()));
  const fs::path out = options.out_dir;
  const fs::path checkpoint_path = out / "checkpoint.bin";
  if (options.write_files && out.empty())
    throw InputError("--out: expected a folder, got an empty path");

  BuiltScene built = build_validated(scene, parameters);
  const double time_unit = built.time_unit;
  const double t_end = built.output.t_end * time_unit;
  const double diagnostics_interval = built.output.diagnostics_interval * time_unit;
  const double frame_interval = built.output.frame_interval * time_unit;
  const bool frames_on = options.write_files && frame_interval > 0.0;
  const std::vector<Phase> phases = built.initial.physics.phases;
  const Case<2>& initial = built.initial;
  const double memory_estimate =
      estimate_memory(initial.physics, static_cast<double>(initial.particles.fluid_count),
                      ghost_bound(initial.physics, initial.boundaries.domain.length(0),
                                  initial.boundaries.domain.length(1)))
          .bytes;

  Diagnostics diagnostics;
  Schedule schedule;
  std::unique_ptr<Solver<2>> solver;
  if (options.resume) {
    // Everything is read and checked before the folder is touched.
    const std::string payload = read_checkpoint(checkpoint_path, scene_hash);
    try {
      StateReader in(payload);
      schedule.restore(in);
      diagnostics.csv = in.text();
      solver = std::make_unique<Solver<2>>(std::move(built.initial), in);
      in.tag("probes");
      built.probes->restore(in);
      if (in.remaining() != 0) StateReader::fail("bytes after the end");
    } catch (const CheckpointError& e) {
      throw InputError(fmt::format("checkpoint: {} is {}", checkpoint_path.string(), e.what()));
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  } else {
    diagnostics.header(phases, built.probes->names());
  }

  const fs::path frames_dir = out / "frames";
  const fs::path summary_path = out / "summary.json";
  if (options.write_files) {
    if (options.resume)
      prepare_resumed_folder(out, frames_on, schedule);
    else
      prepare_new_folder(out, frames_on);
    reserve_space(summary_path, summary_reserve);
    if (!options.resume)
      write_file_atomically(out / "scene.toml", parameters.to_toml(scene.name()));
  }
  DiagnosticsFile diagnostics_file(out / "diagnostics.csv", options.write_files);

  std::vector<double> probe_values;
  auto record = [&](bool final_row) {
    const double t = solver->time();
    if (final_row || t >= schedule.next_diagnostics) {
      schedule.last_recorded = t;
      probe_values.assign(built.probes->names().size(), NAN);
      built.probes->sample(*solver, t / time_unit, probe_values);
      diagnostics.row(*solver, time_unit, probe_values);
      // Bounded: t_end / interval is at most max_diagnostics_rows (the schema's check).
      while (schedule.next_diagnostics <= t) schedule.next_diagnostics += diagnostics_interval;
    }
    if (frames_on && ((final_row && t != schedule.last_frame) || t >= schedule.next_frame)) {
      schedule.last_frame = t;
      schedule.frames.push_back(
          write_frame(*solver, frames_dir, static_cast<int>(schedule.frames.size())));
      write_file_atomically(frames_dir / "frames.pvd", pvd_document(schedule.frames));
      while (schedule.next_frame <= t) schedule.next_frame += frame_interval;
    }
  };
  auto write_checkpoint = [&] {
    Schedule saved = schedule;
    saved.wall_seconds += seconds_since(wall_start);
    StateWriter w;
    saved.save(w);
    w.text(diagnostics.csv);
    solver->write_state(w);
    w.tag("probes");
    built.probes->save(w);
    write_file_atomically(checkpoint_path, checkpoint_document(scene_hash, w.bytes()));
    diagnostics_file.write(diagnostics.csv, true);  // the file agrees with the checkpoint
  };

  StopOnSignals signals(options.handle_signals && options.write_files);
  Progress progress(options.quiet, scene.name());
  RunOutcome outcome;
  std::string status = "completed", reason;
  try {
    if (!solver) solver = std::make_unique<Solver<2>>(std::move(built.initial));
    if (!options.resume) record(false);
    diagnostics_file.write(diagnostics.csv, true);
    auto last_checkpoint = Clock::now();
    while (solver->time() < t_end * (1.0 - 1e-12)) {
      // A step boundary: the state a checkpoint holds and a resumed run starts from.
      if (signals.signal() != 0) {
        outcome.signal = signals.signal();
        break;
      }
      if (!solver->step(t_end - solver->time())) break;
      if (solver->time() >= schedule.next_diagnostics ||
          (frames_on && solver->time() >= schedule.next_frame))
        record(false);
      progress.update(solver->time() / time_unit, built.output.t_end, solver->step_count());
      diagnostics_file.write(diagnostics.csv, false);
      if (options.write_files && options.checkpoint_interval > 0.0 &&
          seconds_since(last_checkpoint) >= options.checkpoint_interval) {
        write_checkpoint();
        last_checkpoint = Clock::now();
      }
    }
    if (outcome.signal != 0) {
      status = "interrupted";
      outcome.ending = RunOutcome::Ending::Interrupted;
      reason = fmt::format("stopped by {} at t_star = {:.6g}; `sph run --resume {}` continues",
                           signal_name(outcome.signal), solver->time() / time_unit, out.string());
      write_checkpoint();
    } else {
      if (solver->instability()) {
        status = "unstable";
        reason = solver->instability()->reason;
      }
      if (schedule.last_recorded != solver->time() || status != "completed") record(true);
      diagnostics_file.write(diagnostics.csv, true);
    }
  } catch (const OutputError& e) {
    status = "error";
    reason = e.what();
    outcome.ending = RunOutcome::Ending::Environment;
  } catch (const std::bad_alloc&) {
    status = "error";
    reason = fmt::format("out of memory (this machine has {}; other processes hold part of it)",
                         format_bytes(machine_memory_bytes()));
    outcome.ending = RunOutcome::Ending::Environment;
  } catch (const std::exception& e) {
    status = "error";
    reason = e.what();
    outcome.ending = RunOutcome::Ending::Failed;
  }
  if (outcome.ending == RunOutcome::Ending::Environment ||
      outcome.ending == RunOutcome::Ending::Failed) {
    try {  // the rows so far, if the disk still takes them
      diagnostics_file.write(diagnostics.csv, true);
    } catch (const OutputError&) {
    }
  }
  if (solver)
    progress.update(solver->time() / time_unit, built.output.t_end, solver->step_count(), true);
  progress.finish();

  nlohmann::json metrics = nlohmann::json::object();
  if (solver) try {
      metrics = built.probes->metrics(*solver);
    } catch (const std::exception& e) {
      if (status != "error") {
        status = "error";
        reason = std::string("metrics: ") + e.what();
        outcome.ending = RunOutcome::Ending::Failed;
      }
    }

  nlohmann::json summary = {
      {"scene", scene.name()},
      {"status", status},
      {"reason", reason},
      {"t_end", built.output.t_end},
      {"wall_seconds", schedule.wall_seconds + seconds_since(wall_start)},
      {"threads", options.threads > 0 ? options.threads : omp_get_max_threads()},
      {"memory_estimate_bytes", memory_estimate},
      {"metrics", metrics},
  };
  if (const double peak = peak_resident_bytes(); peak >= 0.0) summary["peak_resident_bytes"] = peak;
  if (solver) {
    const auto& cfg = solver->physics();
    const auto& limits = solver->limit_counts();
    summary.update({
        {"t_end_reached", solver->time() / time_unit},
        {"time", solver->time()},
        {"steps", solver->step_count()},
        {"particles", solver->particles().fluid_count},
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
        {"time_step_limits",
         {{"acoustic", limits[0]}, {"force", limits[1]}, {"viscous", limits[2]}}},
    });
    if (solver->dummy_walls().active()) {
      // Fluid particles found beyond a dummy wall's surface, summed over steps (0: no penetration).
      summary["wall_particles"] = solver->dummy_walls().copies();
      summary["wall_crossings"] = solver->wall_crossings();
      summary["deepest_wall_crossing_dx"] = solver->deepest_wall_crossing();
    }
    if (solver->instability())
      summary["unstable_at_t_star"] = solver->instability()->time / time_unit;
  } else {
    summary.update({{"t_end_reached", 0.0}, {"time", 0.0}, {"steps", 0}});
  }
  if (options.write_files) {
    std::error_code ec;
    if (status == "completed" || status == "unstable") fs::remove(checkpoint_path, ec);  // finished
    try {
      write_file_atomically(summary_path, summary.dump(2) + "\n");
    } catch (const OutputError& e) {
      if (outcome.ending != RunOutcome::Ending::Environment) {
        summary["status"] = "error";
        summary["reason"] = e.what();
        outcome.ending = RunOutcome::Ending::Environment;
      }
    }
    fs::remove(temporary_name(summary_path), ec);  // the reserve, if it was not used
  }
  outcome.summary = std::move(summary);
  return outcome;
}

}  // namespace sph
