// Plane Poiseuille flow: a channel periodic in x between two no-slip walls at
// y = 0 and y = H, driven from rest by a uniform body acceleration f along x (the
// solver's gravity vector (f, 0)). Two layers stacked: heavy below y = a
// (depth_heavy), light above (density_ratio), the same kinematic viscosity nu in
// both (mu_k = rho_k nu). With the same density (density_ratio = 1, the default)
// it is one fluid in two colours.
//
// Scales: H = 1; Re = u_max H / nu with u_max = f H^2 / (8 nu) the centre-line
// speed of the steady profile of one fluid, set to 1, so nu = 1/Re and f = 8/Re.
// Time t_star = t nu / H^2 (the viscous time): the start-up decays as exp(-pi^2 t_star).
//
// Exact solutions (u along x; the flow stays parallel):
//   one fluid, the start-up from rest (separation of variables; e.g. Morris, Fox & Zhu
//   1997, J. Comput. Phys. 136, 214, eq. 21 with their Fourier series):
//     u(y, t) = f/(2 nu) y (H - y) - sum_{n odd} 4 f H^2/(nu pi^3 n^3) sin(n pi y/H) exp(-n^2 pi^2 nu t/H^2)
//   two layers, steady: u'' = -f/nu in each, u = 0 at the walls, u and mu u' continuous at
//   y = a. With r = rho_light/rho_heavy,
//     u = f/(2 nu) (-y^2) + A y           (y < a)
//     u = f/(2 nu) (H^2 - y^2) + B (y - H) (y > a)
//     B = (f/nu) (H^2/2 - (1 - r) a^2) / (H - (1 - r) a),  A = r B + (1 - r) (f/nu) a.
//   The probes compare with the start-up series when density_ratio = 1, else with the
//   steady two-layer profile (then only meaningful once t_star >~ 1).

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "common.hpp"
#include "sph/scene.hpp"
#include "walls.hpp"

namespace sph::scenes {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double H = 1.0, u_max = 1.0;

struct ChannelFlow {
  double nu, f, a, r;  // kinematic viscosity, body acceleration, interface height, rho_light/rho_heavy

  bool one_fluid() const { return r == 1.0; }
  double steady(double y) const {
    const double B = (f / nu) * (0.5 * H * H - (1.0 - r) * a * a) / (H - (1.0 - r) * a);
    const double A = r * B + (1.0 - r) * (f / nu) * a;
    return y < a ? -0.5 * (f / nu) * y * y + A * y : 0.5 * (f / nu) * (H * H - y * y) + B * (y - H);
  }
  // The exact profile at solver time t: the start-up series for one fluid, else the steady one.
  double at(double y, double t) const {
    if (!one_fluid()) return steady(y);
    double u = steady(y);
    for (int n = 1; n < 400; n += 2) {
      const double decay = std::exp(-n * n * pi * pi * nu * t / (H * H));
      const double term = 4.0 * f * H * H / (nu * pi * pi * pi * n * n * n) * decay;
      u -= term * std::sin(n * pi * y / H);
      if (term < 1e-16) break;
    }
    return u;
  }
};

class PoiseuilleProbes final : public SceneProbes {
 public:
  explicit PoiseuilleProbes(ChannelFlow flow) : flow_(flow) {}

  std::vector<std::string> names() const override {
    return {"velocity_error_l2", "mean_velocity", "mean_velocity_exact"};
  }
  void sample(const Solver<2>& s, double, std::vector<double>& v) override {
    const Errors e = errors(s);
    v = {e.l2, e.mean, e.mean_exact};
  }
  nlohmann::json metrics(const Solver<2>& s) override {
    const Errors e = errors(s);
    return {
        {"velocity_error_l2", e.l2},    // rms over particles of u_x - u_exact(y), over u_max
        {"velocity_error_max", e.max},  // the largest such difference, over u_max
        {"mean_velocity", e.mean},      // the particles' mean u_x, over u_max
        {"mean_velocity_exact", e.mean_exact},
        {"normal_velocity_max", e.normal_max},  // max |u_y|, over u_max (0 exactly)
        {"exact_profile", flow_.one_fluid() ? "start-up series" : "steady two-layer"},
    };
  }

 private:
  struct Errors {
    double l2 = 0.0, max = 0.0, mean = 0.0, mean_exact = 0.0, normal_max = 0.0;
  };
  Errors errors(const Solver<2>& s) const {
    const Particles<2>& p = s.particles();
    Errors e;
    double sum2 = 0.0;
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      const double exact = flow_.at(p.position[i][1], s.time());
      const double d = p.velocity[i][0] - exact;
      sum2 += d * d;
      e.max = std::max(e.max, std::abs(d));
      e.mean += p.velocity[i][0];
      e.mean_exact += exact;
      e.normal_max = std::max(e.normal_max, std::abs(p.velocity[i][1]));
    }
    const double n = std::max<double>(1.0, static_cast<double>(p.fluid_count));
    e.l2 = std::sqrt(sum2 / n) / u_max;
    e.max /= u_max;
    e.mean /= n * u_max;
    e.mean_exact /= n * u_max;
    e.normal_max /= u_max;
    return e;
  }

  ChannelFlow flow_;
};

class Poiseuille final : public Scene {
 public:
  std::string name() const override { return "poiseuille"; }
  std::string summary() const override {
    return "plane Poiseuille flow from rest between no-slip walls, periodic in x, one fluid or two "
           "layers (exact start-up and steady profiles)";
  }
  std::string time_scale() const override {
    return "t_star = t nu / H^2 (viscous time), H = 1 the channel height";
  }

  ParameterSchema schema() const override {
    ParameterSchema s;
    // h/dx = 2 as Rayleigh-Taylor; no artificial viscosity (it would add its own shear stress).
    declare_numerics(s, {.t_end = 1.0,
                         .diagnostics_interval = 0.02,
                         .frame_interval = 0.0,
                         .h_over_dx = 2.0,
                         .artificial_viscosity_alpha = 0.0});
    s.integer("resolution", 20, "-",
              "particles across the channel (H/dx); the periodic axis must hold three neighbour "
              "cells of support + skin (width >= 13.2 dx at h/dx = 2)")
        .at_least(4);
    s.real("width", 1.0, "length", "length of the periodic channel along x, in H (a multiple of dx)")
        .above(0.0);
    s.real("reynolds", 10.0, "-",
           "Re = u_max H / nu, u_max = f H^2/(8 nu) = 1 the steady centre-line speed of one fluid: "
           "nu = 1/Re, body acceleration f = 8/Re")
        .above(0.0);
    s.real("depth_heavy", 0.5, "length", "heavy layer depth a (a multiple of dx), light above")
        .above(0.0);
    declare_physics(s, {.density_ratio = 1.0,
                        .heavy_speed_rule = "10 u_max: density varies by about 1%",
                        .heavy_speed = [](const ParameterSet&) { return 10.0 * u_max; },
                        .gamma_light = 7.0});
    declare_viscous_stress(s);
    declare_wall_model(s, "dummy");
    return s;
  }

  BuiltScene build(const ParameterSet& p) const override {
    const double dx = H / static_cast<double>(p.integer("resolution"));
    const double L = p.real("width"), a = p.real("depth_heavy");
    auto multiple = [&](const char* key, double v) {
      if (std::abs(v / dx - std::round(v / dx)) > 1e-6)
        throw InputError(fmt::format(
            "{}: expected a multiple of the particle spacing 1/resolution = {:.6g}, got {:.6g}", key,
            dx, v));
    };
    multiple("width", L);
    multiple("depth_heavy", a);
    if (!(a < H))
      throw InputError(fmt::format("depth_heavy: expected less than the channel height 1, got {:.6g}", a));

    BuiltScene built;
    Case<2>& c = built.initial;
    const CommonParameters common = CommonParameters::read(p);
    const double rho_heavy = 1.0;
    c.physics = common.physics(dx, rho_heavy);
    const double nu = H * u_max / p.real("reynolds");
    const double f = 8.0 * nu * u_max / (H * H);
    for (auto& phase : c.physics.phases) phase.kinematic_viscosity = nu;
    c.physics.gravity = Vec2{{f, 0.0}};
    c.boundaries = box_boundaries(0.0, L, 0.0, H, SideKind::Periodic, SideKind::Periodic,
                                  SideKind::NoSlip, SideKind::NoSlip);
    const double rho_light = c.physics.phases[light].eos.rho0();
    fill_lattice(c.physics, 0.0, L, 0.0, H, dx, [&](double x, double y) {
      const PhaseId ph = y < a ? heavy : light;
      const double rho = ph == heavy ? rho_heavy : rho_light;
      c.particles.add(Vec2{{x, y}}, Vec2{}, rho, rho * dx * dx, ph);
    });

    built.time_unit = H * H / nu;
    built.output = common.output;
    built.extent_keys = {"width", "resolution"};
    built.probes = std::make_unique<PoiseuilleProbes>(
        ChannelFlow{nu, f, a, rho_light / rho_heavy});
    apply_wall_model(p, c);
    return built;
  }
};

}  // namespace

std::unique_ptr<Scene> make_poiseuille() {
  return std::make_unique<Poiseuille>();
}

}  // namespace sph::scenes
