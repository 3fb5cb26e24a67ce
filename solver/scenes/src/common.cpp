#include "common.hpp"

#include <fmt/format.h>

#include <cmath>

#include "sph/formulations/formulation.hpp"
#include "sph/integrators/integrator.hpp"
#include "sph/memory.hpp"

namespace sph {

void validate_built(const BuiltScene& built) {
  try {
    Solver<2>::validate(built.initial);
  } catch (const CaseError& e) {
    std::string key = e.key;
    if (key.empty() && e.axis >= 0)
      key = built.extent_keys[e.axis].empty() ? "h_over_dx" : built.extent_keys[e.axis];
    throw InputError(key.empty() ? std::string(e.what()) : key + ": " + e.what());
  }
}

}  // namespace sph

namespace sph::scenes {
namespace {

std::string formulation_help() {
  std::string help;
  for (const FormulationEntry& f : all_formulations())
    help += fmt::format("{}{}: {}", help.empty() ? "" : "; ", f.info.name, f.info.description);
  return help;
}

}  // namespace

namespace {

// The rule text of a key that a configuration covers: "paper: 0; stabilised: 0.02".
template <class Get>
std::string configuration_rule(const std::vector<StabiliserConfiguration>& configurations,
                               Get get) {
  std::string rule = "by configuration:";
  for (const auto& c : configurations) rule += fmt::format(" {} {};", c.name, format_value(get(c)));
  rule.pop_back();
  return rule;
}

template <class Get>
void derive_from_configuration(ParamSpec& spec,
                               const std::vector<StabiliserConfiguration>& configurations,
                               Get get) {
  if (configurations.empty()) return;
  spec.derived(configuration_rule(configurations, get),
               [configurations, get](const ParameterSet& p) {
                 for (const auto& c : configurations)
                   if (c.name == p.string("configuration")) return get(c);
                 return get(configurations.front());
               });
}

}  // namespace

void declare_numerics(ParameterSchema& s, const NumericsDefaults& d) {
  const std::vector<StabiliserConfiguration>& configs = d.configurations;
  if (!configs.empty()) {
    std::vector<std::string> names;
    std::string help =
        "sets the defaults of the stabiliser keys (artificial_viscosity_alpha, xsph_epsilon, "
        "density_reinit_interval, density_reinit_method); explicit keys override:";
    for (const auto& c : configs) {
      names.push_back(c.name);
      help += fmt::format(" {}: {};", c.name, c.description);
    }
    help.pop_back();
    s.choice("configuration", configs.front().name, names, help);
  }
  s.choice("formulation", "colagrossi_landrini", formulation_names(), formulation_help());
  std::vector<std::string> kernel_names;
  std::string kernel_help = "smoothing kernel:";
  for (const KernelInfo& k : kernels) {
    kernel_names.emplace_back(k.name);
    kernel_help += fmt::format(" {} ({});", k.name, k.description);
  }
  kernel_help.pop_back();
  s.choice("kernel", "wendland_c2", kernel_names, kernel_help);
  s.real("h_over_dx", d.h_over_dx, "-", "smoothing length over particle spacing")
      .above(0.5)
      .at_most(4.0);
  std::string integrator_help = "time integration:";
  for (const IntegratorInfo& i : integrators())
    integrator_help += fmt::format(" {} ({}, {} evaluation{}/step);", i.name, i.description,
                                   i.evaluations_per_step, i.evaluations_per_step > 1 ? "s" : "");
  integrator_help.pop_back();
  s.choice("integrator", "verlet", integrator_names(), integrator_help);
  s.choice("neighbour_list", "compact", {"indices", "compact"},
           "neighbour-list storage, the same neighbours in the same order (results bitwise "
           "equal): compact (1 byte an entry: 74-104 bytes a particle less than indices, within "
           "250 bytes a particle) or indices (4 bytes an entry: 5% faster on the dam break, 15% "
           "on the hydrostatic column: docs/performance.md)");
  s.real("cfl", d.cfl, "-", "acoustic Courant number: dt <= cfl h / max(c + |u|)")
      .above(0.0)
      .at_most(2.0);
  derive_from_configuration(s.real("artificial_viscosity_alpha", d.artificial_viscosity_alpha, "-",
                                   "Monaghan artificial viscosity, linear term alpha (0 = off)")
                                .at_least(0.0),
                            configs, [](const StabiliserConfiguration& c) {
                              return ParamValue{c.artificial_viscosity_alpha};
                            });
  s.real("artificial_viscosity_beta", 0.0, "-",
         "Monaghan artificial viscosity, quadratic term beta")
      .at_least(0.0);
  derive_from_configuration(
      s.real("xsph_epsilon", d.xsph_epsilon, "-",
             "XSPH correction epsilon as in the seed paper (eps/2 sum m_j/rhobar (u_j-u_i) W); 0 = "
             "off")
          .at_least(0.0)
          .at_most(2.0),
      configs, [](const StabiliserConfiguration& c) { return ParamValue{c.xsph_epsilon}; });
  s.real("density_diffusion", 0.0, "-",
         "delta-SPH density diffusion delta (Antuono et al. 2010, 2012), within each phase, with "
         "the renormalised density gradient; 0.1 is the usual value; 0 = off; not with hu_adams "
         "(density by summation)")
      .at_least(0.0)
      .at_most(1.0);
  s.choice("density_diffusion_model", "antuono", {"antuono", "fourtakas", "molteni_colagrossi"},
           "the density gradients in the diffusion's psi_ij: antuono, each particle's renormalised "
           "gradient (a pre-pass over the neighbours; a linear density field is not diffused); "
           "fourtakas, the phase's hydrostatic gradient rho0 g/c0^2 (Fourtakas et al. 2019, "
           "linearised; no pre-pass; a hydrostatic column is diffused only at the order of its "
           "curvature; without gravity it is molteni_colagrossi); molteni_colagrossi, none "
           "(Molteni & Colagrossi 2009: diffuses the hydrostatic gradient too); only with "
           "density_diffusion > 0");
  s.real("interface_epsilon", 0.05, "-",
         "formulation grenier only: the interface repulsion eps (|p_i| V_i^2 + |p_j| V_j^2) "
         "between phases (Grenier et al. 2009; 0.05 is GPUSPH's default)")
      .at_least(0.0)
      .at_most(1.0);
  derive_from_configuration(
      s.integer("density_reinit_interval", d.density_reinit_interval, "steps",
                "re-initialise the density every N steps (0 = never), within each phase")
          .at_least(0),
      configs,
      [](const StabiliserConfiguration& c) { return ParamValue{c.density_reinit_interval}; });
  derive_from_configuration(
      s.choice("density_reinit_method", "mls", {"mls", "shepard"},
               "density re-initialisation: first-order MLS or Shepard filter"),
      configs,
      [](const StabiliserConfiguration& c) { return ParamValue{c.density_reinit_method}; });
  s.real("t_end", d.t_end, "t_star", "end time").above(0.0);
  s.real("start_damping", 0.0, "t_star",
         "damp every velocity by exp(-dt/tau) after each step until this time, tau = "
         "start_damping / 20: the start's transients (the initial state's imbalance in the "
         "discrete equations) decay before the flow is released; a diagnostic, not a physical "
         "term; 0 = off")
      .at_least(0.0);
  s.real("output.diagnostics_interval", d.diagnostics_interval, "t_star",
         "time between rows of diagnostics.csv")
      .above(0.0);
  s.real("output.frame_interval", d.frame_interval, "t_star",
         "time between VTU frames (0 = no frames)")
      .at_least(0.0);
}

namespace {

ParamSpec& declare_density_ratio(ParameterSchema& s, double default_density_ratio) {
  return s.real("density_ratio", default_density_ratio, "-", "rho_light / rho_heavy")
      .above(0.0)
      .at_most(1.0);
}

void declare_monitor(ParameterSchema& s) {
  s.real(
       "monitor.max_mach", 1.0, "-",
       "stability bound on a particle's Mach number |u|/c0, c0 the reference sound speed of its "
       "own "
       "phase: at Mach 1 a phase is no longer weakly compressible (its density varies by O(Ma^2) = "
       "O(1), not the ~1% the sound speeds are chosen for); judged per phase because the phases' "
       "sound speeds differ (c_light = 14 c_heavy at density ratio 0.001 with equal B)")
      .above(0.0)
      .infinity_allowed();
  s.real("monitor.max_speed", INFINITY, "velocity",
         "an absolute cap on any particle's speed on top of the Mach bound (inf = none)")
      .above(0.0)
      .infinity_allowed();
  s.real(
       "monitor.max_density_deviation", 0.2, "-",
       "stability bound on |rho/rho0 - 1|, rho0 the rest density of the particle's own phase: 20 "
       "times the ~1% variation the sound speeds are chosen for, so the phase has left the weakly "
       "compressible regime its EOS (eq. 2) models")
      .above(0.0)
      .infinity_allowed();
  s.real("monitor.max_wall_penetration", 0.5, "dx",
         "a particle less than this beyond a wall is reflected back; farther ends the run")
      .above(0.0);
}

// Everything of the two-phase EOS after the density ratio.
void declare_eos_after_ratio(ParameterSchema& s, std::string heavy_speed_rule,
                             std::function<double(const ParameterSet&)> heavy_speed,
                             double default_gamma_light, std::string background_rule,
                             std::function<double(const ParameterSet&)> background) {
  s.real("gamma_heavy", 7.0, "-", "EOS exponent of the heavy phase (eq. 2)").at_least(1.0);
  s.real("gamma_light", default_gamma_light, "-", "EOS exponent of the light phase (eq. 2)")
      .at_least(1.0);
  s.real("sound_speed_heavy", 0.0, "velocity", "reference sound speed of the heavy phase")
      .above(0.0)
      .derived(std::move(heavy_speed_rule),
               [f = std::move(heavy_speed)](const ParameterSet& p) { return f(p); });
  s.real("sound_speed_light", 0.0, "velocity", "reference sound speed of the light phase")
      .above(0.0)
      .derived(
          "B equal in both phases (our choice; the seed paper does not state one): c_heavy "
          "sqrt(gamma_light / (gamma_heavy density_ratio))",
          [](const ParameterSet& p) {
            return p.real("sound_speed_heavy") *
                   std::sqrt(p.real("gamma_light") /
                             (p.real("gamma_heavy") * p.real("density_ratio")));
          });
  ParamSpec& pb =
      s.real("background_pressure", 0.0, "pressure", "constant added to eq. 2 in both phases")
          .at_least(0.0);
  if (background)
    pb.derived(std::move(background_rule),
               [f = std::move(background)](const ParameterSet& p) { return f(p); });
}

}  // namespace

void declare_physics(ParameterSchema& s, const EosDeclaration& eos,
                     const std::optional<SurfaceTensionDeclaration>& surface_tension) {
  if (surface_tension) {
    ParamSpec& sigma =
        s.real(
             "surface_tension", 0.0, "force/length",
             "sigma between the phases (0 = off); pressure jump sigma/R across a drop of radius R")
            .at_least(0.0);
    if (!surface_tension->sigma_rule.empty())
      sigma.derived(surface_tension->sigma_rule,
                    [f = surface_tension->sigma](const ParameterSet& p) { return f(p); });
    s.choice("surface_tension_model", "csf", {"csf", "cohesion"},
             "csf: continuum surface stress, conservative form (Hu & Adams 2006); cohesion: "
             "same-phase van der Waals attraction with H = 2h (Nugent & Posch 2000)");
  }
  ParamSpec& ratio =
      declare_density_ratio(s, eos.density_ratio_rule.empty() ? eos.density_ratio : 0.0);
  if (!eos.density_ratio_rule.empty())
    ratio.derived(eos.density_ratio_rule,
                  [f = eos.density_ratio_of](const ParameterSet& p) { return f(p); });
  declare_eos_after_ratio(s, eos.heavy_speed_rule, eos.heavy_speed, eos.gamma_light,
                          eos.background_rule, eos.background);
  declare_monitor(s);
}

ParamSpec& declare_viscous_stress(ParameterSchema& s) {
  return s.choice("viscous_stress", "laplacian", {"laplacian", "full"},
           "laplacian: the pair viscosity's div(mu grad u) (Morris et al. 1997); full: plus "
           "div(mu (grad u^T - (div u) I)), the Newtonian stress's part that acts where mu "
           "jumps (two passes; docs/theory.md)");
}

CommonParameters CommonParameters::read(const ParameterSet& p) {
  CommonParameters c;
  c.formulation = p.string("formulation");
  c.kernel = kernel_kind(p.string("kernel"));
  c.h_over_dx = p.real("h_over_dx");
  c.integrator = p.string("integrator");
  c.cfl = p.real("cfl");
  c.neighbour_storage = p.string("neighbour_list") == "compact" ? NeighbourStorage::compact
                                                                : NeighbourStorage::indices;
  c.artificial_viscosity_alpha = p.real("artificial_viscosity_alpha");
  c.artificial_viscosity_beta = p.real("artificial_viscosity_beta");
  c.xsph_epsilon = p.real("xsph_epsilon");
  c.density_diffusion = p.real("density_diffusion");
  c.density_diffusion_model = p.string("density_diffusion_model") == "fourtakas"
                                  ? DensityDiffusionModel::Fourtakas
                              : p.string("density_diffusion_model") == "molteni_colagrossi"
                                  ? DensityDiffusionModel::MolteniColagrossi
                                  : DensityDiffusionModel::Antuono;
  c.interface_epsilon = p.real("interface_epsilon");
  c.density_reinit_interval = static_cast<int>(p.integer("density_reinit_interval"));
  c.density_reinit = c.density_reinit_interval == 0                   ? DensityReinit::None
                     : p.string("density_reinit_method") == "shepard" ? DensityReinit::Shepard
                                                                      : DensityReinit::Mls;
  c.output.t_end = p.real("t_end");
  c.output.diagnostics_interval = p.real("output.diagnostics_interval");
  c.output.frame_interval = p.real("output.frame_interval");
  auto bound = [&](const char* key, double interval, double most, const char* what) {
    if (interval > 0.0 && !(c.output.t_end / interval <= most))
      throw InputError(
          fmt::format("{}: expected at least t_end / {:g} = {:.6g} (at most {:g} {}), got {:.6g}",
                      key, most, c.output.t_end / most, most, what, interval));
  };
  bound("output.diagnostics_interval", c.output.diagnostics_interval, max_diagnostics_rows, "rows");
  bound("output.frame_interval", c.output.frame_interval, max_frames, "frames");

  c.density_ratio = p.real("density_ratio");
  c.gamma_heavy = p.real("gamma_heavy");
  c.gamma_light = p.real("gamma_light");
  c.sound_speed_heavy = p.real("sound_speed_heavy");
  c.sound_speed_light = p.real("sound_speed_light");
  c.background_pressure = p.real("background_pressure");

  if (p.has("surface_tension")) {
    c.surface_tension = p.real("surface_tension");
    c.surface_tension_model = p.string("surface_tension_model") == "cohesion"
                                  ? SurfaceTensionModel::Cohesion
                                  : SurfaceTensionModel::Csf;
  }
  if (p.has("viscous_stress") && p.string("viscous_stress") == "full")
    c.viscous_stress = ViscousStressForm::Full;
  c.monitor.max_speed = p.real("monitor.max_speed");
  c.monitor.max_mach = p.real("monitor.max_mach");
  c.monitor.max_density_deviation = p.real("monitor.max_density_deviation");
  c.monitor.max_wall_penetration = p.real("monitor.max_wall_penetration");
  return c;
}

PhysicsConfig<2> CommonParameters::physics(double dx, double rho_heavy) const {
  PhysicsConfig<2> c;
  c.formulation = formulation;
  c.kernel = kernel;
  c.dx = dx;
  c.h = h_over_dx * dx;
  c.integrator = integrator;
  c.cfl = cfl;
  c.artificial_viscosity_alpha = artificial_viscosity_alpha;
  c.artificial_viscosity_beta = artificial_viscosity_beta;
  c.xsph_epsilon = xsph_epsilon;
  c.density_diffusion = density_diffusion;
  c.density_diffusion_model = density_diffusion_model;
  c.interface_epsilon = interface_epsilon;
  c.density_reinit = density_reinit;
  c.density_reinit_interval = density_reinit_interval;
  c.neighbour_storage = neighbour_storage;
  c.surface_tension = surface_tension;
  c.surface_tension_model = surface_tension_model;
  c.viscous_stress = viscous_stress;
  c.monitor = monitor;
  c.phases = {
      Phase{"heavy", Eos(rho_heavy, sound_speed_heavy, gamma_heavy, background_pressure)},
      Phase{"light",
            Eos(rho_heavy * density_ratio, sound_speed_light, gamma_light, background_pressure)},
  };
  return c;
}

void check_memory(const PhysicsConfig<2>& physics, double n, double ghosts) {
  const std::string shortfall = memory_shortfall(physics, n, ghosts);
  if (!shortfall.empty()) throw InputError("resolution: " + shortfall);
}

void fill_lattice(const PhysicsConfig<2>& physics, double x0, double x1, double y0, double y1,
                  double dx, const std::function<void(double, double)>& add) {
  // Counted in floating point first: a huge resolution must not overflow the count.
  const double cols = std::round((x1 - x0) / dx), rows = std::round((y1 - y0) / dx);
  if (!(cols >= 0.0 && rows >= 0.0))
    throw InputError(
        fmt::format("resolution: the lattice would have {:.3g} x {:.3g} particles", cols, rows));
  if (cols * rows == 0.0) return;
  check_memory(physics, cols * rows, ghost_bound(physics, x1 - x0, y1 - y0));
  const long nx = static_cast<long>(cols), ny = static_cast<long>(rows);
  for (long j = 0; j < ny; ++j)
    for (long i = 0; i < nx; ++i) add(x0 + (i + 0.5) * dx, y0 + (j + 0.5) * dx);
}

Boundaries<2> box_boundaries(double x0, double x1, double y0, double y1, SideKind left,
                             SideKind right, SideKind bottom, SideKind top) {
  Boundaries<2> b;
  b.domain.lo = Vec2{{x0, y0}};
  b.domain.hi = Vec2{{x1, y1}};
  b.side[0] = {left, right};
  b.side[1] = {bottom, top};
  return b;
}

SideKind side_kind(const std::string& name) {
  if (name == "free_slip") return SideKind::FreeSlip;
  if (name == "no_slip") return SideKind::NoSlip;
  if (name == "periodic") return SideKind::Periodic;
  return SideKind::Open;
}

}  // namespace sph::scenes
