// A standing wave on the interface between two layers, periodic in x, between
// rigid free-slip lids: heavy (depth h1) below, light (depth h2) above. Linear
// theory (e.g. Lamb, Hydrodynamics, secs. 231 and 267, with rigid lids), with
// surface tension sigma (capillary-gravity waves):
//   omega^2 = [g k (rho1 - rho2) + sigma k^3] / (rho1 coth(k h1) + rho2 coth(k h2)).
// Inverted for the measured omega, the same relation gives the surface tension
// the wave feels; minus sigma it is the numerical one (metric sigma_numerical).
//
// Initial state: the linear standing mode at its largest elevation, where it
// is at rest. Particles of the lattice are moved by the mode's Lagrangian
// displacement xi = grad Phi (divergence free, so particle volumes stay dx^2
// to first order; the exact cell area of the map is used for the mass), and
// the pressure is the mode's pressure at that instant: the hydrostatic
// pressure of the undisplaced column continued within each phase, plus the
// dynamic part -rho dphi/dt. Across the displaced interface that pressure jumps
// by sigma times the curvature (continuous at sigma = 0: this is the dispersion
// relation), so the start has no pressure imbalance to relax acoustically; the
// density follows from each phase's EOS.
//
// Probe: the height of heavy fluid in a vertical line, the kernel-weighted
// heavy-phase colour function integrated from bottom to lid (sub-particle
// resolution, exact 1 or 0 away from the interface), at the crest x = 0 and
// the trough x = wavelength/2. The mode's elevation is half their difference,
// which cancels changes of the mean level (the layers' weak compressibility).
// Frequency and damping come from a least-squares fit of a damped cosine to
// that signal, started from its own mean crossings.

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "sph/measures/colour_field.hpp"
#include "common.hpp"
#include "walls.hpp"
#include "sph/measures/damped_cosine_fit.hpp"
#include "sph/references/hydrostatic_column.hpp"
#include "sph/references/two_layer_waves.hpp"
#include "sph/scene.hpp"

namespace sph::scenes {
using namespace sph::measures;
using references::LinearMode;
namespace {

constexpr double pi = std::numbers::pi;

LinearMode mode_of(const ParameterSet& p) {
  return {p.real("g"),           2.0 * pi / p.real("wavelength"), p.real("depth_heavy"),
          p.real("depth_light"), p.real("density_ratio"),         p.real("amplitude"),
          p.real("surface_tension")};
}

class InterfacialWaveProbes final : public SceneProbes {
 public:
  InterfacialWaveProbes(LinearMode mode, ColourField colour, double dx, double period)
      : mode_(mode), colour_(std::move(colour)), dx_(dx), period_(period) {}

  std::vector<std::string> names() const override {
    return {"interface_elevation", "elevation_crest", "elevation_trough", "mixed_fraction"};
  }

  void sample(const Solver<2>& s, double, std::vector<double>& v) override {
    colour_.bind(s.particles());
    const double crest = elevation(0.0), trough = elevation(0.5 * wavelength());
    // The mode's amplitude: half the crest-trough difference, so that a change of
    // the mean level (the layers' weak compressibility, ~1% of their depth) cancels.
    const double eta = 0.5 * (crest - trough);
    if (time_.empty() || s.time() > time_.back()) {
      time_.push_back(s.time());
      elevation_.push_back(eta);
    }
    v = {eta, crest, trough, colour_.mixed_fraction()};
  }

  nlohmann::json metrics(const Solver<2>& s) override {
    colour_.bind(s.particles());
    const DampedCosine fit = fit_damped_cosine(time_, elevation_);
    const double omega_theory = mode_.omega();
    const double nan = NAN;
    const double omega = fit.ok ? fit.omega : nan;
    return {
        {"omega_measured", omega},
        {"omega_theory", omega_theory},
        {"omega_error", (omega - omega_theory) / omega_theory},
        {"omega_error_abs", std::abs(omega - omega_theory) / omega_theory},  // for order fits
        {"sigma_numerical", mode_.sigma_for(omega) - mode_.sigma},
        {"damping_rate", fit.ok ? fit.damping : nan},
        {"damping_per_period", fit.ok ? fit.damping * period_ : nan},
        {"amplitude_measured", fit.ok ? fit.amplitude : nan},
        {"fit_residual", fit.ok ? fit.rms_residual / mode_.a : nan},
        {"mean_crossings", fit.mean_crossings},
        {"periods_fitted", time_.empty() ? 0.0 : (time_.back() - time_.front()) / period_},
        {"mixed_fraction", colour_.mixed_fraction()},
    };
  }

  void save(StateWriter& out) const override {
    out.values(time_);
    out.values(elevation_);
  }
  void restore(StateReader& in) override {
    in.values(time_);
    in.values(elevation_, time_.size(), "elevations");
  }

 private:
  double wavelength() const { return 2.0 * pi / mode_.k; }
  // Height of heavy fluid in the vertical line at x, minus the rest depth.
  double elevation(double x) const {
    return colour_.column_integral(x, 0.0, mode_.h1 + mode_.h2, heavy, 0.25 * dx_) - mode_.h1;
  }

  LinearMode mode_;
  ColourField colour_;
  double dx_, period_;
  std::vector<double> time_, elevation_;
};

class InterfacialWave final : public Scene {
 public:
  std::string name() const override { return "interfacial_wave"; }
  std::string summary() const override {
    return "standing wave on the interface of two layers between rigid lids, periodic in x "
           "(linear theory frequency)";
  }
  std::string time_scale() const override {
    return "t_star = t omega_theory / (2 pi): periods of the linear-theory wave";
  }

  ParameterSchema schema() const override {
    ParameterSchema s;
    // h/dx = 2.5: a square lattice under pressure is unstable at h/dx = 1.5 (noise of the
    // order of the wave's own velocities after about a period), and at h/dx = 2 the
    // lattice's spurious shear stiffness, proportional to the absolute pressure, raises
    // omega by ~4% at every resolution (docs/verification/interfacial_wave.md).
    declare_numerics(s, {.t_end = 3.0,
                         .diagnostics_interval = 0.02,
                         .frame_interval = 0.0,
                         .h_over_dx = 2.5});
    s.integer("resolution", 40, "-",
              "particles per wavelength (wavelength / dx); the periodic axis must hold three "
              "neighbour cells of support + skin: at least 18 at h/dx = 2.5 (24 with the quintic "
              "kernel)")
        .at_least(8);
    s.real("wavelength", 1.0, "length", "wavelength = box width (periodic), k = 2 pi / wavelength")
        .above(0.0);
    s.real("depth_heavy", 0.5, "length", "heavy layer depth h1 (a multiple of dx)").above(0.0);
    s.real("depth_light", 0.5, "length", "light layer depth h2 (a multiple of dx)").above(0.0);
    s.real("amplitude", 0.01, "length",
           "initial interface displacement a: y = h1 + a cos(k x); k a << 1 for linear theory")
        .above(0.0);
    s.real("g", 1.0, "acceleration", "gravity").above(0.0);
    s.real("viscosity", 0.0, "length^2/time",
           "kinematic viscosity nu of both phases (laminar, Morris et al. 1997); 0 = inviscid")
        .at_least(0.0);
    declare_physics(
        s,
        {.density_ratio = 0.5,
         .heavy_speed_rule = "10 max(sqrt(g (h1 + h2)), a omega coth(k h)): hydrostatic density "
                             "variation ~1%, 10x the largest speed of linear theory",
         .heavy_speed =
             [](const ParameterSet& p) {
               const double H = p.real("depth_heavy") + p.real("depth_light");
               return 10.0 * std::max(std::sqrt(p.real("g") * H), mode_of(p).max_speed());
             }},
        SurfaceTensionDeclaration{});
    declare_viscous_stress(s);
    declare_wall_model(s);
    return s;
  }

  BuiltScene build(const ParameterSet& p) const override {
    const double L = p.real("wavelength"), h1 = p.real("depth_heavy"), h2 = p.real("depth_light");
    const double H = h1 + h2, g = p.real("g");
    const double dx = L / static_cast<double>(p.integer("resolution"));
    auto multiple = [&](const char* key, double v) {
      if (std::abs(v / dx - std::round(v / dx)) > 1e-6)
        throw InputError(
            fmt::format("{}: expected a multiple of the particle spacing wavelength/resolution = "
                        "{:.6g}, got {:.6g}",
                        key, dx, v));
    };
    multiple("depth_heavy", h1);
    multiple("depth_light", h2);
    const LinearMode mode = mode_of(p);
    if (mode.a >= 0.5 * std::min(h1, h2))
      throw InputError(
          fmt::format("amplitude: expected less than half the thinner layer ({:.6g}), got {:.6g}",
                      0.5 * std::min(h1, h2), mode.a));

    BuiltScene built;
    Case<2>& c = built.initial;
    const CommonParameters common = CommonParameters::read(p);
    c.physics = common.physics(dx, 1.0);
    for (auto& phase : c.physics.phases) phase.kinematic_viscosity = p.real("viscosity");
    c.physics.gravity = Vec2{{0.0, -g}};
    c.boundaries = box_boundaries(0.0, L, 0.0, H, SideKind::Periodic, SideKind::Periodic,
                                  SideKind::FreeSlip, SideKind::FreeSlip);

    const Eos& heavy_eos = c.physics.phases[heavy].eos;
    const Eos& light_eos = c.physics.phases[light].eos;
    const HydrostaticColumn column({{h1, H, light_eos}, {0.0, h1, heavy_eos}}, g,
                                   p.real("background_pressure"));
    const double p_interface = column.pressure(h1);
    // Hydrostatic pressure of a phase, continued linearly past the rest interface.
    auto static_pressure = [&](double y, bool heavy_phase) {
      if (heavy_phase == (y < h1)) return column.pressure(y);
      const Eos& e = heavy_phase ? heavy_eos : light_eos;
      return p_interface - e.density(p_interface) * g * (y - h1);
    };
    fill_lattice(c.physics, 0.0, L, 0.0, H, dx, [&](double x0, double y0) {
      const bool is_heavy = y0 < h1;
      const Vec2 x = Vec2{{x0, y0}} + mode.displacement(x0, y0, is_heavy);
      const double pressure =
          static_pressure(x[1], is_heavy) + mode.dynamic_pressure(x[0], x[1], is_heavy);
      const Eos& e = is_heavy ? heavy_eos : light_eos;
      const double rho = e.density(pressure);
      Vec2 wrapped = x;
      wrapped[0] = std::fmod(x[0] + L, L);
      c.particles.add(wrapped, Vec2{}, rho, rho * dx * dx * mode.area_factor(x0, y0, is_heavy),
                      is_heavy ? heavy : light);
    });

    const double period = 2.0 * pi / mode.omega();
    built.time_unit = period;
    built.output = common.output;
    Box<2> domain;
    domain.lo = Vec2{{0.0, 0.0}};
    domain.hi = Vec2{{L, H}};
    // The periodic x axis is `resolution` particles long whatever the wavelength.
    built.extent_keys = {"resolution", "depth_heavy + depth_light"};
    validate_built(built);  // before the colour field's grid, which needs the same periodic extent
    built.probes = std::make_unique<InterfacialWaveProbes>(
        mode, ColourField(c.physics.kernel, c.physics.h, domain, true), dx, period);
    apply_wall_model(p, c);
    return built;
  }
};

}  // namespace

std::unique_ptr<Scene> make_interfacial_wave() {
  return std::make_unique<InterfacialWave>();
}

}  // namespace sph::scenes
