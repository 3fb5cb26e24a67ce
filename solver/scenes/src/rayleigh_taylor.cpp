// The Rayleigh-Taylor benchmark of SPH (Cummins & Rudman 1999; Colagrossi &
// Landrini 2003; Grenier et al. 2009): in [0, 1] x [0, 2], heavy fluid
// (density 1.8) above the interface y = 1 - a sin(2 pi x / wavelength), light
// fluid (density 1.8 density_ratio, 1 by default) below, g = 1, walls at top
// and bottom (no slip), side walls no slip, free slip or periodic.
//
// Viscosity: the same kinematic viscosity in both phases, nu = sqrt(g L^3) / Re
// with L = 1 the box width (so mu_k = rho_k nu); some papers define Re with
// twice this nu.
//
// Initial state: particles on the lattice take the phase of their side of the
// displaced interface; the pressure is the hydrostatic pressure of the
// undisplaced column (heavy above y = 1), evaluated at the particle's height,
// and the density follows from the particle's own EOS. That pressure is
// continuous and level everywhere; what is out of balance is exactly the
// buoyancy (rho_column - rho_phase) g of the fluid between the flat and the
// displaced interface, the force that drives the instability.

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include <optional>

#include "common.hpp"
#include "sph/energy.hpp"
#include "sph/measures/colour_field.hpp"
#include "walls.hpp"
#include "sph/references/hydrostatic_column.hpp"
#include "sph/scene.hpp"

namespace sph::scenes {
using namespace sph::measures;
namespace {

constexpr double width = 1.0, height = 2.0, g = 1.0, rho_heavy = 1.8;

class RayleighTaylorProbes final : public SceneProbes {
 public:
  explicit RayleighTaylorProbes(ColourField colour) : colour_(std::move(colour)) {}

  std::vector<std::string> names() const override {
    // The energies are diagnostics.csv's own columns (kinetic, potential, elastic, total).
    return {"y_bubble", "x_bubble", "y_spike", "x_spike", "mixed_fraction"};
  }

  void sample(const Solver<2>& s, double t_star, std::vector<double>& v) override {
    const auto& p = s.particles();
    const Tips tip = tips(p);
    const double bubble = tip.bubble, spike = tip.spike;
    colour_.bind(p);
    if (!initial_) initial_ = energy_budget(p, s.physics());
    v = {bubble, tip.x_bubble, spike, tip.x_spike, colour_.mixed_fraction()};
    // Finger positions at whole t_star, interpolated between rows.
    const double whole = std::floor(t_star + 1e-9);
    if (last_t_ < 0.0)
      at_whole_.push_back({t_star, bubble, spike});
    else if (std::floor(last_t_ + 1e-9) < whole) {
      const double w = (whole - last_t_) / (t_star - last_t_);
      at_whole_.push_back({whole, last_bubble_ + w * (bubble - last_bubble_),
                           last_spike_ + w * (spike - last_spike_)});
    }
    last_t_ = t_star;
    last_bubble_ = bubble;
    last_spike_ = spike;
    max_kinetic_ = std::max(max_kinetic_, kinetic_energy(p));
  }

  nlohmann::json metrics(const Solver<2>& s) override {
    const auto& p = s.particles();
    const Tips tip = tips(p);
    colour_.bind(p);
    const EnergyBudget now = energy_budget(p, s.physics());
    const EnergyBudget& start = initial_ ? *initial_ : now;
    const double kinetic = now.kinetic_total() - start.kinetic_total();
    const double potential = now.potential - start.potential;
    const double elastic = now.elastic_total() - start.elastic_total();
    nlohmann::json m = {
        {"y_bubble", tip.bubble},
        {"x_bubble", tip.x_bubble},
        {"y_spike", tip.spike},
        {"x_spike", tip.x_spike},
        {"kinetic_energy", kinetic},
        {"potential_energy", potential},  // change since t = 0
        {"elastic_energy_change", elastic},
        {"max_kinetic_energy", std::max(max_kinetic_, now.kinetic_total())},
        // Kinetic + potential + elastic change: the energy dissipated (physical and artificial
        // viscosity, XSPH, the time error) is minus this. The elastic (compression) energy
        // stores part of the released potential energy; leaving it out would count it as dissipated.
        {"energy_change", kinetic + potential + elastic},
        {"energy_change_relative", (kinetic + potential + elastic) / std::abs(potential)},
        {"mixed_fraction", colour_.mixed_fraction()},
    };
    for (const auto& [t, b, sp] : at_whole_) {
      m[fmt::format("y_bubble_t{:g}", t)] = b;
      m[fmt::format("y_spike_t{:g}", t)] = sp;
    }
    return m;
  }

  void save(StateWriter& out) const override {
    for (double x : {last_t_, last_bubble_, last_spike_, max_kinetic_}) out.value(x);
    out.values(at_whole_);
    // The energy budget at t = 0, which the energy metrics are changes from.
    out.value<std::uint8_t>(initial_.has_value());
    if (initial_) {
      out.values(initial_->kinetic);
      out.values(initial_->elastic);
      out.value(initial_->potential);
    }
  }
  void restore(StateReader& in) override {
    for (double* x : {&last_t_, &last_bubble_, &last_spike_, &max_kinetic_})
      *x = in.value<double>();
    in.values(at_whole_);
    initial_.reset();
    if (in.value<std::uint8_t>() != 0) {
      EnergyBudget e;
      in.values(e.kinetic);
      in.values(e.elastic);
      e.potential = in.value<double>();
      initial_ = std::move(e);
    }
  }

 private:
  // The highest light particle (tip of the rising finger) and the lowest heavy one
  // (tip of the falling finger), with their x.
  struct Tips {
    double bubble = -INFINITY, x_bubble = NAN, spike = INFINITY, x_spike = NAN;
  };
  static Tips tips(const Particles<2>& p) {
    Tips t;
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      const double y = p.position[i][1];
      if (p.phase[i] == light && y > t.bubble) {
        t.bubble = y;
        t.x_bubble = p.position[i][0];
      } else if (p.phase[i] == heavy && y < t.spike) {
        t.spike = y;
        t.x_spike = p.position[i][0];
      }
    }
    return t;
  }
  static double kinetic_energy(const Particles<2>& p) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.fluid_count; ++i) e += 0.5 * p.mass[i] * norm2(p.velocity[i]);
    return e;
  }

  struct TipsAt {
    double t, bubble, spike;
  };
  ColourField colour_;
  std::optional<EnergyBudget> initial_;  // at the first sample (t = 0)
  double last_t_ = -1.0, last_bubble_ = 0.0, last_spike_ = 0.0, max_kinetic_ = 0.0;
  std::vector<TipsAt> at_whole_;
};

class RayleighTaylor final : public Scene {
 public:
  std::string name() const override { return "rayleigh_taylor"; }
  std::string summary() const override {
    return "Rayleigh-Taylor instability, heavy (1.8) over light (1) in [0,1]x[0,2], Re = 420 "
           "(the SPH benchmark)";
  }
  std::string time_scale() const override { return "t_star = t sqrt(g/L), L = 1 (the box width)"; }

  ParameterSchema schema() const override {
    ParameterSchema s;
    declare_numerics(s, {.t_end = 5.0,
                         .diagnostics_interval = 0.02,
                         .frame_interval = 1.0,
                         .h_over_dx = 2.0,
                         .artificial_viscosity_alpha = 0.0});
    s.integer("resolution", 50, "-", "particles per unit length (1/dx): 1 x 2 box").at_least(10);
    s.real("amplitude", 0.15, "length", "interface y = 1 - amplitude sin(2 pi x / wavelength)")
        .above(0.0)
        .below(1.0);
    s.real("wavelength", 1.0, "length",
           "wavelength of the initial perturbation (1/wavelength an integer with periodic sides)")
        .above(0.0);
    s.real("reynolds", 420.0, "-",
           "Re = sqrt(g L^3)/nu with L = 1, the same nu in both phases; inf = inviscid (then "
           "only artificial viscosity, if alpha > 0)")
        .above(0.0)
        .infinity_allowed();
    s.choice("side_walls", "no_slip", {"no_slip", "free_slip", "periodic"},
             "the walls at x = 0 and x = 1 (top and bottom are no-slip walls)");
    declare_physics(s, {.density_ratio = 1.0 / 1.8,
                        .heavy_speed_rule = "10 sqrt(g H), H = 2: hydrostatic density variation ~1%, 10x "
                                            "the free-fall speed sqrt(2 A g H) ~ 1 of the fingers",
                        .heavy_speed = [](const ParameterSet&) { return 10.0 * std::sqrt(g * height); },
                        .gamma_light = 7.0});
    // The wall's own velocity in the divergence: with the reflected one, the shear along the
    // side walls drives particles through them (docs/verification/rayleigh_taylor.md).
    declare_viscous_stress(s);
    declare_wall_model(s, "mirror", "wall");
    return s;
  }

  BuiltScene build(const ParameterSet& p) const override {
    const double dx = 1.0 / static_cast<double>(p.integer("resolution"));
    const double a = p.real("amplitude"), lambda = p.real("wavelength");
    const SideKind sides = side_kind(p.string("side_walls"));
    if (sides == SideKind::Periodic && std::abs(width / lambda - std::round(width / lambda)) > 1e-9)
      throw InputError(fmt::format(
          "wavelength: expected 1/integer with periodic side walls, got {:.6g}", lambda));

    BuiltScene built;
    Case<2>& c = built.initial;
    const CommonParameters common = CommonParameters::read(p);
    c.physics = common.physics(dx, rho_heavy);
    const double re = p.real("reynolds");
    const double nu = std::isinf(re) ? 0.0 : std::sqrt(g * width * width * width) / re;
    for (auto& phase : c.physics.phases) phase.kinematic_viscosity = nu;
    c.physics.gravity = Vec2{{0.0, -g}};
    c.boundaries =
        box_boundaries(0.0, width, 0.0, height, sides, sides, SideKind::NoSlip, SideKind::NoSlip);

    const Eos& heavy_eos = c.physics.phases[heavy].eos;
    const Eos& light_eos = c.physics.phases[light].eos;
    const HydrostaticColumn column({{1.0, height, heavy_eos}, {0.0, 1.0, light_eos}}, g,
                                   common.background_pressure);
    fill_lattice(c.physics, 0.0, width, 0.0, height, dx, [&](double x, double y) {
      const double interface = 1.0 - a * std::sin(2.0 * std::numbers::pi * x / lambda);
      const PhaseId ph = y > interface ? heavy : light;
      const double rho = (ph == heavy ? heavy_eos : light_eos).density(column.pressure(y));
      c.particles.add(Vec2{{x, y}}, Vec2{}, rho, rho * dx * dx, ph);
    });

    built.time_unit = std::sqrt(width / g);
    built.output = common.output;
    Box<2> domain;
    domain.lo = Vec2{{0.0, 0.0}};
    domain.hi = Vec2{{width, height}};
    built.extent_keys = {"resolution", "resolution"};  // a fixed box of 1/dx = resolution
    validate_built(built);  // before the colour field's grid, which needs the same periodic extent
    built.probes = std::make_unique<RayleighTaylorProbes>(
        ColourField(c.physics.kernel, c.physics.h, domain, sides == SideKind::Periodic));
    apply_wall_model(p, c);
    return built;
  }
};

}  // namespace

std::unique_ptr<Scene> make_rayleigh_taylor() {
  return std::make_unique<RayleighTaylor>();
}

}  // namespace sph::scenes
