// The solver as a whole: thread independence, hydrostatic balance, walls, input checks.

#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "sph/formulations/formulation.hpp"
#include "sph/integrators/integrator.hpp"
#include "sph/references/hydrostatic_column.hpp"
#include "sph/run.hpp"
#include "test_support.hpp"

using namespace sph;

namespace {

ParameterSet hydrostatic_input(const std::vector<std::string>& sets) {
  std::map<std::string, RawValue> input;
  for (const auto& s : sets) {
    auto [k, v] = parse_override(s);
    input[k] = v;
  }
  return resolve_scene_input(*find_scene("hydrostatic"), input);
}

std::string input_error(const std::vector<std::string>& sets) {
  try {
    const ParameterSet p = hydrostatic_input(sets);
    find_scene("hydrostatic")->build(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

template <class T>
bool bitwise_equal(const std::vector<T>& a, const std::vector<T>& b, std::size_t n) {
  return std::memcmp(a.data(), b.data(), n * sizeof(T)) == 0;
}

}  // namespace

TEST_CASE("one and two threads give bitwise identical results", "[solver]") {
  for (const std::string& formulation : formulation_names())
    for (const IntegratorInfo& info : integrators()) {
      const std::string integrator(info.name);
      const ParameterSet p = hydrostatic_input(
          {"formulation=" + formulation, "integrator=" + integrator,
           "resolution=16", "density_ratio=0.1", "xsph_epsilon=0.5", "density_reinit_interval=7",
           "artificial_viscosity_beta=0.5"});
      auto run = [&](int threads) {
        omp_set_num_threads(threads);
        BuiltScene b = find_scene("hydrostatic")->build(p);
        b.initial.particles.velocity[10] = Vec2{{0.3, -0.2}};  // something to move
        Solver<2> s(std::move(b.initial));
        for (int k = 0; k < 60; ++k) s.step(1e9);
        return s.particles();
      };
      const Particles<2> one = run(1), two = run(2);
      INFO(formulation << " " << integrator);
      const std::size_t n = one.fluid_count;
      CHECK(bitwise_equal(one.position, two.position, n));
      CHECK(bitwise_equal(one.velocity, two.velocity, n));
      CHECK(bitwise_equal(one.density, two.density, n));
      CHECK(bitwise_equal(one.id, two.id, n));
    }
  omp_set_num_threads(omp_get_num_procs());
}

TEST_CASE("hydrostatic column at density ratio 0.5 stays in balance", "[solver][hydrostatic]") {
  // Bounds. The exact profile has a kink at the interface that SPH smooths over
  // about one h, so the discrete equilibrium differs there by up to
  // (1 - ratio) rho_heavy g h: 0.0375 rho_heavy g H at resolution 20 (h = 1.5 dx).
  // That pressure imbalance drives an acoustic transient of speed
  // ~ dp / (rho c) = 0.004 sqrt(gH); we allow three times that. The interface may
  // not move by a tenth of a particle spacing (0.005 H).
  const double ratio = 0.5, h_over_H = 1.5 / 20.0;
  const double smoothing = (1.0 - ratio) * h_over_H;
  for (const char* formulation : {"colagrossi_landrini", "monaghan"}) {
    const ParameterSet p = hydrostatic_input({std::string("formulation=") + formulation,
                                              "resolution=20", "t_end=20", "density_ratio=0.5"});
    RunOptions options;
    options.write_files = false;
    options.quiet = true;
    const nlohmann::json s = run_scene(*find_scene("hydrostatic"), p, options);
    const auto& m = s["metrics"];
    INFO(formulation << ": " << s.dump());
    CHECK(s["status"] == "completed");
    CHECK(m["pressure_error_l2"].get<double>() <= smoothing);
    CHECK(m["max_speed"].get<double>() <= 0.012);
    CHECK(std::abs(m["interface_drift"].get<double>()) <= 0.005);
    // Colagrossi-Landrini's largest error stays within the smoothing estimate;
    // Monaghan's does not (about 0.06, and it does not fall with resolution:
    // docs/verification/hydrostatic.md), so only the mean is bounded for it.
    if (std::string(formulation) == "colagrossi_landrini")
      CHECK(m["pressure_error_max"].get<double>() <= smoothing);
  }
}

TEST_CASE("mirror particles: free-slip and no-slip velocities, corners, hydrostatic pressure", "[boundaries]") {
  Boundaries<2> b;
  b.domain = {Vec2{{0.0, 0.0}}, Vec2{{1.0, 1.0}}};
  b.side[0] = {SideKind::FreeSlip, SideKind::FreeSlip};
  b.side[1] = {SideKind::NoSlip, SideKind::NoSlip};
  const Vec2 g{{0.0, -1.0}};
  GhostGenerator<2> ghosts(b, 0.2, g);
  Particles<2> p;
  p.add(Vec2{{0.05, 0.1}}, Vec2{{1.0, 2.0}}, 1.0, 0.01, 0);  // near the left wall and the bottom
  p.add(Vec2{{0.5, 0.5}}, Vec2{{1.0, 2.0}}, 1.0, 0.01, 0);   // far from every wall
  p.pressure = {0.5, 0.3};
  const std::vector<Eos> eos{Eos(1.0, 10.0, 7.0, 0.0)};
  ghosts.generate(p, eos);
  REQUIRE(p.ghost_count() == 3);
  // Mirror in x (free slip): u_x reversed.
  CHECK(p.position[2] == Vec2{{-0.05, 0.1}});
  CHECK(p.velocity[2] == Vec2{{-1.0, 2.0}});
  // Mirror in y (no slip): whole velocity reversed; pressure gains rho g 2d.
  CHECK(p.position[3] == Vec2{{0.05, -0.1}});
  CHECK(p.velocity[3] == Vec2{{-1.0, -2.0}});
  CHECK(p.pressure[3] == Approx(0.5 + 1.0 * 1.0 * 0.2));
  CHECK(p.density[3] == Approx(eos[0].density(0.7)));
  // The corner image goes through both.
  CHECK(p.position[4] == Vec2{{-0.05, -0.1}});
  CHECK(p.velocity[4] == Vec2{{1.0, -2.0}});
  REQUIRE(ghosts.no_slip());
  // The continuity pass sees every image as at a free-slip wall: only the normal part reversed.
  ghosts.update(p, eos, ImageVelocity::Reflected);
  CHECK(p.velocity[2] == Vec2{{-1.0, 2.0}});
  CHECK(p.velocity[3] == Vec2{{1.0, -2.0}});
  CHECK(p.velocity[4] == Vec2{{-1.0, -2.0}});
  CHECK(p.pressure[3] == Approx(0.5 + 1.0 * 1.0 * 0.2));
  ghosts.update(p, eos);
  CHECK(p.velocity[3] == Vec2{{-1.0, -2.0}});
  b.side[1] = {SideKind::FreeSlip, SideKind::FreeSlip};
  CHECK_FALSE(GhostGenerator<2>(b, 0.2, g).no_slip());
}

TEST_CASE("EOS inverse and the hydrostatic column", "[eos]") {
  for (double gamma : {1.0, 1.4, 7.0}) {
    const Eos e(0.7, 12.0, gamma, 0.4);
    for (double rho : {0.65, 0.7, 0.73}) CHECK(e.density(e.pressure(rho)) == Approx(rho).epsilon(1e-13));
    CHECK(e.pressure(0.7) == Approx(0.4));
    // c^2 = dp/drho
    const double d = 1e-6;
    CHECK(std::pow(e.sound_speed(0.72), 2) ==
          Approx((e.pressure(0.72 + d) - e.pressure(0.72 - d)) / (2 * d)).epsilon(1e-6));
  }
  const Eos heavy(1.0, 5.0, 7.0, 0.1), light(0.01, 20.0, 1.4, 0.1);
  const double g = 2.0;
  HydrostaticColumn c({{0.6, 1.0, light}, {0.0, 0.6, heavy}}, g, 0.1);
  for (double y : {0.05, 0.3, 0.59, 0.61, 0.9}) {
    const double d = 1e-6;
    const double dpdy = (c.pressure(y + d) - c.pressure(y - d)) / (2 * d);
    CHECK(dpdy == Approx(-c.density(y) * g).epsilon(1e-6));
  }
  CHECK(c.pressure(1.0) == Approx(0.1));
  CHECK(c.pressure(0.6 + 1e-12) == Approx(c.pressure(0.6 - 1e-12)).epsilon(1e-9));
  CHECK(c.linear_pressure(0.0) == Approx(0.1 + 0.01 * g * 0.4 + 1.0 * g * 0.6));
}

TEST_CASE("bad input names the key and what was expected", "[input]") {
  CHECK_THAT(input_error({"resoluton=20"}), Catch::Contains("resoluton: unknown key"));
  CHECK_THAT(input_error({"resolution=-5"}), Catch::Contains("resolution: expected an integer >= 4"));
  CHECK_THAT(input_error({"resolution=ten"}), Catch::Contains("resolution: expected an integer"));
  CHECK_THAT(input_error({"density_ratio=2"}), Catch::Contains("density_ratio: expected a number > 0"));
  CHECK_THAT(input_error({"formulation=sph"}),
             Catch::Contains("formulation: expected one of colagrossi_landrini, monaghan") && Catch::Contains("got 'sph'"));
  CHECK_THAT(input_error({"width=0.33"}), Catch::Contains("width: expected a multiple"));
  CHECK_THAT(input_error({"t_end=true"}), Catch::Contains("t_end: expected a number"));
  CHECK(input_error({"resolution=24", "formulation=monaghan"}).empty());
}

TEST_CASE("a particle slightly beyond a mirror wall is reflected; a deep crossing is reported",
          "[boundaries]") {
  Boundaries<2> b;
  b.domain = {Vec2{{0.0, 0.0}}, Vec2{{1.0, 1.0}}};
  b.side[0] = {SideKind::FreeSlip, SideKind::FreeSlip};
  b.side[1] = {SideKind::NoSlip, SideKind::NoSlip};
  Particles<2> p;
  p.add(Vec2{{-0.01, 0.5}}, Vec2{{-1.0, 0.3}}, 1.0, 1.0, 0);  // beyond x = 0 by 0.01
  p.add(Vec2{{0.5, 1.02}}, Vec2{{0.2, 2.0}}, 1.0, 1.0, 0);    // beyond y = 1 by 0.02
  p.add(Vec2{{0.5, 0.5}}, Vec2{{0.2, 2.0}}, 1.0, 1.0, 0);     // inside
  const WallReflection r = reflect_through_walls(p, b, 0.05);
  CHECK(r.reflected == 2);
  CHECK(r.deepest == Approx(0.02));
  CHECK(!r.too_deep());
  CHECK(p.position[0] == Vec2{{0.01, 0.5}});
  CHECK(p.velocity[0] == Vec2{{1.0, 0.3}});
  CHECK(p.position[1][1] == Approx(0.98));
  CHECK(p.velocity[1] == Vec2{{0.2, -2.0}});
  CHECK(p.position[2] == Vec2{{0.5, 0.5}});
  p.position[2] = Vec2{{0.5, -0.2}};
  const WallReflection deep = reflect_through_walls(p, b, 0.05);
  CHECK(deep.too_deep());
  CHECK(deep.offender == 2);
}

TEST_CASE("the start damping multiplies every velocity by exp(-20 dt / T) until T", "[solver]") {
  // A uniform translation of a periodic lattice at one pressure feels no force (u_ij = 0, the
  // pressure's lattice sums cancel), so the damping alone changes it: after the steps up to
  // T the velocity is v0 exp(-20 t / T), t the time reached, and it stays there after T.
  // Rounding only (a few hundred products, the lattice sums' 1e-16): 1e-12 of v0.
  for (const std::string integrator : {"verlet", "verlet_leapfrog"}) {
    INFO(integrator);
    const int n = 12;
    Case<2> c = test::periodic_two_phase_box(1.0, 0.0, 1, "colagrossi_landrini", n);
    const double dx = c.physics.dx;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        c.particles.position[j * n + i] = Vec2{{(i + 0.5) * dx, (j + 0.5) * dx}};
        c.particles.velocity[j * n + i] = Vec2{{0.3, -0.1}};
      }
    c.physics.integrator = integrator;
    c.physics.start_damping_time = 0.02;
    Solver<2> s(std::move(c));
    double damped_to = 0.0;  // the end of the last step that ended at or before T: damped
    for (int k = 0; k < 400 && s.time() < 0.05; ++k) {
      REQUIRE(s.step(1e9));
      if (s.time() <= 0.02) damped_to = s.time();
    }
    REQUIRE(damped_to > 0.01);  // several damped steps (dt = cfl h / c = 2.9e-3)
    const double factor = std::exp(-20.0 * damped_to / 0.02);
    for (std::size_t k = 0; k < s.particles().fluid_count; ++k) {
      CHECK(s.particles().velocity[k][0] == Approx(0.3 * factor).margin(1e-12 * 0.3));
      CHECK(s.particles().velocity[k][1] == Approx(-0.1 * factor).margin(1e-12 * 0.3));
    }
  }
}

TEST_CASE("dummy walls hold a layer at rest, sliding or sheared along them", "[walls]") {
  // The channel of the poiseuille scene (periodic x, dummy walls below and above, H/dx =
  // 20), turned into a column under gravity: no viscosity, free-slip walls, the hydrostatic
  // density. The bottom row starts 0.5 dx above the floor. If the whole column took up its
  // density deviation rho g H / c^2 = 1% (c = 10) as one compression, the bottom row would
  // move by 0.01 dx; a wall that fails to hold it lets it sink further (the dam break's
  // bottom row, with dummy walls alone, fell by 0.19 dx by t* = 0.6: dam_break.md).
  const Scene* scene = find_scene("poiseuille");
  REQUIRE(scene);
  for (const int flow : {0, 1, 2}) {  // at rest, u = (1, 0), u = (2 y, 0)
    for (const std::string divergence : {"reflected", "wall"}) {
      INFO("flow " << flow << ", wall_divergence_velocity " << divergence);
      const ParameterSet p =
          resolve_scene_input(*scene, Overrides{{"resolution", std::int64_t{20}},
                                                {"depth_heavy", 0.95},
                                                {"artificial_viscosity_alpha", 0.02},
                                                {"wall_divergence_velocity", divergence}});
      Case<2> c = build_validated(*scene, p).initial;
      c.physics.gravity = Vec2{{0.0, -1.0}};
      for (Phase& phase : c.physics.phases) phase.kinematic_viscosity = 0.0;
      for (auto& no_slip : c.walls.no_slip) no_slip = 0;
      Particles<2>& q = c.particles;
      const double dx = c.physics.dx;
      std::vector<std::uint32_t> bottom;
      for (std::size_t i = 0; i < q.fluid_count; ++i) {
        const double y = q.position[i][1];
        q.density[i] = c.physics.phases[q.phase[i]].eos.density(1.0 - y);
        q.mass[i] = q.density[i] * dx * dx;
        q.velocity[i] = Vec2{{flow == 1 ? 1.0 : flow == 2 ? 2.0 * y : 0.0, 0.0}};
        if (y < dx) bottom.push_back(q.id[i]);
      }
      REQUIRE(bottom.size() == 20);
      Solver<2> s(std::move(c));
      while (s.time() < 2.0) REQUIRE(s.step(1e9));
      double height = 0.0;
      for (std::size_t i = 0; i < s.particles().fluid_count; ++i)
        if (std::find(bottom.begin(), bottom.end(), s.particles().id[i]) != bottom.end())
          height += s.particles().position[i][1] / bottom.size();
      CHECK(std::abs(height - 0.5 * dx) <= 0.01 * dx);
    }
  }
}
