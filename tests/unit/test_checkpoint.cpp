// Checkpoints: a solver restored from its state continues bitwise like the one
// that wrote it; a truncated or damaged state is an error, never a crash.

#include <catch2/catch.hpp>
#include <cstring>

#include "sph/checkpoint.hpp"
#include "sph/run.hpp"

using namespace sph;

namespace {

BuiltScene build(const std::string& scene, const std::vector<std::string>& sets) {
  std::map<std::string, RawValue> input;
  for (const auto& s : sets) {
    auto [k, v] = parse_override(s);
    input[k] = v;
  }
  const Scene& sc = *find_scene(scene);
  return sc.build(resolve_scene_input(sc, input));
}

template <class T>
bool same(const std::vector<T>& a, const std::vector<T>& b, std::size_t n) {
  return a.size() >= n && b.size() >= n && std::memcmp(a.data(), b.data(), n * sizeof(T)) == 0;
}

void check_same(const Solver<2>& a, const Solver<2>& b) {
  const auto &p = a.particles(), &q = b.particles();
  const std::size_t n = p.fluid_count;
  REQUIRE(q.fluid_count == n);
  CHECK(same(p.position, q.position, n));
  CHECK(same(p.velocity, q.velocity, n));
  CHECK(same(p.density, q.density, n));
  CHECK(same(p.pressure, q.pressure, n));
  CHECK(same(p.mass, q.mass, n));
  CHECK(same(p.id, q.id, n));
  CHECK(a.time() == b.time());
  CHECK(a.step_count() == b.step_count());
  CHECK(a.stable_time_step() == b.stable_time_step());
  CHECK(a.evaluations() == b.evaluations());
  CHECK(a.pair_interactions() == b.pair_interactions());
  CHECK(a.neighbour_rebuilds() == b.neighbour_rebuilds());
  CHECK(a.wall_reflections() == b.wall_reflections());
  CHECK(a.peak_particle_count() == b.peak_particle_count());
  CHECK(a.limit_counts() == b.limit_counts());
}

}  // namespace

TEST_CASE("a restored solver continues bitwise like the one that wrote the state", "[checkpoint]") {
  struct Case {
    std::string scene;
    std::vector<std::string> sets;
  };
  const std::vector<Case> cases = {
      {"hydrostatic",
       {"resolution=12", "integrator=verlet", "xsph_epsilon=0.5", "density_reinit_interval=7"}},
      {"hydrostatic", {"resolution=12", "integrator=rk4", "walls=no_slip", "formulation=monaghan"}},
      {"interfacial_wave",
       {"resolution=18", "integrator=predictor_corrector", "surface_tension=0.01"}},
      {"static_drop",
       {"resolution=5", "surface_tension=1", "surface_tension_model=cohesion", "walls=free_slip"}},
      // The state the other formulations add: masses set from a summed density, number
      // densities, the light phase's shift; and the density diffusion term.
      {"rising_bubble", {"resolution=4", "formulation=hu_adams", "density_ratio=0.1"}},
      {"rising_bubble", {"resolution=4", "formulation=grenier", "integrator=rk4"}},
      {"rising_bubble", {"resolution=4", "formulation=rezavand_riemann", "density_ratio=0.1"}},
      {"hydrostatic", {"resolution=12", "density_diffusion=0.1", "integrator=predictor_corrector"}},
      // The two-step Verlet's previous state, through reorders and re-initialisations.
      {"hydrostatic",
       {"resolution=12", "integrator=verlet_leapfrog", "density_reinit_interval=7",
        "xsph_epsilon=0.5"}},
      {"hydrostatic", {"resolution=12", "integrator=verlet_leapfrog", "density_reinit_interval=0"}},
  };
  for (const Case& c : cases) {
    INFO(c.scene << " " << c.sets.front() << " " << c.sets[1]);
    BuiltScene first = build(c.scene, c.sets);
    first.initial.particles.velocity[3] =
        Vec2{{0.2, -0.1}};  // something that moves particles apart
    Solver<2> original(first.initial);
    // Far enough that the list was rebuilt and the particles reordered.
    while (original.neighbour_rebuilds() < 2 && original.step_count() < 300)
      REQUIRE(original.step(1e9));
    StateWriter w;
    original.write_state(w);
    const std::string state = w.take();

    BuiltScene second = build(c.scene, c.sets);
    StateReader r(state);
    Solver<2> restored(std::move(second.initial), r);
    CHECK(r.remaining() == 0);
    check_same(restored, original);
    for (int k = 0; k < 30; ++k) {
      REQUIRE(original.step(1e9));
      REQUIRE(restored.step(1e9));
    }
    check_same(restored, original);
  }
}

TEST_CASE("a truncated or damaged state is a CheckpointError, never a crash", "[checkpoint]") {
  BuiltScene built = build("hydrostatic", {"resolution=8"});
  Solver<2> solver(built.initial);
  for (int k = 0; k < 5; ++k) solver.step(1e9);
  StateWriter w;
  solver.write_state(w);
  const std::string state = w.take();
  int refused = 0;
  // Every prefix, and every 7th byte flipped: a cut or a bad length fails a check.
  for (std::size_t n = 0; n < state.size(); n += 1 + n / 64) {
    BuiltScene b = build("hydrostatic", {"resolution=8"});
    StateReader r(std::string_view(state).substr(0, n));
    try {
      Solver<2> s(std::move(b.initial), r);
    } catch (const CheckpointError&) {
      ++refused;
      continue;
    }
    FAIL("a prefix of " << n << " of " << state.size() << " bytes was accepted");
  }
  CHECK(refused > 0);
  // The section tag's length and text, the particle count, the first list's length.
  for (std::size_t at : {0, 7, 8, 13, 14, 21, 22, 29}) {
    std::string damaged = state;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x5a);
    BuiltScene b = build("hydrostatic", {"resolution=8"});
    StateReader r(damaged);
    // The header's count, a tag or a length: refused. (Damage in the values is
    // caught by the file's checksum, run.cpp.)
    CHECK_THROWS_AS(Solver<2>(std::move(b.initial), r), CheckpointError);
  }
}

TEST_CASE("a state of another case is refused", "[checkpoint]") {
  BuiltScene a = build("hydrostatic", {"resolution=8"});
  Solver<2> solver(a.initial);
  StateWriter w;
  solver.write_state(w);
  BuiltScene b = build("hydrostatic", {"resolution=10"});
  StateReader r(w.bytes());
  CHECK_THROWS_WITH(Solver<2>(std::move(b.initial), r), Catch::Contains("particles"));
}
