#include "drop_common.hpp"
#include "walls.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "sph/measures/colour_field.hpp"
#include "sph/measures/interface_measures.hpp"
#include "sph/measures/iso_contour.hpp"

namespace sph::scenes {
using namespace sph::measures;
namespace {

constexpr double pi = std::numbers::pi;

struct DropGeometry {
  DropShape shape;
  double box, dx;
  Vec2 centre;
  PhaseId drop, outer;
  double area0 = 0.0;  // sum of the drop particles' volumes at t = 0
  double radius() const { return std::sqrt(area0 / pi); }  // of the circle of equal area
};

// Length of the iso-line f = 0 over the grid points of spacing `step` covering
// [lo, hi]; f < 0 where NaN.
double iso_line_length(const std::function<double(const Vec2&)>& f, Vec2 lo, Vec2 hi, double step) {
  const int nx = static_cast<int>(std::ceil((hi[0] - lo[0]) / step)) + 1;
  const int ny = static_cast<int>(std::ceil((hi[1] - lo[1]) / step)) + 1;
  std::vector<double> v(static_cast<std::size_t>(nx) * ny);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double value = f(Vec2{{lo[0] + i * step, lo[1] + j * step}});
      v[static_cast<std::size_t>(j) * nx + i] = std::isfinite(value) ? value : -1.0;
    }
  return iso_contour(v, nx, ny, step, 0.0).length;
}

class DropProbes final : public SceneProbes {
 public:
  DropProbes(DropGeometry g, Boundaries<2> b, ColourField colour, double sigma, double far)
      : g_(g), boundaries_(b), colour_(std::move(colour)), sigma_(sigma), far_(far) {}

  std::vector<std::string> names() const override {
    return {"pressure_inner", "pressure_outer",  "pressure_jump",
            "deformation",    "inner_particles", "outer_particles"};
  }

  void sample(const Solver<2>& s, double t_star, std::vector<double>& v) override {
    const Particles<2>& p = s.particles();
    const std::vector<double> other = other_phase_fraction(p, boundaries_, far_);
    double sum[2] = {0.0, 0.0};
    std::size_t count[2] = {0, 0};
    double max_speed2 = 0.0;
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      max_speed2 = std::max(max_speed2, norm2(p.velocity[i]));
      if (other[i] > 0.0) continue;
      const int side = p.phase[i] == g_.drop ? 0 : 1;
      sum[side] += s.physics().phases[p.phase[i]].eos.pressure(p.density[i]);
      ++count[side];
    }
    const double inner = count[0] ? sum[0] / count[0] : NAN;
    const double outer = count[1] ? sum[1] / count[1] : NAN;
    const double d = deformation(p);
    time_.push_back(t_star);
    jump_.push_back(inner - outer);
    deformation_.push_back(d);
    speed_.push_back(std::sqrt(max_speed2));
    v = {inner,
         outer,
         inner - outer,
         d,
         static_cast<double>(count[0]),
         static_cast<double>(count[1])};
  }

  nlohmann::json metrics(const Solver<2>&) override {
    const double nan = NAN;
    if (time_.empty()) return nlohmann::json::object();
    // Time averages over the last half of the run (of the time reached).
    const double half = 0.5 * time_.back();
    double jump_sum = 0.0, jump2 = 0.0, speed_sum = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < time_.size(); ++k)
      if (time_[k] >= half && std::isfinite(jump_[k])) {
        jump_sum += jump_[k];
        jump2 += jump_[k] * jump_[k];
        speed_sum += speed_[k];
        ++n;
      }
    const double jump = n ? jump_sum / n : nan;
    const double jump_std = n ? std::sqrt(std::max(0.0, jump2 / n - jump * jump)) : nan;
    const double R = g_.radius(), laplace = sigma_ / R;
    double d_min = INFINITY, d_max = 0.0, relaxed_at = nan;
    const double d0 = deformation_.front();
    for (std::size_t k = 0; k < time_.size(); ++k) {
      d_min = std::min(d_min, deformation_[k]);
      d_max = std::max(d_max, deformation_[k]);
      // The first time the excess over a circle has fallen by a factor e.
      if (std::isnan(relaxed_at) && deformation_[k] - 1.0 <= (d0 - 1.0) / std::numbers::e)
        relaxed_at = time_[k];
    }
    nlohmann::json m = {
        {"pressure_jump", jump},
        {"pressure_jump_std", jump_std},
        {"laplace_jump", laplace},
        {"pressure_jump_error", sigma_ > 0.0 ? (jump - laplace) / laplace : nan},
        {"sigma_numerical", jump * R - sigma_},
        {"drop_radius", R},
        {"max_speed_mean", n ? speed_sum / n : nan},
        {"deformation_initial", d0},
        {"deformation_final", deformation_.back()},
        {"deformation_min", d_min},
        {"deformation_max", d_max},
    };
    if (g_.shape == DropShape::Square) m["relaxation_time"] = relaxed_at;
    return m;
  }

  void save(StateWriter& out) const override {
    for (const auto* series : {&time_, &jump_, &deformation_, &speed_}) out.values(*series);
  }
  void restore(StateReader& in) override {
    in.values(time_);
    for (auto* series : {&jump_, &deformation_, &speed_})
      in.values(*series, time_.size(), "samples");
  }

 private:
  double deformation(const Particles<2>& p) {
    colour_.bind(p);
    double area = 0.0;
    Vec2 lo{{INFINITY, INFINITY}}, hi{{-INFINITY, -INFINITY}};
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      if (p.phase[i] != g_.drop) continue;
      area += p.mass[i] / p.density[i];
      for (int a = 0; a < 2; ++a) {
        lo[a] = std::min(lo[a], p.position[i][a]);
        hi[a] = std::max(hi[a], p.position[i][a]);
      }
    }
    const double margin = 2.0 * g_.dx;
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::max(lo[a] - margin, boundaries_.domain.lo[a]);
      hi[a] = std::min(hi[a] + margin, boundaries_.domain.hi[a]);
    }
    const double perimeter = iso_line_length(
        [&](const Vec2& x) { return colour_.fraction(x, g_.drop) - 0.5; }, lo, hi, 0.5 * g_.dx);
    return perimeter / (2.0 * std::sqrt(pi * area));
  }

  DropGeometry g_;
  Boundaries<2> boundaries_;
  ColourField colour_;
  double sigma_, far_;
  std::vector<double> time_, jump_, deformation_, speed_;
};

}  // namespace

ParameterSchema drop_schema(const DropDefaults& d) {
  ParameterSchema s;
  declare_numerics(s, {.t_end = d.t_end, .diagnostics_interval = 0.05, .frame_interval = 0.0});
  s.integer("resolution", 10, "-", d.resolution_help).at_least(4);
  s.real("box_size", d.box_size, "R", "side of the square box (a multiple of dx)").above(0.0);
  s.choice("drop", "heavy", {"heavy", "light"}, "phase of the drop (the other phase surrounds it)");
  s.choice("walls", "periodic", {"periodic", "free_slip"},
           "the box sides: periodic or free-slip walls");
  declare_physics(
      s,
      {.density_ratio = 0.5,
       .heavy_speed_rule = "20 sqrt(max(sigma, 1) / (rho_heavy R)): the Laplace pressure changes the "
                           "density by < 0.3%",
       .heavy_speed = [](const ParameterSet& p) { return 20.0 * std::sqrt(std::max(p.real("surface_tension"), 1.0)); },
       .background_rule = "10 max(sigma, 1) / R, plus 2 sigma / h with csf or 2 K = 3 pi sigma / (4 h) "
                          "with cohesion: keeps the pressure positive where the interface's tension "
                          "(of order sigma/h) pulls (tensile instability otherwise)",
       .background = [](const ParameterSet& p) {
        const double sigma = p.real("surface_tension");
        const double h = p.real("h_over_dx") / static_cast<double>(p.integer("resolution"));
        double pb = 10.0 * std::max(sigma, 1.0);
        if (p.string("surface_tension_model") == "cohesion")
          pb += 3.0 * std::numbers::pi * sigma / (4.0 * h);
        else
          pb += 2.0 * sigma / h;
        return pb;
      }},
      SurfaceTensionDeclaration{});
  declare_wall_model(s);
  return s;
}

BuiltScene build_drop(const ParameterSet& p, DropShape shape) {
  DropGeometry g;
  g.shape = shape;
  g.dx = 1.0 / static_cast<double>(p.integer("resolution"));
  g.box = p.real("box_size");
  if (std::abs(g.box / g.dx - std::round(g.box / g.dx)) > 1e-6)
    throw InputError(fmt::format(
        "box_size: expected a multiple of the particle spacing 1/resolution = {:.6g}, got {:.6g}",
        g.dx, g.box));
  // The drop (radius 1, or half side 1) and one kernel support around it must fit.
  const double extent = shape == DropShape::Square ? std::sqrt(2.0) : 1.0;
  if (!(g.box > 2.0 * extent + 4.0 * g.dx))
    throw InputError(
        fmt::format("box_size: expected more than {:.4g} (the drop and a margin), got {:.6g}",
                    2.0 * extent + 4.0 * g.dx, g.box));
  g.centre = Vec2{{0.5 * g.box, 0.5 * g.box}};
  g.drop = p.string("drop") == "light" ? light : heavy;
  g.outer = g.drop == heavy ? light : heavy;

  BuiltScene built;
  Case<2>& c = built.initial;
  const CommonParameters common = CommonParameters::read(p);
  c.physics = common.physics(g.dx, 1.0);
  const SideKind side = side_kind(p.string("walls"));
  c.boundaries = box_boundaries(0.0, g.box, 0.0, g.box, side, side, side, side);

  auto inside = [&](double x, double y) {
    const double dx = x - g.centre[0], dy = y - g.centre[1];
    if (shape == DropShape::Square) return std::max(std::abs(dx), std::abs(dy)) < 1.0;
    return dx * dx + dy * dy < 1.0;
  };
  std::vector<Vec2> positions;
  fill_lattice(c.physics, 0.0, g.box, 0.0, g.box, g.dx, [&](double x, double y) {
    positions.push_back(Vec2{{x, y}});
    if (inside(x, y)) g.area0 += g.dx * g.dx;
  });
  // A circle starts in Laplace balance, p_drop = p_outer + sigma/R (R of the particles' area).
  const double sigma = c.physics.surface_tension;
  const double p_b = common.background_pressure;
  const double p_drop = shape == DropShape::Circle ? p_b + sigma / g.radius() : p_b;
  for (const Vec2& x : positions) {
    const bool in = inside(x[0], x[1]);
    const PhaseId ph = in ? g.drop : g.outer;
    const double rho = c.physics.phases[ph].eos.density(in ? p_drop : p_b);
    c.particles.add(x, Vec2{}, rho, rho * g.dx * g.dx, ph);
  }

  built.time_unit = 1.0;
  built.output = common.output;
  const double far = c.physics.support() + c.physics.interaction_support();
  // The pressure probes search `far` around each particle on a grid of that
  // cell size, which a periodic box must hold three times.
  if (side == SideKind::Periodic && std::floor(g.box / far) < 3.0)
    throw InputError(fmt::format(
        "box_size: expected at least {:.6g} in a periodic box (three times the probes' reach of a "
        "kernel support plus the interaction support, {:.6g}), got {:.6g}",
        3.0 * far, far, g.box));
  Box<2> domain;
  domain.lo = Vec2{{0.0, 0.0}};
  domain.hi = Vec2{{g.box, g.box}};
  built.extent_keys = {"box_size", "box_size"};
  validate_built(built);  // before the colour field's grid, which needs the same periodic extent
  built.probes = std::make_unique<DropProbes>(
      g, c.boundaries,
      ColourField(c.physics.kernel, c.physics.h, domain, side == SideKind::Periodic), sigma, far);
  apply_wall_model(p, c);
  return built;
}

}  // namespace sph::scenes
