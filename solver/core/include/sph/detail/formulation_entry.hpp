#pragma once
// Turns a formulation type into its registry entry. The pair loops themselves
// are instantiated per (formulation, kernel) elsewhere (generated translation
// units, solver/core/CMakeLists.txt), so this header only declares them; a
// file that defines a formulation of its own (a test, say) includes
// detail/pair_loop.hpp as well, and the loops are instantiated there.

#include <memory>

#include "sph/detail/csf.hpp"
#include "sph/detail/formulation_types.hpp"
#include "sph/formulations/formulation.hpp"
#include "sph/kernel.hpp"
#include "sph/rates.hpp"

namespace sph::detail {

// Defined in detail/pair_loop.hpp.
template <class Formulation, class Kernel>
std::unique_ptr<PairForces<2>> pair_loop_for(const PhysicsConfig<2>& config);

template <class Formulation>
std::unique_ptr<PairForces<2>> make_pair_forces_of(const PhysicsConfig<2>& config) {
  return with_kernel(config.kernel, [&](auto kernel) {
    return pair_loop_for<Formulation, decltype(kernel)>(config);
  });
}

template <class Formulation>
std::unique_ptr<SurfaceTension<2>> make_csf_of(const PhysicsConfig<2>& config) {
  return with_kernel(config.kernel, [&](auto kernel) -> std::unique_ptr<SurfaceTension<2>> {
    return std::make_unique<Csf<2, decltype(kernel), typename Formulation::Weighting>>(config);
  });
}

template <class Formulation>
FormulationEntry formulation_entry() {
  using W = typename Formulation::Weighting;
  using Types = FormulationTypes<Formulation>;
  FormulationEntry entry;
  entry.info = Formulation::info;
  entry.operators = {&W::operator_volume, &W::pressure_magnitude,
                     Types::operators_density_ratio_independent};
  entry.traits = {Types::number_density, Types::summation, Types::light_phase_transport_velocity};
  entry.make_pair_forces = &make_pair_forces_of<Formulation>;
  entry.make_csf = &make_csf_of<Formulation>;
  return entry;
}

}  // namespace sph::detail
