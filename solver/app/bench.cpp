// `sph bench`: particle-steps and pair interactions per second of the full
// right-hand side (continuity + momentum with pressure, artificial viscosity
// and gravity) on the hydrostatic scene. Each measurement runs in a child
// process, so its peak memory is its own.

#include "bench.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <new>

#include <nlohmann/json.hpp>

#include "sph/memory.hpp"
#include "sph/run.hpp"
#include "sph/step_profile.hpp"

namespace sph {
namespace {

// The scene and its resolved parameters of one measurement (InputError on bad input).
ParameterSet bench_case(int particles, const BenchOptions& o, const Scene*& scene) {
  std::vector<std::string> sets;
  if (o.scene.empty()) {
    scene = find_scene("hydrostatic");
    // An even resolution, so the two layers hold whole rows.
    const int resolution = 2 * static_cast<int>(std::lround(0.5 * std::sqrt(static_cast<double>(particles))));
    sets = {fmt::format("resolution={}", resolution), std::string("formulation=") + o.formulation,
            std::string("density_ratio=0.5"), std::string("artificial_viscosity_alpha=0.02")};
    sets.insert(sets.end(), o.sets.begin(), o.sets.end());  // the user's, over the bench's
  } else {
    scene = find_scene(o.scene);
    if (!scene) throw InputError(fmt::format("--scene: unknown scene '{}'", o.scene));
    sets = o.sets;
  }
  std::map<std::string, RawValue> input;
  for (const std::string& a : sets) {
    auto [k, v] = parse_override(a);
    input[k] = v;
  }
  return resolve_scene_input(*scene, input);
}

// One measurement, as the child process reports it to the parent.
nlohmann::json measure(int particles, int threads, const BenchOptions& o) {
  const Scene* scene = nullptr;
  const ParameterSet p = bench_case(particles, o, scene);
  omp_set_num_threads(threads);
  // The program's code is made resident first: a step first touches ~1.5 MB of it, which
  // is the program's, shared and not per particle, and would otherwise count as the case's.
  const double code = make_program_resident();
  const double rss_before = peak_resident_bytes();
  const double file_before = resident_file_bytes();
  BuiltScene built = build_validated(*scene, p);
  Solver<2> solver(std::move(built.initial));
  for (int k = 0; k < 5; ++k) solver.step(1e30);  // warm-up
  // The fastest of a few repeats: the machine's noise only ever slows a run down.
  double wall = 1e300, pairs = 0.0, evals = 0.0;
  StepProfile profile;
  for (int repeat = 0; repeat < o.repeats; ++repeat) {
    const auto pairs0 = solver.pair_interactions();
    const auto evals0 = solver.evaluations();
    const StepProfile profile0 = solver.profile();
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < o.steps; ++k) solver.step(1e30);
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (w < wall) {
      wall = w;
      pairs = static_cast<double>(solver.pair_interactions() - pairs0);
      evals = static_cast<double>(solver.evaluations() - evals0);
      const StepProfile profile1 = solver.profile();
      for (std::size_t k = 0; k < profile.seconds.size(); ++k)
        profile.seconds[k] = profile1.seconds[k] - profile0.seconds[k];
    }
  }
  const std::size_t n = solver.particles().fluid_count;
  nlohmann::json m = {
      {"particles", n},
      {"threads", threads},
      {"steps", o.steps},
      {"wall_seconds", wall},
      {"particle_steps_per_second", n * o.steps / wall},
      {"pairs_per_second", pairs / wall},
      {"neighbours", pairs / (evals * n)},
      {"peak_bytes_per_particle", (peak_resident_bytes() - rss_before) / n},
      {"program_resident_bytes", code},
      {"file_backed_growth_bytes", resident_file_bytes() - file_before},
      {"unstable", solver.instability().has_value()},
  };
  nlohmann::json parts = nlohmann::json::object();
  for (std::size_t k = 0; k < profile.seconds.size(); ++k)
    parts[std::string(step_part_names[k])] = profile.seconds[k];
  m["profile_seconds"] = parts;
  if (o.memory) {
    nlohmann::json owners = nlohmann::json::array();
    for (const MemoryUse& use : solver.memory_use())
      owners.push_back({{"owner", use.owner}, {"bytes_per_particle", double(use.bytes) / n}});
    m["memory"] = owners;
  }
  return m;
}

std::string text_of(const nlohmann::json& m, const BenchOptions& o) {
  const double n = m["particles"].get<double>();
  std::string line = fmt::format(
      "{:>9} {:>7} {:>6} {:>9.3f} {:>14.3e} {:>14.3e} {:>10.1f} {:>10.0f}{}", m["particles"].get<std::size_t>(),
      m["threads"].get<int>(), m["steps"].get<int>(), m["wall_seconds"].get<double>(),
      m["particle_steps_per_second"].get<double>(), m["pairs_per_second"].get<double>(),
      m["neighbours"].get<double>(), m["peak_bytes_per_particle"].get<double>(),
      m["unstable"].get<bool>() ? "  (unstable!)" : "");
  if (o.profile) {
    const double wall = m["wall_seconds"].get<double>();
    const double steps = m["steps"].get<double>();
    std::string parts;
    for (const std::string_view part : step_part_names)
      parts += fmt::format("  {} {:.1f}%", part,
                           100.0 * m["profile_seconds"][std::string(part)].get<double>() / wall);
    line += fmt::format("\n{:>12.1f}  ns a particle-step:{}", 1e9 * wall / (steps * n), parts);
  }
  if (o.memory) {
    double total = 0.0;
    for (const auto& use : m["memory"]) {
      line += fmt::format("\n{:>12.1f}  {}", use["bytes_per_particle"].get<double>(),
                          use["owner"].get<std::string>());
      total += use["bytes_per_particle"].get<double>();
    }
    line += fmt::format("\n{:>12.1f}  allocated by the solver (the rest of the peak resident set: "
                        "the heap's and the scene's)",
                        total);
  }
  return line;
}

}  // namespace

void check_threads(int threads, const char* option) {
  cpu_set_t set;
  const int cores =
      sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : omp_get_num_procs();
  const int most = 4 * std::max(cores, 1);
  if (threads < 1 || threads > most)
    throw InputError(fmt::format("{}: expected an integer from 1 to {} (4 per core), got {}",
                                 option, most, threads));
}

int run_bench(const BenchOptions& o) {
  // Every configuration is checked before the first runs.
  if (o.particle_counts.empty()) throw InputError("--particles: expected at least one count");
  if (o.thread_counts.empty()) throw InputError("--threads: expected at least one count");
  for (int threads : o.thread_counts) check_threads(threads);
  if (o.steps < 1)
    throw InputError(fmt::format("--steps: expected an integer >= 1, got {}", o.steps));
  if (o.repeats < 1)
    throw InputError(fmt::format("--repeats: expected an integer >= 1, got {}", o.repeats));
  if (o.scene.empty()) {
    for (int particles : o.particle_counts) {
      if (particles < 16)
        throw InputError(
            fmt::format("--particles: expected at least 16 (a 4 x 4 column), got {}", particles));
      try {
        const Scene* scene = nullptr;
        const ParameterSet p = bench_case(particles, o, scene);
        build_validated(*scene, p);
      } catch (const InputError& e) {
        const std::string what = e.what();
        throw InputError(what.rfind("formulation:", 0) == 0
                             ? "--" + what
                             : fmt::format("--particles {}: {}", particles, what));
      }
    }
  } else {
    const Scene* scene = nullptr;
    const ParameterSet p = bench_case(0, o, scene);
    build_validated(*scene, p);
  }

  std::string description;
  if (o.scene.empty()) {
    // As the case resolves them: the user's --set may change any of these.
    const Scene* scene = nullptr;
    const ParameterSet p = bench_case(o.particle_counts.front(), o, scene);
    description = fmt::format(
        "hydrostatic scene, {} formulation, kernel {}, h/dx {:g}, {}, {} neighbour list, "
        "artificial viscosity and gravity on; fastest of {} repeats of {} steps",
        p.string("formulation"), p.string("kernel"), p.real("h_over_dx"), p.string("integrator"),
        p.string("neighbour_list"), o.repeats, o.steps);
  } else {
    std::string sets;
    for (const std::string& a : o.sets) sets += " " + a;
    description = fmt::format(
        "scene {}{}{}; every step as `sph run` takes it (its walls, probes off); fastest of {} "
        "repeats of {} steps",
        o.scene, sets.empty() ? "" : ", --set", sets, o.repeats, o.steps);
  }
  std::vector<int> counts = o.particle_counts;
  if (!o.scene.empty()) counts = {0};  // the scene's resolution decides
  if (!o.json) {
    fmt::print("{}\n", description);
    fmt::print("{:>9} {:>7} {:>6} {:>9} {:>14} {:>14} {:>10} {:>10}\n", "particles", "threads",
               "steps", "wall_s", "particle-st/s", "pairs/s", "neighbours", "bytes/part");
    std::fflush(stdout);
  }
  nlohmann::json measurements = nlohmann::json::array();
  int code = 0;
  for (int particles : counts)
    for (int threads : o.thread_counts) {
      int fd[2];
      if (pipe(fd) != 0) throw std::runtime_error("bench: cannot create a pipe");
      std::fflush(stdout);
      const pid_t child = fork();
      if (child < 0) throw std::runtime_error("bench: cannot fork");
      if (child == 0) {
        close(fd[0]);
        // The first byte says how it went: 0 a line of figures, 3 out of memory, 1 another error.
        std::string line;
        char status = 0;
        try {
          line = measure(particles, threads, o).dump();
        } catch (const std::bad_alloc&) {
          status = 3;
          line = "out of memory";
        } catch (const std::exception& e) {
          status = 1;
          line = e.what();
        }
        line = std::string(1, status) + line + "\n";
        (void)!write(fd[1], line.data(), line.size());
        close(fd[1]);
        _exit(0);
      }
      close(fd[1]);
      std::string out;
      char buf[512];
      ssize_t got;
      while ((got = read(fd[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(got));
      close(fd[0]);
      int status = 0;
      waitpid(child, &status, 0);
      if (out.empty() || out[0] != 0) {
        // A measurement that failed (or a child killed, by the OOM killer say): one line, go on.
        const int failed = out.empty() ? 3 : out[0];
        std::string what = out.empty() ? (WIFSIGNALED(status)
                                              ? fmt::format("killed by signal {}", WTERMSIG(status))
                                              : std::string("no result"))
                                       : out.substr(1);
        while (!what.empty() && what.back() == '\n') what.pop_back();
        std::fprintf(stderr, "sph: error: bench with %d particles, %d threads: %s\n", particles,
                     threads, what.c_str());
        code = std::max(code, failed);
        continue;
      }
      const nlohmann::json m = nlohmann::json::parse(out.substr(1));
      if (o.json) {
        measurements.push_back(m);
      } else {
        fmt::print("{}\n", text_of(m, o));
        std::fflush(stdout);
      }
    }
  if (o.json) {
    const nlohmann::json doc = {{"description", description},
                                {"scene", o.scene.empty() ? "hydrostatic" : o.scene},
                                {"sets", o.sets},
                                {"formulation", o.formulation},
                                {"repeats", o.repeats},
                                {"profile_parts", step_part_names},
                                {"measurements", measurements}};
    fmt::print("{}\n", doc.dump(2));
  }
  return code;
}

}  // namespace sph
