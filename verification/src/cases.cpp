// The verification cases. Each bound says where it comes from.

#include <fmt/format.h>

#include <cmath>

#include "sph/formulations/formulation.hpp"
#include "sph/run.hpp"
#include "sph/verification/operators.hpp"
#include "sph/verification/verification.hpp"

namespace sph::verification {
namespace {

nlohmann::json run_named(const std::string& scene_name, const Overrides& overrides,
                         const CaseContext& ctx, const std::string& subdir) {
  const Scene* scene = find_scene(scene_name);
  if (!scene) throw std::runtime_error("no scene " + scene_name);
  const ParameterSet p = resolve_scene_input(*scene, overrides);
  RunOptions options;
  options.out_dir = ctx.out_dir / subdir;
  options.threads = ctx.threads;
  options.quiet = ctx.quiet;
  // A signal ends `sph verify` as a whole (its cases are not resumed), not one case.
  options.handle_signals = false;
  return run_scene(*scene, p, options);
}

CaseResult hydrostatic_balance(const CaseContext& ctx) {
  CaseResult r;
  // Every registered formulation. rezavand_riemann's column holds its pressure but its
  // interface sinks: its pressure-jump diffusion (p_i - p_j)/Z, weighted by impedances that
  // differ across the interface, is not zero at rest (docs/theory.md); asserted as found.
  for (const std::string& formulation : formulation_names()) {
    const auto s = run_named("hydrostatic",
                             {{"formulation", std::string(formulation)},
                              {"density_ratio", 0.5},
                              {"resolution", std::int64_t{20}},
                              {"t_end", 20.0},
                              {"output.frame_interval", 0.0}},
                             ctx, formulation);
    const auto& m = s["metrics"];
    const std::string tag = fmt::format("({}, ratio 0.5)", formulation);
    r.checks.push_back(check_at_least("completed " + tag, s["status"] == "completed", 1.0,
                                      "a column at rest must not trip the stability monitor"));
    // SPH smooths the pressure kink at the interface over about one h, an error of up to
    // (1 - ratio) rho_heavy g h = 0.0375 rho_heavy g H here (h = 1.5 dx, H = 20 dx);
    // it drives acoustic speeds ~ dp / (rho c) = 0.004 sqrt(gH), allowed three times.
    const double smoothing = 0.5 * 1.5 / 20.0;
    r.checks.push_back(check_at_most("pressure_error_l2 " + tag, m["pressure_error_l2"], smoothing,
                                     "kink smoothed over h: (1 - ratio) h / H"));
    r.checks.push_back(check_at_most("max_speed/sqrt(gH) " + tag, m["max_speed"], 0.012,
                                     "3 x the acoustic response to that imbalance"));
    const double drift = std::abs(m["interface_drift"].get<double>());
    if (formulation == "rezavand_riemann")
      r.checks.push_back(check_at_least("|interface_drift| " + tag + " (finding)", drift, 0.005,
                                        "measured 0.019 (0.38 dx) at t_star 20: the Riemann "
                                        "diffusion across the impedance jump moves the interface"));
    else
      r.checks.push_back(
          check_at_most("|interface_drift| " + tag, drift, 0.005, "a tenth of a particle spacing"));
    r.details[formulation] = s;
  }
  return r;
}

}  // namespace

const std::vector<VerificationCase>& cases() {
  static const std::vector<VerificationCase> all = {
      {"hydrostatic",
       "two layers at rest hold their hydrostatic pressure (ratio 0.5, every formulation)",
       {"quick", "full"},
       hydrostatic_balance},
      {"operators",
       "operators of eqs. 6/8 vs 10/11 and the viscous Laplacian on manufactured fields "
       "(full: perturbed sets, both refinement paths)",
       {"quick", "full"},
       operators_case},
  };
  return all;
}

}  // namespace sph::verification
