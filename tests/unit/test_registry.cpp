// Adding a formulation takes one registration: a test-only one, defined and
// registered here, is then offered by the scene schema, runs in the solver and
// is covered by the registry-wide tests (test_formulations.cpp).

#include <catch2/catch.hpp>

#include "sph/detail/formulation_entry.hpp"
#include "sph/detail/pair_loop.hpp"
#include "sph/run.hpp"
#include "sph/solver.hpp"
#include "sph/terms/continuity.hpp"
#include "sph/terms/pressure_gradient.hpp"
#include "sph/terms/weighting.hpp"
#include "sph/terms/xsph.hpp"

using namespace sph;

namespace {

// The seed paper's eqs. 10 and 11 with XSPH over all neighbours: a hybrid no
// paper proposes, so it exists only here.
struct TestOnlyHybrid {
  static constexpr FormulationInfo info{"test_only_hybrid", "eqs. 10-11 with XSPH over all neighbours",
                                        "seed paper eqs. 10, 11", "none (unit test)"};
  using Weighting = terms::VolumeWeighting;
  using Density = terms::Continuity<Weighting>;
  using Pressure = terms::PressureGradient<terms::SeparablePressure<Weighting>>;
  using XsphFilter = terms::AllNeighbours;
};

const bool registered = [] {
  register_formulation(detail::formulation_entry<TestOnlyHybrid>());
  return true;
}();

}  // namespace

TEST_CASE("a formulation registered once is everywhere", "[registry]") {
  REQUIRE(registered);
  const auto names = formulation_names();
  CHECK(std::find(names.begin(), names.end(), "test_only_hybrid") != names.end());

  // The scene schema offers it, and the resolved scene builds and runs with it.
  const Scene* scene = find_scene("hydrostatic");
  REQUIRE(scene);
  const ParameterSchema schema = scene->schema();
  const ParamSpec* spec = schema.find("formulation");
  REQUIRE(spec);
  CHECK(std::find(spec->choices.begin(), spec->choices.end(), "test_only_hybrid") != spec->choices.end());
  std::map<std::string, RawValue> input;
  for (const char* a : {"formulation=test_only_hybrid", "resolution=12", "t_end=0.05"}) {
    auto [k, v] = parse_override(a);
    input[k] = v;
  }
  const ParameterSet p = resolve_scene_input(*scene, input);
  BuiltScene built = scene->build(p);
  Solver<2> solver(std::move(built.initial));
  CHECK(solver.physics().formulation == "test_only_hybrid");
  CHECK(solver.step(1e9));
}

TEST_CASE("an unknown formulation is an input error, never a fallback", "[registry]") {
  CHECK_THROWS_WITH(formulation("no_such_formulation"),
                    Catch::Matchers::StartsWith("formulation: unknown 'no_such_formulation' (expected one of"));
  PhysicsConfig<2> c;
  c.formulation = "no_such_formulation";
  CHECK_THROWS_AS(make_pair_forces(c), std::invalid_argument);
  CHECK_THROWS_WITH(register_formulation(*find_formulation("monaghan")),
                    Catch::Matchers::Contains("registered twice"));
}

TEST_CASE("kernels and integrators are registries too", "[registry]") {
  for (const KernelInfo& k : kernels) CHECK(kernel_kind(k.name) == k.kind);
  CHECK_THROWS_WITH(kernel_kind("gaussian"), Catch::Matchers::StartsWith("kernel: unknown 'gaussian'"));
  for (const IntegratorInfo& i : integrators()) {
    CHECK(integrator(i.name).make() != nullptr);
    CHECK(i.evaluations_per_step >= 1);
  }
  CHECK_THROWS_WITH(integrator("euler"), Catch::Matchers::StartsWith("integrator: unknown 'euler'"));
}
