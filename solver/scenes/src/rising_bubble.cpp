// The seed paper's sample case (its Fig. 1): a circular bubble of light fluid Y
// under the interface that separates heavy fluid X (below) from Y (above), in a
// closed tank. Nondimensional: R = 1, g = 1, rho_X = 1; t_star = t sqrt(g/R).
// As in the paper the symmetry is enforced: by default only x >= 0 is computed,
// with a free-slip (mirror) wall on the axis x = 0.

#include <fmt/format.h>

#include <cmath>

#include "common.hpp"
#include "walls.hpp"
#include "sph/measures/interface_measures.hpp"
#include "sph/references/hydrostatic_column.hpp"
#include "sph/scene.hpp"

namespace sph::scenes {
using namespace sph::measures;
namespace {

struct Geometry {
  double R, x_min, x_max, height, bubble_y, interface_y, dx, h;
  bool symmetric;
};

// Vertical profile along the axis in bins of one dx: the highest heavy-majority
// bin is the top of the central hump; below it, the light-majority bins that
// hold bubble fluid give the bubble's top and bottom.
struct AxisProfile {
  double hump = NAN, bubble_top = NAN, bubble_bottom = NAN;
};

AxisProfile axis_profile(const Particles<2>& p, const std::vector<double>& from_bubble,
                         const Geometry& g) {
  const int bins = static_cast<int>(std::ceil(g.height / g.dx));
  std::vector<int> heavy_count(bins, 0), light_count(bins, 0), bubble_count(bins, 0);
  const double half_width = g.symmetric ? 2.0 * g.dx : g.dx;  // the strip |x| < half_width
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    if (std::abs(p.position[i][0]) >= half_width) continue;
    const int b = std::clamp(static_cast<int>(p.position[i][1] / g.dx), 0, bins - 1);
    if (p.phase[i] == heavy) ++heavy_count[b];
    else {
      ++light_count[b];
      bubble_count[b] += from_bubble[i] > 0.5;
    }
  }
  AxisProfile a;
  int top = -1;
  for (int b = bins - 1; b >= 0; --b)
    if (heavy_count[b] > light_count[b]) {
      top = b;
      break;
    }
  if (top < 0) return a;
  a.hump = (top + 1) * g.dx;
  for (int b = top; b >= 0; --b) {
    if (light_count[b] > heavy_count[b] && bubble_count[b] > 0) {
      if (std::isnan(a.bubble_top)) a.bubble_top = (b + 1) * g.dx;
      a.bubble_bottom = b * g.dx;
    } else if (!std::isnan(a.bubble_top)) {
      break;  // the first light run below the hump
    }
  }
  return a;
}

class BubbleProbes final : public SceneProbes {
 public:
  BubbleProbes(Geometry g, Boundaries<2> b) : g_(g), boundaries_(b) {}

  std::vector<std::string> names() const override {
    return {"y_centroid", "bubble_top", "bubble_bottom", "interface_on_axis", "roughness",
            "interface_gap", "stray_particles", "interface_particles"};
  }

  void sample(const Solver<2>& s, double, std::vector<double>& v) override {
    const auto& p = s.particles();
    const std::vector<double>& from_bubble = tag(s, "from_bubble");
    double sum_y = 0.0, sum_m = 0.0;
    for (std::size_t i = 0; i < p.fluid_count; ++i)
      if (from_bubble[i] > 0.5) {
        sum_y += p.mass[i] * p.position[i][1];
        sum_m += p.mass[i];
      }
    const double centroid = sum_y / sum_m;
    const AxisProfile axis = axis_profile(p, from_bubble, g_);
    const InterfaceMeasures m = measure_interface(p, boundaries_, g_.dx, s.physics().support(), 3.0 * g_.dx);
    v = {centroid, axis.bubble_top, axis.bubble_bottom, axis.hump, m.roughness, m.gap,
         static_cast<double>(m.stray_particles), static_cast<double>(m.interface_particles)};
    if (samples_ == 0) {
      centroid0_ = centroid;
      roughness0_ = m.roughness;
    }
    ++samples_;
    centroid_ = centroid;
    hump_ = axis.hump;
    if (std::isfinite(axis.hump)) hump_max_ = std::max(hump_max_, axis.hump);
    roughness_ = m.roughness;
    roughness_max_ = std::max(roughness_max_, m.roughness);
    roughness_sum_ += m.roughness;
    gap_sum_ += m.gap;
    stray_ = m.stray_particles;
    stray_max_ = std::max(stray_max_, m.stray_particles);
  }

  nlohmann::json metrics(const Solver<2>&) override {
    return {
        {"y_centroid_initial", centroid0_},
        {"y_centroid_final", centroid_},
        {"centroid_rise", centroid_ - centroid0_},
        {"interface_initial", g_.interface_y},
        {"interface_on_axis_final", hump_},
        {"interface_on_axis_max", hump_max_},
        {"roughness_initial", roughness0_},
        {"roughness_final", roughness_},
        {"roughness_max", roughness_max_},
        {"roughness_mean", samples_ ? roughness_sum_ / samples_ : NAN},
        {"interface_gap_mean", samples_ ? gap_sum_ / samples_ : NAN},  // time mean of the median
        {"stray_particles_final", stray_},
        {"stray_particles_max", stray_max_},
    };
  }

  void save(StateWriter& out) const override {
    out.value<std::uint64_t>(samples_);
    for (double x : {centroid0_, centroid_, hump_, hump_max_, roughness0_, roughness_,
                     roughness_max_, roughness_sum_, gap_sum_})
      out.value(x);
    out.value<std::uint64_t>(stray_);
    out.value<std::uint64_t>(stray_max_);
  }
  void restore(StateReader& in) override {
    samples_ = in.value<std::uint64_t>();
    for (double* x : {&centroid0_, &centroid_, &hump_, &hump_max_, &roughness0_, &roughness_,
                      &roughness_max_, &roughness_sum_, &gap_sum_})
      *x = in.value<double>();
    stray_ = in.value<std::uint64_t>();
    stray_max_ = in.value<std::uint64_t>();
  }

 private:
  static const std::vector<double>& tag(const Solver<2>& s, const std::string& name) {
    for (const auto& t : s.tags())
      if (t.name == name) return t.values;
    throw std::logic_error("missing tag " + name);
  }

  Geometry g_;
  Boundaries<2> boundaries_;
  std::size_t samples_ = 0;
  double centroid0_ = NAN, centroid_ = NAN, hump_ = NAN, hump_max_ = -INFINITY;
  double roughness0_ = NAN, roughness_ = NAN, roughness_max_ = 0.0, roughness_sum_ = 0.0;
  double gap_sum_ = 0.0;
  std::size_t stray_ = 0, stray_max_ = 0;
};

class RisingBubble final : public Scene {
 public:
  std::string name() const override { return "rising_bubble"; }
  std::string summary() const override {
    return "the seed paper's Fig. 1: a light bubble under the interface of two fluids in a closed tank";
  }
  std::string time_scale() const override { return "t_star = t sqrt(g/R)"; }

  ParameterSchema schema() const override {
    ParameterSchema s;
    // The paper states an inviscid flow, its eqs. 6, 8 or 10, 11 and XSPH (within a
    // phase for its own formulation); nothing else. Its XSPH epsilon is not stated:
    // 0.5 here (= 0.25 in Monaghan's 1989 notation, which has no factor 1/2).
    declare_numerics(
        s, {.t_end = 6.325,
            .diagnostics_interval = 0.02,
            .frame_interval = 0.6325,  // the paper's Fig. 4 times are its multiples
            .configurations = {
                {.name = "paper",
                 .description = "what the seed paper states: inviscid, XSPH (eps = 0.5, ours), no "
                                "artificial viscosity, no density re-initialisation",
                 .artificial_viscosity_alpha = 0.0,
                 .xsph_epsilon = 0.5,
                 .density_reinit_interval = 0},
                {.name = "stabilised",
                 .description = "the paper's XSPH plus artificial viscosity alpha = 0.02 and MLS density "
                                "re-initialisation every 20 steps within each phase (neither in the paper)",
                 .artificial_viscosity_alpha = 0.02,
                 .xsph_epsilon = 0.5,
                 .density_reinit_interval = 20,
                 .density_reinit_method = "mls"},
            }});
    s.integer("resolution", 20, "-", "particles per bubble radius (R/dx)").at_least(3);
    s.real("bubble_radius", 1.0, "length", "R, the length unit").above(0.0);
    s.real("tank_width", 6.0, "R", "tank width (full tank)").above(0.0);
    s.real("tank_height", 10.0, "R", "tank height").above(0.0);
    s.real("bubble_height", 2.0, "R", "height of the bubble centre above the bottom").above(0.0);
    s.real("interface_height", 5.0, "R", "height of the X/Y interface").above(0.0);
    s.boolean("symmetry", true, "compute x >= 0 only, the axis a free-slip symmetry plane (as the paper)");
    s.choice("bubble_initial_pressure", "column", {"column", "own_hydrostatic"},
             "the bubble's initial pressure (the paper does not state it): column = the undisturbed "
             "layered column's at the particle's height (the light fluid starts with an acceleration "
             "(1/density_ratio - 1) g); own_hydrostatic = the light fluid's own hydrostatic pressure "
             "about the bubble centre, equal to the column's there (the bubble starts at rest in "
             "balance, the pressure jumps by (rho_X - rho_Y) g (y - y_centre) across its interface)");
    s.real("g", 1.0, "acceleration", "gravity").above(0.0);
    s.real("reynolds", INFINITY, "-", "Re = sqrt(g (2R)^3) / nu_heavy; inf = inviscid (no laminar viscosity)")
        .above(0.0)
        .infinity_allowed();
    s.real("viscosity_ratio", 1.0, "-", "nu_light / nu_heavy (kinematic), when reynolds is finite").above(0.0);
    // The paper names the phases X (heavy) and Y (light); gamma_heavy 7, gamma_light 1.4 as air.
    declare_physics(s, {.density_ratio = 0.001,
                        .heavy_speed_rule = "sqrt(800 g R): about ten times the largest expected speed",
                        .heavy_speed = [](const ParameterSet& p) {
                          return std::sqrt(800.0 * p.real("g") * p.real("bubble_radius"));
                        }});
    declare_viscous_stress(s);
    declare_wall_model(s);
    return s;
  }

  BuiltScene build(const ParameterSet& p) const override {
    Geometry geo;
    geo.R = p.real("bubble_radius");
    const double W = p.real("tank_width") * geo.R;
    geo.height = p.real("tank_height") * geo.R;
    geo.bubble_y = p.real("bubble_height") * geo.R;
    geo.interface_y = p.real("interface_height") * geo.R;
    geo.symmetric = p.boolean("symmetry");
    geo.dx = geo.R / static_cast<double>(p.integer("resolution"));
    geo.x_min = geo.symmetric ? 0.0 : -0.5 * W;
    geo.x_max = 0.5 * W;
    const double g = p.real("g");

    auto multiple = [&](const char* key, double v) {
      if (std::abs(v / geo.dx - std::round(v / geo.dx)) > 1e-6)
        throw InputError(fmt::format("{}: expected a multiple of the particle spacing R/resolution = {:.6g}", key, geo.dx));
    };
    multiple("tank_width", geo.symmetric ? 0.5 * W : W);
    multiple("tank_height", geo.height);
    if (!(geo.interface_y < geo.height))
      throw InputError("interface_height: expected a value below tank_height");
    if (!(geo.bubble_y - geo.R > 0.0 && geo.bubble_y + geo.R < geo.interface_y))
      throw InputError("bubble_height: the bubble must lie between the bottom and the interface");
    if (!(geo.R < 0.5 * W)) throw InputError("tank_width: expected more than two bubble radii");

    BuiltScene built;
    Case<2>& c = built.initial;
    const CommonParameters common = CommonParameters::read(p);
    c.physics = common.physics(geo.dx, 1.0);
    geo.h = c.physics.h;
    c.physics.gravity = Vec2{{0.0, -g}};
    if (std::isfinite(p.real("reynolds"))) {
      const double nu = std::sqrt(g * std::pow(2.0 * geo.R, 3)) / p.real("reynolds");
      c.physics.phases[heavy].kinematic_viscosity = nu;
      c.physics.phases[light].kinematic_viscosity = nu * p.real("viscosity_ratio");
    }
    const SideKind wall = SideKind::FreeSlip;  // no penetration, as in the paper
    c.boundaries = box_boundaries(geo.x_min, geo.x_max, 0.0, geo.height, wall, wall, wall, wall);

    // The pressure of the undisturbed layered column, through each particle's own EOS.
    HydrostaticColumn column({{geo.interface_y, geo.height, c.physics.phases[light].eos},
                              {0.0, geo.interface_y, c.physics.phases[heavy].eos}},
                             g, common.background_pressure);
    const bool own_hydrostatic = p.string("bubble_initial_pressure") == "own_hydrostatic";
    const double p_centre = column.pressure(geo.bubble_y);
    const double rho_light = c.physics.phases[light].eos.rho0();
    ParticleTag y0{"y0", {}}, from_bubble{"from_bubble", {}};
    fill_lattice(c.physics, geo.x_min, geo.x_max, 0.0, geo.height, geo.dx, [&](double x, double y) {
      const bool in_bubble = x * x + (y - geo.bubble_y) * (y - geo.bubble_y) < geo.R * geo.R;
      const PhaseId ph = in_bubble || y > geo.interface_y ? light : heavy;
      const double pressure = in_bubble && own_hydrostatic ? p_centre + rho_light * g * (geo.bubble_y - y)
                                                           : column.pressure(y);
      const double rho = c.physics.phases[ph].eos.density(pressure);
      c.particles.add(Vec2{{x, y}}, Vec2{}, rho, rho * geo.dx * geo.dx, ph);
      y0.values.push_back(y);
      from_bubble.values.push_back(in_bubble ? 1.0 : 0.0);
    });
    c.tags = {std::move(y0), std::move(from_bubble)};

    built.time_unit = std::sqrt(geo.R / g);
    built.output = common.output;
    built.probes = std::make_unique<BubbleProbes>(geo, c.boundaries);
    built.extent_keys = {"tank_width", "tank_height"};
    // The axis of a half bubble is a symmetry plane: it stays a mirror wall.
    apply_wall_model(p, c, {{{geo.symmetric, false}, {false, false}}});
    return built;
  }
};

}  // namespace

std::unique_ptr<Scene> make_rising_bubble() { return std::make_unique<RisingBubble>(); }

}  // namespace sph::scenes
