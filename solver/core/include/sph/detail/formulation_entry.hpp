#pragma once
// Turns a formulation type into its registry entry. The pair loops themselves
// are instantiated per (formulation, kernel) elsewhere (generated translation
// units, solver/core/CMakeLists.txt), so this header only declares them; a
// file that defines a formulation of its own (a test, say) includes
// detail/pair_loop.hpp as well, and the loops are instantiated there.

#include <memory>
#include <stdexcept>
#include <string>

#include "sph/detail/csf.hpp"
#include "sph/detail/formulation_types.hpp"
#include "sph/formulations/formulation.hpp"
#include "sph/kernel.hpp"
#include "sph/rates.hpp"

namespace sph::detail {

// Defined in detail/pair_loop.hpp.
template <class Formulation, class Kernel>
std::unique_ptr<PairForces<2>> pair_loop_for(const PhysicsConfig<2>& config);

// Only the kernels built into this binary are instantiated (kernels_built.hpp).
template <class Formulation>
std::unique_ptr<PairForces<2>> make_pair_forces_of(const PhysicsConfig<2>& config) {
  return with_kernel(config.kernel, [&](auto kernel) -> std::unique_ptr<PairForces<2>> {
    using K = decltype(kernel);
    if constexpr (kernel_built(K::name))
      return pair_loop_for<Formulation, K>(config);
    else
      throw std::invalid_argument("kernel: " + kernel_not_built_message(K::name));
  });
}

template <class Formulation>
std::unique_ptr<SurfaceTension<2>> make_csf_of(const PhysicsConfig<2>& config) {
  return with_kernel(config.kernel, [&](auto kernel) -> std::unique_ptr<SurfaceTension<2>> {
    using K = decltype(kernel);
    if constexpr (kernel_built(K::name))
      return std::make_unique<Csf<2, K, typename Formulation::Weighting>>(config);
    else
      throw std::invalid_argument("kernel: " + kernel_not_built_message(K::name));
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
