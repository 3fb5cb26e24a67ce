// The dam break of Colagrossi & Landrini 2003 (Greco's set-up; the tank of
// Buchner 2002 and Lobovsky et al. 2014): a water column H high and 2H wide at
// the left of a closed tank 5.366H long and 2H high, air above and around it at
// density ratio 0.001 (`light_phase = air`), or nothing (`light_phase = none`,
// a free surface). Lengths in H, t_star = t sqrt(g/H); H = g = rho_water = 1, so
// pressures are in rho g H. The tank, the column width and its height are
// rounded to whole particle spacings (dx = H / resolution), as the lattice needs.
//
// Probes (diagnostics.csv):
//   front          the leading edge on the floor: the largest x of the water
//                  particles below 0.1 H
//   column_height  the water height at the left wall: the largest y of the water
//                  particles within 0.1 H of it
//   p_<sensor>     the pressure on the right wall, averaged over the sensor's face
//                  (a segment of the wall `sensor_diameter` long centred at its
//                  height) of the kernel (Shepard) interpolation of the fluid
//                  pressure, sum_j p_j W V_j / sum_j W V_j, water and air
//   force_right    the horizontal force on the right wall, the integral of the
//                  same interpolation over the wall's height (per unit width)
// Sensor heights: Lobovsky et al.'s (H = 300 mm) at 3, 15, 30 and 80 mm, i.e.
// 0.01, 0.05, 0.1 and 0.2667 H; Buchner's P1 at 0.2 H (where the codes that
// reproduce his case put it). Scaled by the column height, which is the length
// the data are normalised by.

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common.hpp"
#include "sph/kernel.hpp"
#include "sph/scene.hpp"
#include "walls.hpp"

namespace sph::scenes {
namespace {

constexpr PhaseId water = 0, air = 1;

struct Sensor {
  const char* name;
  double height;  // in H
};
constexpr Sensor sensors[] = {{"p_lobovsky_1", 3.0 / 300.0},
                              {"p_lobovsky_2", 15.0 / 300.0},
                              {"p_lobovsky_3", 30.0 / 300.0},
                              {"p_lobovsky_4", 80.0 / 300.0},
                              {"p_buchner_1", 0.2}};
constexpr int sensor_count = sizeof(sensors) / sizeof(sensors[0]);

struct Tank {
  double dx, length, height, column_width;
  bool air;
};

// Shepard interpolation of the fluid pressure at points, from a bucket grid of
// the fluid particles (built once per sample).
class PressureSampler {
 public:
  PressureSampler(KernelKind kernel, double h) : kernel_(kernel), h_(h) {}

  void bind(const Particles<2>& p) {
    p_ = &p;
    cell_ = support_factor(kernel_) * h_;
    lo_ = Vec2{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}};
    Vec2 hi{{-lo_[0], -lo_[1]}};
    for (std::size_t i = 0; i < p.fluid_count; ++i)
      for (int a = 0; a < 2; ++a) {
        lo_[a] = std::min(lo_[a], p.position[i][a]);
        hi[a] = std::max(hi[a], p.position[i][a]);
      }
    for (int a = 0; a < 2; ++a) n_[a] = std::max(1, static_cast<int>((hi[a] - lo_[a]) / cell_) + 1);
    start_.assign(static_cast<std::size_t>(n_[0]) * n_[1] + 1, 0);
    index_.resize(p.fluid_count);
    for (std::size_t i = 0; i < p.fluid_count; ++i) ++start_[cell_of(p.position[i]) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    std::vector<std::uint32_t> cursor(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < p.fluid_count; ++i)
      index_[cursor[cell_of(p.position[i])]++] = static_cast<std::uint32_t>(i);
  }

  // The interpolated pressure at x; 0 (the ambient) where no fluid is within reach.
  double pressure(const Vec2& x) const {
    return with_kernel(kernel_, [&](auto k) {
      const KernelEvaluator<decltype(k), 2> W(h_);
      const int cx = static_cast<int>(std::floor((x[0] - lo_[0]) / cell_));
      const int cy = static_cast<int>(std::floor((x[1] - lo_[1]) / cell_));
      double num = 0.0, den = 0.0;
      for (int j = cy - 1; j <= cy + 1; ++j)
        for (int i = cx - 1; i <= cx + 1; ++i) {
          if (i < 0 || j < 0 || i >= n_[0] || j >= n_[1]) continue;
          const std::size_t c = static_cast<std::size_t>(j) * n_[0] + i;
          for (std::uint32_t q = start_[c]; q < start_[c + 1]; ++q) {
            const std::uint32_t k2 = index_[q];
            const double r = norm(x - p_->position[k2]);
            if (r >= W.support()) continue;
            const double w = W.value(r) * p_->mass[k2] / p_->density[k2];
            num += w * p_->pressure[k2];
            den += w;
          }
        }
      return den > 0.0 ? num / den : 0.0;
    });
  }

 private:
  std::size_t cell_of(const Vec2& x) const {
    const int i = std::clamp(static_cast<int>((x[0] - lo_[0]) / cell_), 0, n_[0] - 1);
    const int j = std::clamp(static_cast<int>((x[1] - lo_[1]) / cell_), 0, n_[1] - 1);
    return static_cast<std::size_t>(j) * n_[0] + i;
  }

  KernelKind kernel_;
  double h_, cell_ = 1.0;
  const Particles<2>* p_ = nullptr;
  Vec2 lo_{};
  int n_[2] = {1, 1};
  std::vector<std::uint32_t> start_, index_;
};

class DamBreakProbes final : public SceneProbes {
 public:
  DamBreakProbes(Tank tank, KernelKind kernel, double h, double sensor_diameter)
      : tank_(tank), sampler_(kernel, h), sensor_diameter_(sensor_diameter) {}

  std::vector<std::string> names() const override {
    std::vector<std::string> n = {"front", "column_height"};
    for (const Sensor& s : sensors) n.push_back(s.name);
    n.push_back("force_right");
    return n;
  }

  void sample(const Solver<2>& s, double t_star, std::vector<double>& v) override {
    const Particles<2>& p = s.particles();
    double front = 0.0, column = 0.0;
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      if (p.phase[i] != water) continue;
      const Vec2& x = p.position[i];
      if (x[1] < 0.1) front = std::max(front, x[0]);
      if (x[0] < 0.1) column = std::max(column, x[1]);
    }
    sampler_.bind(p);
    v = {front, column};
    std::array<double, sensor_count> pressure{};
    for (int k = 0; k < sensor_count; ++k) {
      pressure[k] = face_average(sensors[k].height);
      v.push_back(pressure[k]);
    }
    // The force: the pressure integrated over the wall, in steps of dx/2 (midpoint rule).
    const int steps = static_cast<int>(std::lround(2.0 * tank_.height / tank_.dx));
    double force = 0.0;
    for (int k = 0; k < steps; ++k)
      force += sampler_.pressure(Vec2{{tank_.length, (k + 0.5) * tank_.height / steps}});
    force *= tank_.height / steps;
    v.push_back(force);

    // Front at whole and half t_star, interpolated between rows.
    for (double mark : {0.5, 1.0, 1.5, 2.0, 2.5}) {
      if (last_t_ < mark && t_star >= mark && last_t_ >= 0.0) {
        const double w = (mark - last_t_) / (t_star - last_t_);
        front_at_.push_back({mark, last_front_ + w * (front - last_front_)});
      }
    }
    if (std::isnan(impact_) && front >= tank_.length - tank_.dx) impact_ = t_star;
    for (int k = 0; k < sensor_count; ++k)
      if (pressure[k] > peak_[k]) {
        peak_[k] = pressure[k];
        t_peak_[k] = t_star;
      }
    if (force > force_peak_) {
      force_peak_ = force;
      t_force_peak_ = t_star;
    }
    last_t_ = t_star;
    last_front_ = front;
  }

  nlohmann::json metrics(const Solver<2>&) override {
    nlohmann::json m = {
        {"tank_length", tank_.length},        {"tank_height", tank_.height},
        {"column_width", tank_.column_width}, {"t_front_reaches_right_wall", impact_},
        {"force_right_max", force_peak_},     {"t_force_right_max", t_force_peak_}};
    for (const auto& [t, x] : front_at_) m[fmt::format("front_t{:g}", t)] = x;
    for (int k = 0; k < sensor_count; ++k) {
      m[std::string(sensors[k].name) + "_max"] = peak_[k];
      m[std::string("t_") + sensors[k].name + "_max"] = t_peak_[k];
    }
    return m;
  }

  void save(StateWriter& out) const override {
    for (double x : {last_t_, last_front_, impact_, force_peak_, t_force_peak_}) out.value(x);
    out.values(std::vector<double>(peak_.begin(), peak_.end()));
    out.values(std::vector<double>(t_peak_.begin(), t_peak_.end()));
    std::vector<double> marks;
    for (const auto& [t, x] : front_at_) marks.insert(marks.end(), {t, x});
    out.values(marks);
  }
  void restore(StateReader& in) override {
    for (double* x : {&last_t_, &last_front_, &impact_, &force_peak_, &t_force_peak_})
      *x = in.value<double>();
    std::vector<double> v;
    in.values(v, sensor_count, "dam-break sensor peaks");
    std::copy(v.begin(), v.end(), peak_.begin());
    in.values(v, sensor_count, "dam-break sensor peak times");
    std::copy(v.begin(), v.end(), t_peak_.begin());
    in.values(v);
    if (v.size() % 2 != 0) StateReader::fail("dam-break front marks: an odd count");
    front_at_.clear();
    for (std::size_t k = 0; k < v.size(); k += 2) front_at_.push_back({v[k], v[k + 1]});
  }

 private:
  // The mean over the sensor's face of the interpolated pressure (9 points).
  double face_average(double height) const {
    const int points = 9;
    double sum = 0.0;
    for (int k = 0; k < points; ++k) {
      const double y = height + sensor_diameter_ * ((k + 0.5) / points - 0.5);
      sum += sampler_.pressure(Vec2{{tank_.length, std::max(y, 0.0)}});
    }
    return sum / points;
  }

  Tank tank_;
  PressureSampler sampler_;
  double sensor_diameter_;
  double last_t_ = -1.0, last_front_ = 0.0, impact_ = NAN;
  std::vector<std::pair<double, double>> front_at_;
  std::array<double, sensor_count> peak_ = [] {
    std::array<double, sensor_count> a;
    a.fill(-std::numeric_limits<double>::infinity());
    return a;
  }();
  std::array<double, sensor_count> t_peak_{};
  double force_peak_ = -std::numeric_limits<double>::infinity(), t_force_peak_ = NAN;
};

WallSlip slip_of(const ParameterSet& p) {
  return p.string("walls") == "no_slip" ? WallSlip::NoSlip : WallSlip::FreeSlip;
}

class DamBreak final : public Scene {
 public:
  std::string name() const override { return "dam_break"; }
  std::string summary() const override {
    return "dam break in a closed tank (Colagrossi & Landrini 2003; Buchner 2002, Lobovsky et al. "
           "2014): a water column H high and 2H wide, with air or a free surface";
  }
  std::string time_scale() const override { return "t_star = t sqrt(g/H), H = the column height"; }

  ParameterSchema schema() const override {
    ParameterSchema s;
    declare_numerics(s, {.t_end = 7.0,
                         .diagnostics_interval = 0.01,
                         .frame_interval = 0.5,
                         .h_over_dx = 1.5,
                         .artificial_viscosity_alpha = 0.02,
                         .density_reinit_interval = 20});
    s.integer("resolution", 40, "-", "particles over the column height (H/dx)").at_least(8);
    s.real("column_width", 2.0, "H",
           "width of the water column (0.5: the n^2 = 2 column of Martin & Moyce)")
        .above(0.0);
    s.real("tank_length", 5.366, "H", "tank length (5.366: Buchner's and Lobovsky's tanks)")
        .above(0.0);
    s.real("tank_height", 2.0, "H", "tank height").above(1.0);
    s.boolean("tank_lid", true,
              "the tank is closed at the top (false: an open wall, only without air)");
    s.choice("walls", "free_slip", {"free_slip", "no_slip"},
             "slip of the tank walls and obstacles");
    s.choice("light_phase", "air", {"air", "none"},
             "air around the water at density_ratio, or none (a free surface at pressure 0)");
    s.reals("obstacle", {}, "H",
            "a closed polygon in the tank [x0, y0, x1, y1, ..., x0, y0] (first point repeated); "
            "empty: none");
    s.reals("open_wall", {}, "H",
            "an open, one-sided wall [x0, y0, x1, y1, ...], its solid on the right when walking "
            "along it; "
            "no fluid may lie behind it; empty: none");
    s.real("sensor_diameter", 0.02, "H",
           "face of the wall pressure sensors over which the pressure is averaged")
        .above(0.0);
    declare_physics(s, {.density_ratio = 0.001,
                        .heavy_speed_rule = "10 sqrt(2 g H): ten times the front speed sqrt(2 g H) of Martin & Moyce",
                        .heavy_speed = [](const ParameterSet&) { return 10.0 * std::sqrt(2.0); },
                        .gamma_light = 1.4});
    s.real("pressure_floor", 0.0, "pressure", "lower bound of the water pressure: a free surface takes no tension")
        .infinity_allowed()
        .derived("0 with light_phase = none (nothing outside the water pulls on it), -inf with air",
                 [](const ParameterSet& p) -> ParamValue {
                   return p.string("light_phase") == "none" ? 0.0 : -std::numeric_limits<double>::infinity();
                 });
    // Mirror walls for the tank alone: it is a box, where they are exact, and dummy walls
    // alone let the front sink into the floor and the jet through the right wall at H/dx = 20
    // and 40 (docs/verification/dam_break.md, "Dummy walls alone").
    declare_wall_model(
        s, "mirror for the tank alone, dummy with an obstacle or an open wall (which need it)",
        [](const ParameterSet& p) -> ParamValue {
          const bool polygons = !p.reals("obstacle").empty() || !p.reals("open_wall").empty();
          return std::string(polygons ? "dummy" : "mirror");
        });
    return s;
  }

  BuiltScene build(const ParameterSet& p) const override {
    const double dx = 1.0 / static_cast<double>(p.integer("resolution"));
    auto whole = [&](double v) { return std::max(1.0, std::round(v / dx)) * dx; };
    Tank tank{dx, whole(p.real("tank_length")), whole(p.real("tank_height")),
              whole(p.real("column_width")), p.string("light_phase") == "air"};
    if (!(tank.column_width < tank.length))
      throw InputError(
          fmt::format("column_width: the water column ({:.6g} wide) does not fit in the tank "
                      "(tank_length {:.6g})",
                      tank.column_width, tank.length));
    const bool lid = p.boolean("tank_lid");
    if (!lid && tank.air)
      throw InputError("tank_lid: an open tank needs light_phase = none (the air would leave it)");
    const bool dummy = dummy_walls(p);
    if (!dummy && (!p.reals("obstacle").empty() || !p.reals("open_wall").empty()))
      throw InputError(fmt::format("{}: obstacles and open walls need wall_model = dummy",
                                   p.reals("obstacle").empty() ? "open_wall" : "obstacle"));

    BuiltScene built;
    Case<2>& c = built.initial;
    const CommonParameters common = CommonParameters::read(p);
    c.physics = common.physics(dx, 1.0);
    c.physics.phases[water].name = "water";
    c.physics.phases[air].name = "air";
    if (!tank.air) c.physics.phases.resize(1);
    c.physics.phases[water].eos =
        c.physics.phases[water].eos.with_pressure_floor(p.real("pressure_floor"));
    const double g = 1.0;
    c.physics.gravity = Vec2{{0.0, -g}};
    const SideKind side = p.string("walls") == "no_slip" ? SideKind::NoSlip : SideKind::FreeSlip;
    c.boundaries = box_boundaries(0.0, tank.length, 0.0, tank.height, side, side, side,
                                  lid ? side : SideKind::Open);

    // The walls as polygons: the tank, then the obstacle and the open wall.
    WallGeometry geometry;
    const WallSlip slip = slip_of(p);
    try {
      if (lid) {
        const WallSlip sides[4] = {slip, slip, slip, slip};
        geometry.add(WallShape::box("tank_length", Vec2{{0.0, 0.0}},
                                    Vec2{{tank.length, tank.height}}, sides));
      } else {
        geometry.add(
            WallShape::polyline("tank_lid",
                                {Vec2{{0.0, tank.height}}, Vec2{{0.0, 0.0}},
                                 Vec2{{tank.length, 0.0}}, Vec2{{tank.length, tank.height}}},
                                slip));
      }
      if (!p.reals("obstacle").empty())
        geometry.add(WallShape::obstacle(
            "obstacle", WallShape::points_from("obstacle", p.reals("obstacle")), slip));
      if (!p.reals("open_wall").empty())
        geometry.add(WallShape::polyline(
            "open_wall", WallShape::points_from("open_wall", p.reals("open_wall")), slip));
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }

    // Hydrostatic start: air at rest from the lid down, the column below the air's weight.
    const Eos& water_eos = c.physics.phases[water].eos;
    const double pb = common.background_pressure;
    const double rho_air = tank.air ? c.physics.phases[air].eos.rho0() : 0.0;
    const double thickness = wall_layers(c.physics) * dx;
    fill_lattice(c.physics, 0.0, tank.length, 0.0, tank.height, dx, [&](double x, double y) {
      const Vec2 at{{x, y}};
      if (geometry.displaces(at, thickness) || geometry.penetration(at) > -0.25 * dx) return;
      const bool in_column = x < tank.column_width && y < 1.0;
      if (!in_column && !tank.air) return;
      const double p_air = pb + rho_air * g * (tank.height - std::max(y, 1.0));
      if (in_column) {
        const double pressure = p_air + 1.0 * g * (1.0 - y);
        const double rho = water_eos.density(pressure);
        c.particles.add(at, Vec2{}, rho, rho * dx * dx, water);
      } else {
        const double pressure = pb + rho_air * g * (tank.height - y);
        const double rho = c.physics.phases[air].eos.density(pressure);
        c.particles.add(at, Vec2{}, rho, rho * dx * dx, air);
      }
    });
    if (c.particles.fluid_count == 0) throw InputError("obstacle: no room is left for the water");
    if (dummy) {
      // The dummy particles are the tank's walls: its box sides must not mirror the fluid
      // too (until 2026-12-24 they did, and the fluid near the floor and the walls saw both).
      for (auto& axis : c.boundaries.side) axis = {SideKind::Open, SideKind::Open};
      build_dummy_walls(geometry, c);
      set_divergence_velocity(p, c);
    } else {
      apply_wall_model(p, c);
    }

    built.time_unit = std::sqrt(1.0 / g);
    built.output = common.output;
    built.probes = std::make_unique<DamBreakProbes>(tank, c.physics.kernel, c.physics.h,
                                                    p.real("sensor_diameter"));
    return built;
  }
};

}  // namespace

std::unique_ptr<Scene> make_dam_break() {
  return std::make_unique<DamBreak>();
}

}  // namespace sph::scenes
