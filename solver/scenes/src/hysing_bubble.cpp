// The rising-bubble benchmark of Hysing et al. 2009 (Int. J. Numer. Meth.
// Fluids 60:1259), test cases 1 and 2: a bubble of radius 0.25 centred at
// (0.5, 0.5) in the box [0,1]x[0,2], no-slip top and bottom, free-slip sides,
// both fluids at rest at t = 0. Units are the benchmark's (SI), and t_star = t.
//   case 1: rho 1000/100, mu 10/1,   g 0.98, sigma 24.5  (Re 35, Eo 10)
//   case 2: rho 1000/1,   mu 10/0.1, g 0.98, sigma 1.96  (Re 35, Eo 125)
// The benchmark is incompressible; here both fluids are weakly compressible,
// with sound speeds chosen for ~1% density variation (see sound_speed_heavy).
// Surface tension: `surface_tension_model` (CSF by default), see surface_tension.hpp.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common.hpp"
#include "walls.hpp"
#include "sph/measures/phase_contour.hpp"
#include "sph/references/hydrostatic_column.hpp"
#include "sph/references/hysing2009.hpp"
#include "sph/scene.hpp"

namespace sph::scenes {
using namespace sph::measures;
namespace {

constexpr double radius = 0.25, centre_x = 0.5, centre_y = 0.5, width = 1.0, height = 2.0;

struct TestCase {
  double density_ratio, viscosity_light, surface_tension;
};
constexpr TestCase test_cases[2] = {{0.1, 1.0, 24.5}, {0.001, 0.1, 1.96}};
constexpr double density_heavy = 1000.0, viscosity_heavy = 10.0, gravity = 0.98;

const TestCase& chosen(const ParameterSet& p) { return test_cases[p.integer("test_case") - 1]; }

// The bubble is the lattice disc r < r_b whose area (particles x dx^2) is closest
// to pi R^2: r_b = R misses it by 1% at R/dx = 16 (3.5% at 8, where no disc does better).
double bubble_selection_radius(const PhysicsConfig<2>& physics, double dx) {
  std::vector<double> d;
  fill_lattice(physics, 0.0, width, 0.0, height, dx, [&](double x, double y) {
    const double r = std::hypot(x - centre_x, y - centre_y);
    if (r < radius + 2.0 * dx) d.push_back(r);
  });
  std::sort(d.begin(), d.end());
  const double target = M_PI * radius * radius / (dx * dx);
  double best = radius, best_miss = INFINITY;
  for (std::size_t k = 0; k + 1 < d.size(); ++k) {
    if (d[k + 1] - d[k] < 1e-9 * dx) continue;  // within a ring of equal distance
    const double miss = std::abs(static_cast<double>(k + 1) - target);
    if (miss < best_miss) {
      best_miss = miss;
      best = 0.5 * (d[k] + d[k + 1]);
    }
  }
  return best;
}

class HysingProbes final : public SceneProbes {
 public:
  HysingProbes(double dx, int test_case, bool benchmark_parameters)
      : dx_(dx), test_case_(test_case), benchmark_(benchmark_parameters) {}

  std::vector<std::string> names() const override {
    return {"y_centroid", "rise_velocity", "circularity", "bubble_area", "bubble_perimeter"};
  }

  void sample(const Solver<2>& s, double t_star, std::vector<double>& v) override {
    const auto& p = s.particles();
    // Volume-weighted means over the bubble fluid, as the benchmark's integrals over it.
    double volume = 0.0, sum_y = 0.0, sum_v = 0.0;
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      if (p.phase[i] != light) continue;
      const double V = p.mass[i] / p.density[i];
      volume += V;
      sum_y += V * p.position[i][1];
      sum_v += V * p.velocity[i][1];
    }
    const double y = sum_y / volume, u = sum_v / volume;
    // Colour smoothed over 2 dx: circularity of a lattice disc within 0.6% of 1 (test_phase_contour.cpp).
    const PhaseShape shape = phase_shape(p, light, KernelKind::WendlandC2, 2.0 * dx_, 0.5 * dx_);
    const double c = shape.circularity();
    v = {y, u, c, shape.area, shape.perimeter};
    if (std::isnan(area0_)) area0_ = shape.area;
    area_ = shape.area;
    if (u > u_max_) {
      u_max_ = u;
      t_u_max_ = t_star;
    }
    if (c < c_min_) {
      c_min_ = c;
      t_c_min_ = t_star;
    }
    // The centroid at t = 3, interpolated between the rows around it.
    if (t_star >= 3.0 && std::isnan(y_t3_))
      y_t3_ = t_star == 3.0 || std::isnan(t_prev_) ? y
                                                   : y_prev_ + (y - y_prev_) * (3.0 - t_prev_) / (t_star - t_prev_);
    t_prev_ = t_star;
    y_prev_ = y;
  }

  nlohmann::json metrics(const Solver<2>&) override {
    const references::HysingFigures& r = references::hysing2009_moonmd[test_case_ - 1];
    auto error = [](double value, double reference) { return (value - reference) / reference; };
    return {
        {"benchmark_parameters", benchmark_},
        {"rise_velocity_max", u_max_},
        {"t_rise_velocity_max", t_u_max_},
        {"circularity_min", c_min_},
        {"t_circularity_min", t_c_min_},
        {"y_centroid_t3", y_t3_},
        {"bubble_area_change", area_ / area0_ - 1.0},
        {"reference_group", "MooNMD"},
        {"reference_rise_velocity_max", r.rise_velocity_max},
        {"reference_t_rise_velocity_max", r.t_rise_velocity_max},
        {"reference_circularity_min", r.circularity_min},
        {"reference_t_circularity_min", r.t_circularity_min},
        {"reference_y_centroid_t3", r.y_centroid_t3},
        {"rise_velocity_max_relative_error", error(u_max_, r.rise_velocity_max)},
        {"t_rise_velocity_max_relative_error", error(t_u_max_, r.t_rise_velocity_max)},
        {"circularity_min_relative_error", error(c_min_, r.circularity_min)},
        {"t_circularity_min_relative_error", error(t_c_min_, r.t_circularity_min)},
        {"y_centroid_t3_relative_error", error(y_t3_, r.y_centroid_t3)},
    };
  }

  void save(StateWriter& out) const override {
    for (double x : {area0_, area_, u_max_, t_u_max_, c_min_, t_c_min_, y_t3_, t_prev_, y_prev_})
      out.value(x);
  }
  void restore(StateReader& in) override {
    for (double* x :
         {&area0_, &area_, &u_max_, &t_u_max_, &c_min_, &t_c_min_, &y_t3_, &t_prev_, &y_prev_})
      *x = in.value<double>();
  }

 private:
  double dx_;
  int test_case_;
  bool benchmark_;
  double area0_ = NAN, area_ = NAN;
  double u_max_ = -INFINITY, t_u_max_ = NAN, c_min_ = INFINITY, t_c_min_ = NAN;
  double y_t3_ = NAN, t_prev_ = NAN, y_prev_ = NAN;
};

class HysingBubble final : public Scene {
 public:
  std::string name() const override { return "hysing_bubble"; }
  std::string summary() const override {
    return "the rising-bubble benchmark of Hysing et al. 2009, test cases 1 and 2 (with reference figures)";
  }
  std::string time_scale() const override { return "t_star = t (the benchmark's units, s)"; }

  ParameterSchema schema() const override {
    ParameterSchema s;
    declare_numerics(s, {.t_end = 3.0,
                         .diagnostics_interval = 0.01,
                         .frame_interval = 0.5,
                         .artificial_viscosity_alpha = 0.0,  // the laminar viscosity is physical here
                         .xsph_epsilon = 0.0,
                         .density_reinit_interval = 20});
    s.integer("test_case", 1, "-",
              "Hysing et al. 2009 test case: 1 (density ratio 10, Re 35, Eo 10) or 2 (ratio 1000, Re 35, Eo 125)")
        .at_least(1)
        .at_most(2);
    s.integer("resolution", 16, "-", "particles per bubble radius (R/dx, R = 0.25)").at_least(4);
    s.real("density_heavy", density_heavy, "kg/m^3", "rho_1, the surrounding fluid").above(0.0);
    s.real("viscosity_heavy", viscosity_heavy, "Pa s", "mu_1, dynamic viscosity of the surrounding fluid")
        .above(0.0);
    s.real("viscosity_light", 0.0, "Pa s", "mu_2, dynamic viscosity of the bubble")
        .above(0.0)
        .derived("1 (case 1), 0.1 (case 2)",
                 [](const ParameterSet& p) { return chosen(p).viscosity_light; });
    s.real("g", gravity, "m/s^2", "gravity").above(0.0);
    // The flow is slow (|u| < 0.3) but the column is deep: its hydrostatic
    // compression g H / c^2 must stay ~1%, which needs c = 10 sqrt(g H) = 14,
    // some 50 times the largest speed (10 times would compress the bottom by 30%).
    declare_physics(s,
                    {.density_ratio_rule = "rho_2/rho_1: 0.1 (case 1), 0.001 (case 2)",
                     .density_ratio_of = [](const ParameterSet& p) { return chosen(p).density_ratio; },
                     .heavy_speed_rule = "10 sqrt(g H), H = 2: hydrostatic compression g H/c^2 = 1%",
                     .heavy_speed = [](const ParameterSet& p) { return 10.0 * std::sqrt(p.real("g") * height); }},
                    SurfaceTensionDeclaration{"24.5 (case 1), 1.96 (case 2)",
                                              [](const ParameterSet& p) { return chosen(p).surface_tension; }});
    declare_wall_model(s);
    // The benchmark's fluids are Newtonian: the full stress is the model (viscosity.md measures
    // what the laplacian form misses).
    declare_viscous_stress(s).default_value = std::string("full");
    return s;
  }

  BuiltScene build(const ParameterSet& p) const override {
    const int test_case = static_cast<int>(p.integer("test_case"));
    const double dx = radius / static_cast<double>(p.integer("resolution"));
    const double g = p.real("g");
    const double rho_heavy = p.real("density_heavy");
    const TestCase& tc = chosen(p);
    const bool benchmark = rho_heavy == density_heavy && g == gravity &&
                           p.real("viscosity_heavy") == viscosity_heavy &&
                           p.real("viscosity_light") == tc.viscosity_light &&
                           p.real("density_ratio") == tc.density_ratio &&
                           p.real("surface_tension") == tc.surface_tension;

    BuiltScene built;
    Case<2>& c = built.initial;
    const CommonParameters common = CommonParameters::read(p);
    c.physics = common.physics(dx, rho_heavy);
    c.physics.gravity = Vec2{{0.0, -g}};
    c.physics.phases[heavy].kinematic_viscosity = p.real("viscosity_heavy") / c.physics.phases[heavy].eos.rho0();
    c.physics.phases[light].kinematic_viscosity = p.real("viscosity_light") / c.physics.phases[light].eos.rho0();
    c.boundaries = box_boundaries(0.0, width, 0.0, height, SideKind::FreeSlip, SideKind::FreeSlip,
                                  SideKind::NoSlip, SideKind::NoSlip);

    // At rest: the heavy column's hydrostatic pressure outside; inside, the bubble's
    // own (light) hydrostatic pressure plus the Laplace jump sigma/R about its
    // centre, which the incompressible benchmark has at t = 0. The heavy column's
    // gradient inside the bubble would accelerate the light fluid by
    // (rho_1/rho_2) g at once, an acoustic transient (1000 g in case 2).
    HydrostaticColumn column({{0.0, height, c.physics.phases[heavy].eos}}, g, common.background_pressure);
    const double p_bubble_centre = column.pressure(centre_y) + c.physics.surface_tension / radius;
    const double rho_light = c.physics.phases[light].eos.rho0();
    const double r_bubble = bubble_selection_radius(c.physics, dx);
    fill_lattice(c.physics, 0.0, width, 0.0, height, dx, [&](double x, double y) {
      const bool in_bubble = std::hypot(x - centre_x, y - centre_y) < r_bubble;
      const PhaseId ph = in_bubble ? light : heavy;
      const double pressure = in_bubble ? p_bubble_centre + rho_light * g * (centre_y - y) : column.pressure(y);
      const double rho = c.physics.phases[ph].eos.density(pressure);
      c.particles.add(Vec2{{x, y}}, Vec2{}, rho, rho * dx * dx, ph);
    });

    built.time_unit = 1.0;
    built.output = common.output;
    built.probes = std::make_unique<HysingProbes>(dx, test_case, benchmark);
    built.extent_keys = {"resolution", "resolution"};  // the benchmark's box, dx = R / resolution
    apply_wall_model(p, c);
    return built;
  }
};

}  // namespace

std::unique_ptr<Scene> make_hysing_bubble() { return std::make_unique<HysingBubble>(); }

}  // namespace sph::scenes
