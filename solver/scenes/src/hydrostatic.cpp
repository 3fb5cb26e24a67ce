// Two layers at rest in a closed box under gravity: heavy below, light above.
// The initial density follows the exact hydrostatic pressure through each
// phase's EOS, so the column starts in balance; the run measures how well each
// formulation keeps it.

#include <fmt/format.h>

#include <cmath>

#include "common.hpp"
#include "walls.hpp"
#include "sph/references/hydrostatic_column.hpp"
#include "sph/scene.hpp"

namespace sph::scenes {
namespace {

double total_height(const ParameterSet& p) { return p.real("depth_heavy") + p.real("depth_light"); }

// Mean height of the interface: in columns two particles wide, the midpoint
// between the highest heavy and the lowest light particle.
double interface_height(const Particles<2>& p, double width, double dx) {
  const int bins = std::max(1, static_cast<int>(std::lround(width / (2.0 * dx))));
  std::vector<double> top_heavy(bins, -INFINITY), bottom_light(bins, INFINITY);
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    const int b = std::clamp(static_cast<int>(p.position[i][0] / width * bins), 0, bins - 1);
    const double y = p.position[i][1];
    if (p.phase[i] == heavy) top_heavy[b] = std::max(top_heavy[b], y);
    else bottom_light[b] = std::min(bottom_light[b], y);
  }
  double sum = 0.0;
  int used = 0;
  for (int b = 0; b < bins; ++b)
    if (std::isfinite(top_heavy[b]) && std::isfinite(bottom_light[b])) {
      sum += 0.5 * (top_heavy[b] + bottom_light[b]);
      ++used;
    }
  return used ? sum / used : NAN;
}

class HydrostaticProbes final : public SceneProbes {
 public:
  HydrostaticProbes(HydrostaticColumn column, double width, double height, double dx, double g,
                    double rho_heavy)
      : column_(std::move(column)), width_(width), height_(height), dx_(dx), g_(g),
        pressure_scale_(rho_heavy * g * height) {}

  std::vector<std::string> names() const override {
    return {"interface_height", "pressure_error_l2", "pressure_error_max"};
  }
  void sample(const Solver<2>& s, double, std::vector<double>& v) override {
    const double h = interface_height(s.particles(), width_, dx_);
    if (!initial_interface_) initial_interface_ = h;
    const auto [l2, max] = pressure_errors(s.particles());
    v = {h, l2, max};
  }
  nlohmann::json metrics(const Solver<2>& s) override {
    const auto& p = s.particles();
    const auto [l2, max] = pressure_errors(p);
    double max_speed2 = 0.0;
    for (std::size_t i = 0; i < p.fluid_count; ++i) max_speed2 = std::max(max_speed2, norm2(p.velocity[i]));
    const double h = interface_height(p, width_, dx_);
    return {
        {"pressure_error_l2", l2},
        {"pressure_error_max", max},
        {"max_speed", std::sqrt(max_speed2) / std::sqrt(g_ * height_)},
        {"interface_drift", (h - initial_interface_.value_or(h)) / height_},
    };
  }
  void save(StateWriter& out) const override {
    out.value<std::uint8_t>(initial_interface_.has_value());
    out.value(initial_interface_.value_or(0.0));
  }
  void restore(StateReader& in) override {
    const bool has = in.value<std::uint8_t>() != 0;
    const double h = in.value<double>();
    if (has)
      initial_interface_ = h;
    else
      initial_interface_.reset();
  }

 private:
  // Against the exact profile at each particle's height, relative to rho_heavy g H.
  std::pair<double, double> pressure_errors(const Particles<2>& p) const {
    double sum2 = 0.0, max = 0.0;
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      const double e = std::abs(p.pressure[i] - column_.pressure(p.position[i][1]));
      sum2 += e * e;
      max = std::max(max, e);
    }
    return {std::sqrt(sum2 / p.fluid_count) / pressure_scale_, max / pressure_scale_};
  }

  HydrostaticColumn column_;
  double width_, height_, dx_, g_, pressure_scale_;
  std::optional<double> initial_interface_;
};

class Hydrostatic final : public Scene {
 public:
  std::string name() const override { return "hydrostatic"; }
  std::string summary() const override {
    return "two fluid layers at rest under gravity in a closed box (heavy below)";
  }
  std::string time_scale() const override { return "t_star = t sqrt(g/H), H = depth_heavy + depth_light"; }

  ParameterSchema schema() const override {
    ParameterSchema s;
    declare_numerics(s, {.t_end = 20.0, .diagnostics_interval = 0.1, .frame_interval = 2.0});
    s.integer("resolution", 40, "-", "particles over the total height H (H/dx)").at_least(4);
    s.real("width", 1.0, "length", "box width (a multiple of dx)").above(0.0);
    s.real("depth_heavy", 0.5, "length", "heavy layer depth (a multiple of dx)").above(0.0);
    s.real("depth_light", 0.5, "length", "light layer depth (a multiple of dx)").above(0.0);
    s.real("g", 1.0, "acceleration", "gravity").above(0.0);
    s.choice("walls", "free_slip", {"free_slip", "no_slip"}, "kind of the four walls");
    declare_physics(s, {.density_ratio = 0.5,
                        .heavy_speed_rule = "10 sqrt(g H): density varies by about 1%",
                        .heavy_speed = [](const ParameterSet& p) { return 10.0 * std::sqrt(p.real("g") * total_height(p)); }});
    declare_wall_model(s);
    return s;
  }

  BuiltScene build(const ParameterSet& p) const override {
    const double H = total_height(p), W = p.real("width"), g = p.real("g");
    const double dx = H / static_cast<double>(p.integer("resolution"));
    auto multiple = [&](const char* key, double v) {
      if (std::abs(v / dx - std::round(v / dx)) > 1e-6)
        throw InputError(fmt::format("{}: expected a multiple of the particle spacing H/resolution = {:.6g}, got {:.6g}", key, dx, v));
    };
    multiple("width", W);
    multiple("depth_heavy", p.real("depth_heavy"));

    BuiltScene built;
    Case<2>& c = built.initial;
    const CommonParameters common = CommonParameters::read(p);
    const double rho_heavy = 1.0;
    c.physics = common.physics(dx, rho_heavy);
    c.physics.gravity = Vec2{{0.0, -g}};
    const SideKind wall = side_kind(p.string("walls"));
    c.boundaries = box_boundaries(0.0, W, 0.0, H, wall, wall, wall, wall);

    const double y_interface = p.real("depth_heavy");
    HydrostaticColumn column({{y_interface, H, c.physics.phases[light].eos},
                              {0.0, y_interface, c.physics.phases[heavy].eos}},
                             g, common.background_pressure);
    fill_lattice(c.physics, 0.0, W, 0.0, H, dx, [&](double x, double y) {
      const PhaseId ph = y < y_interface ? heavy : light;
      const double rho = column.density(y);
      c.particles.add(Vec2{{x, y}}, Vec2{}, rho, rho * dx * dx, ph);
    });

    built.time_unit = std::sqrt(H / g);
    built.output = common.output;
    built.probes = std::make_unique<HydrostaticProbes>(column, W, H, dx, g, rho_heavy);
    built.extent_keys = {"width", "depth_heavy + depth_light"};
    apply_wall_model(p, c);
    return built;
  }
};

}  // namespace

std::unique_ptr<Scene> make_hydrostatic() { return std::make_unique<Hydrostatic>(); }

}  // namespace sph::scenes
