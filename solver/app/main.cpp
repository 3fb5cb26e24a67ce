// The `sph` command: parse, dispatch, print. Exit codes:
//   0    success (a run that completed, or ended unstable: a verdict, not an error)
//   1    a failed verification check, a run unstable with --fail-on-unstable, or
//        a run that ended with an error that is neither input nor environment
//   2    bad input: one line on stderr naming the key; nothing is written
//   3    an environment fault: unwritable output, disk full, out of memory
//   128 + signal (130 SIGINT, 143 SIGTERM)  a run stopped with a checkpoint
// Every error is one line on stderr.

#include <fmt/format.h>
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>

#include "bench.hpp"
#include "sph/formulations/formulation.hpp"
#include "sph/integrators/integrator.hpp"
#include "sph/output.hpp"
#include "sph/run.hpp"
#include "sph/schedule.hpp"
#include "sph/verification/verification.hpp"

namespace {

constexpr int exit_failed = 1, exit_bad_input = 2, exit_environment = 3;

// A message on one line, whatever it holds (the values in it are the user's).
std::string one_line(std::string_view message) {
  if (message.size() <= 4000) return sph::escape_controls(message);
  return sph::escape_controls(message.substr(0, 4000)) + "...";
}

int fail(int code, std::string_view message) {
  std::fprintf(stderr, "sph: error: %s\n", one_line(message).c_str());
  return code;
}

void print_scene(const sph::Scene& scene) {
  fmt::print("{}: {}\n  time: {}\n", scene.name(), scene.summary(), scene.time_scale());
  const sph::ParameterSchema schema = scene.schema();
  for (const auto& p : schema.specs()) {
    const std::string def =
        p.derived_default ? "derived: " + p.derived_rule : sph::format_value(p.default_value);
    fmt::print("  {:<30} {:<10} default {}\n", p.key, p.unit, def);
    fmt::print("  {:<30} {}; {}\n", "", p.help, p.expected());
  }
}

nlohmann::json value_json(const sph::ParamValue& v) {
  return std::visit(
      [&](const auto& x) -> nlohmann::json {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, double>)
          if (!std::isfinite(x)) return sph::format_value(v);  // inf: JSON has no infinity
        return x;
      },
      v);
}

nlohmann::json scene_json(const sph::Scene& scene) {
  nlohmann::json params = nlohmann::json::array();
  const sph::ParameterSchema schema = scene.schema();
  for (const auto& p : schema.specs()) {
    nlohmann::json j = {{"key", p.key}, {"unit", p.unit}, {"help", p.help}, {"expected", p.expected()}};
    if (p.derived_default) j["derived"] = p.derived_rule;
    else j["default"] = value_json(p.default_value);
    if (!p.choices.empty()) j["choices"] = p.choices;
    params.push_back(j);
  }
  return {{"name", scene.name()}, {"summary", scene.summary()}, {"time", scene.time_scale()},
          {"parameters", params}};
}

// Everything `sph` offers, from the registries: what the studies read.
nlohmann::json catalogue_json() {
  nlohmann::json scenes = nlohmann::json::array();
  for (const auto& s : sph::all_scenes()) scenes.push_back(scene_json(*s));
  nlohmann::json formulations = nlohmann::json::array();
  for (const sph::FormulationEntry& f : sph::all_formulations())
    formulations.push_back({{"name", f.info.name},
                            {"description", f.info.description},
                            {"equations", f.info.equations},
                            {"reference", f.info.reference},
                            {"csf", f.make_csf != nullptr}});
  nlohmann::json kernels = nlohmann::json::array();
  for (const sph::KernelInfo& k : sph::kernels)
    kernels.push_back({{"name", k.name},
                       {"description", k.description},
                       {"built", sph::kernel_built(k.name)},
                       {"support_factor", k.support_factor},
                       {"reference", k.reference}});
  nlohmann::json integrators = nlohmann::json::array();
  for (const sph::IntegratorInfo& i : sph::integrators())
    integrators.push_back({{"name", i.name},
                           {"description", i.description},
                           {"evaluations_per_step", i.evaluations_per_step},
                           {"reference", i.reference}});
  nlohmann::json cases = nlohmann::json::array();
  for (const auto& c : sph::verification::cases())
    cases.push_back({{"name", c.name}, {"summary", c.summary}, {"suites", c.suites}});
  return {{"scenes", scenes},
          {"formulations", formulations},
          {"kernels", kernels},
          {"integrators", integrators},
          {"verification_cases", cases}};
}

void print_catalogue() {
  fmt::print("formulations (formulation = NAME):\n");
  for (const sph::FormulationEntry& f : sph::all_formulations())
    fmt::print("  {:<22} {}\n  {:<22} {}; {}\n", f.info.name, f.info.description, "", f.info.equations,
               f.info.reference);
  fmt::print("\nkernels (kernel = NAME):\n");
  for (const sph::KernelInfo& k : sph::kernels)
    fmt::print("  {:<22} {}; {}{}\n", k.name, k.description, k.reference,
               sph::kernel_built(k.name) ? "" : " (not built into this binary)");
  fmt::print("\nintegrators (integrator = NAME):\n");
  for (const sph::IntegratorInfo& i : sph::integrators())
    fmt::print("  {:<22} {} ({} evaluation{}/step)\n", i.name, i.description, i.evaluations_per_step,
               i.evaluations_per_step > 1 ? "s" : "");
  fmt::print("\n");
}

}  // namespace

int main(int argc, char** argv) {
  // Every array above 128 KiB is mapped and given back when freed. glibc otherwise raises
  // this threshold to the largest block freed so far (the scene's arrays as they grow), and
  // the solver's arrays below it then come from the heap, among the scene's freed
  // temporaries, which stay resident: 24 bytes a particle of the dam break at 160k
  // (docs/performance.md, "The heap's share").
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  sph::use_default_loop_schedule();
  CLI::App app{"sph2phase: two-phase SPH, formulations compared on one harness"};
  app.require_subcommand(1);

  auto* list = app.add_subcommand("list", "scenes, their parameters, defaults and units");
  std::string list_scene;
  bool list_json = false;
  list->add_option("scene", list_scene, "show one scene only");
  list->add_flag("--json", list_json, "machine-readable output");

  auto* run = app.add_subcommand("run", "run a scene; writes scene.toml, diagnostics.csv, summary.json, frames/");
  std::string scene_file, scene_name, out_dir = "out", resume_dir;
  std::vector<std::string> sets;
  int threads = 0;
  double checkpoint_interval = 0.0;
  bool quiet = false, fail_on_unstable = false, dry_run = false;
  run->add_option("input", scene_file, "scene TOML file");
  run->add_option("--scene", scene_name, "scene by name (defaults for every parameter)");
  run->add_option("--set", sets, "override a parameter: key=value (TOML value, dotted keys)")->take_all();
  auto* out_option = run->add_option("--out", out_dir, "output folder")->capture_default_str();
  auto* threads_option =
      run->add_option("--threads", threads, "OpenMP threads, 1 to 4 per core (results do not depend on it)");
  run->add_flag("--quiet", quiet, "no progress on stderr");
  run->add_flag("--fail-on-unstable", fail_on_unstable, "exit 1 when the run ends unstable");
  run->add_flag("--dry-run", dry_run, "print the resolved scene.toml and run nothing");
  auto* checkpoint_option = run->add_option("--checkpoint-interval", checkpoint_interval,
                                            "write DIR/checkpoint.bin every SECONDS of wall time "
                                            "(always when stopped by SIGINT/SIGTERM)")
                               ->type_name("SECONDS");
  run->add_option(
      "--resume", resume_dir,
      "continue the interrupted or killed run in DIR from DIR/checkpoint.bin, writing into DIR")
      ->type_name("DIR");

  auto* verify = app.add_subcommand("verify", "run the verification cases; exit 1 if any fails");
  std::string suite = "quick", case_name, verify_out = "results/verify";
  verify->add_option("--suite", suite, "quick or full")->check(CLI::IsMember({"quick", "full"}))->capture_default_str();
  verify->add_option("--case", case_name, "one case by name");
  verify->add_option("--out", verify_out, "output folder")->capture_default_str();
  auto* verify_threads = verify->add_option("--threads", threads, "OpenMP threads");
  bool verify_list = false, verbose = false;
  verify->add_flag("--list", verify_list, "list the cases and exit");
  verify->add_flag("--verbose", verbose, "show the progress of each run");

  auto* bench = app.add_subcommand("bench", "throughput of the full right-hand side (prints figures)");
  sph::BenchOptions bench_options;
  bench->add_option("--particles", bench_options.particle_counts, "approximate particle counts")->capture_default_str();
  bench->add_option("--threads", bench_options.thread_counts, "thread counts")->capture_default_str();
  bench->add_option("--steps", bench_options.steps, "time steps per measurement")->capture_default_str();
  bench->add_option("--repeats", bench_options.repeats, "measurements per configuration (the fastest is shown)")->capture_default_str();
  bench->add_option("--formulation", bench_options.formulation, "formulation")->capture_default_str();
  bench->add_flag("--memory", bench_options.memory, "also the solver's arrays by owner (bytes per fluid particle)");
  bench->add_flag("--profile", bench_options.profile, "also the share of each part of a step (wall time)");
  bench->add_flag("--json", bench_options.json, "one JSON document on stdout instead of the table");
  bench->add_option("--scene", bench_options.scene,
                    "time this scene's own case (its defaults and --set) instead of the hydrostatic one");
  bench->add_option("--set", bench_options.sets, "override a parameter of the case timed (the hydrostatic one or --scene), key=value");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    return fail(exit_bad_input, e.what());
  }

  try {
    if ((threads_option->count() > 0 || verify_threads->count() > 0)) sph::check_threads(threads);

    if (*list) {
      if (!list_scene.empty()) {
        const sph::Scene* s = sph::find_scene(list_scene);
        if (!s)
          throw sph::InputError(fmt::format("scene: unknown scene '{}'", sph::shown(list_scene)));
        if (list_json) fmt::print("{}\n", scene_json(*s).dump(2));
        else print_scene(*s);
        return 0;
      }
      if (list_json) {
        fmt::print("{}\n", catalogue_json().dump(2));
        return 0;
      }
      print_catalogue();
      for (const auto& s : sph::all_scenes()) {
        print_scene(*s);
        fmt::print("\n");
      }
      fmt::print("verification cases (sph verify --case NAME):\n");
      for (const auto& c : sph::verification::cases())
        fmt::print("  {:<28} {}\n", c.name, c.summary);
      return 0;
    }

    if (*run) {
      if (checkpoint_option->count() > 0 &&
          !(checkpoint_interval > 0.0 && std::isfinite(checkpoint_interval)))
        throw sph::InputError(
            fmt::format("--checkpoint-interval: expected a number of seconds > 0, got {}",
                        checkpoint_interval));
      std::map<std::string, sph::RawValue> input;
      sph::RunOptions options;
      if (!resume_dir.empty()) {
        // Everything comes from DIR: its scene.toml is the resolved input.
        if (!scene_file.empty() || !scene_name.empty() || !sets.empty() ||
            out_option->count() > 0 || dry_run)
          throw sph::InputError(
              "--resume: the scene and the folder come from DIR (no input file, --scene, "
              "--set, --out or --dry-run with it)");
        const std::filesystem::path toml = std::filesystem::path(resume_dir) / "scene.toml";
        std::error_code ec;
        if (!std::filesystem::is_regular_file(toml, ec))
          throw sph::InputError(fmt::format(
              "--resume: {} has no scene.toml (not the folder of a run)", sph::shown(resume_dir)));
        scene_file = toml.string();
        out_dir = resume_dir;
        options.resume = true;
      }
      if (!scene_file.empty()) input = sph::read_toml_file(scene_file);
      for (const auto& s : sets) {
        auto [k, v] = sph::parse_override(s);
        input[k] = v;
      }
      if (scene_name.empty()) {
        auto it = input.find("scene");
        if (it == input.end())
          throw sph::InputError("scene: expected a scene name (`scene = \"...\"` in the input or --scene NAME)");
        scene_name = sph::scene_name_of(it->second);
      }
      const sph::Scene* scene = sph::find_scene(scene_name);
      if (!scene) {
        std::string names;
        for (const auto& s : sph::all_scenes()) names += (names.empty() ? "" : ", ") + s->name();
        throw sph::InputError(fmt::format("scene: unknown scene '{}' (expected one of {})",
                                          sph::shown(scene_name), names));
      }
      const sph::ParameterSet parameters = sph::resolve_scene_input(*scene, input);
      if (dry_run) {
        sph::validate_scene(*scene, parameters);  // inconsistent parameters are input errors here too
        fmt::print("{}", parameters.to_toml(scene->name()));
        return 0;
      }
      if (out_dir.empty()) throw sph::InputError("--out: expected a folder, got an empty path");
      options.out_dir = out_dir;
      options.threads = threads;
      options.quiet = quiet;
      options.checkpoint_interval = checkpoint_interval;
      const sph::RunOutcome outcome = sph::run(*scene, parameters, options);
      const nlohmann::json& summary = outcome.summary;
      const std::string status = summary["status"];
      if (!quiet) {
        fmt::print("{}: {} at t_star = {:.4g} after {} steps ({:.1f} s){}\n", scene->name(), status,
                   summary["t_end_reached"].get<double>(), summary["steps"].get<std::uint64_t>(),
                   summary["wall_seconds"].get<double>(),
                   status == "completed" ? "" : ": " + summary["reason"].get<std::string>());
        fmt::print("{}\n", summary["metrics"].dump());
      }
      switch (outcome.ending) {
        case sph::RunOutcome::Ending::Interrupted:
          if (!quiet)
            std::fprintf(stderr, "sph: %s\n",
                         one_line(summary["reason"].get<std::string>()).c_str());
          return 128 + outcome.signal;
        case sph::RunOutcome::Ending::Environment:
          return fail(exit_environment, summary["reason"].get<std::string>());
        case sph::RunOutcome::Ending::Failed:
          return fail(exit_failed, summary["reason"].get<std::string>());
        case sph::RunOutcome::Ending::Finished:
          break;
      }
      if (status == "unstable" && fail_on_unstable) return exit_failed;
      return 0;
    }

    if (*verify) {
      std::vector<const sph::verification::VerificationCase*> selected;
      for (const auto& c : sph::verification::cases()) {
        const bool in_suite = std::find(c.suites.begin(), c.suites.end(), suite) != c.suites.end();
        if (case_name.empty() ? in_suite : c.name == case_name) selected.push_back(&c);
      }
      if (verify_list) {
        for (const auto* c : selected) fmt::print("{:<28} {}\n", c->name, c->summary);
        return 0;
      }
      if (selected.empty())
        throw sph::InputError(
            fmt::format("--case: unknown verification case '{}'", sph::shown(case_name)));
      sph::verification::CaseContext ctx;
      ctx.out_dir = verify_out;
      ctx.threads = threads;
      ctx.quiet = !verbose;
      ctx.suite = suite;
      return sph::verification::run_cases(selected, ctx) ? 0 : 1;
    }

    if (*bench) return sph::run_bench(bench_options);
  } catch (const sph::InputError& e) {
    return fail(exit_bad_input, e.what());
  } catch (const sph::OutputError& e) {
    return fail(exit_environment, e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    return fail(exit_environment, e.what());
  } catch (const std::bad_alloc&) {
    return fail(exit_environment, "out of memory");
  } catch (const std::exception& e) {
    return fail(exit_failed, e.what());
  }
  return 0;
}
