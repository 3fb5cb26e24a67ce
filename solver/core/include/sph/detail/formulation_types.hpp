#pragma once
// A formulation type's members (formulations/formulation.hpp), with the defaults of the
// optional ones, in one place for the pair loop and the registry entry.

#include "sph/terms/viscosity.hpp"

namespace sph::detail {

// A formulation's members, with the defaults of the optional ones (formulations/formulation.hpp).
template <class F, class Default>
struct viscosity_of {
  using type = Default;
};
template <class F, class Default>
requires requires {
  typename F::Viscosity;
}
struct viscosity_of<F, Default> {
  using type = typename F::Viscosity;
};

template <class F>
struct FormulationTypes {
  // The operator volumes ignore the density (m_j/rho_j = dx^2 on the verification sets, or
  // 1/sigma): the formulation's interface errors are the same at every density ratio.
  static constexpr bool operators_density_ratio_independent = [] {
    if constexpr (requires { F::operators_density_ratio_independent; })
      return F::operators_density_ratio_independent;
    else
      return false;
  }();
  using Weighting = typename F::Weighting;
  using Density = typename F::Density;
  using Pressure = typename F::Pressure;
  using XsphFilter = typename F::XsphFilter;
  using Viscosity = typename viscosity_of<F, terms::LaminarViscosity<Weighting>>::type;
  static constexpr bool number_density = Weighting::uses_number_density;
  static constexpr bool summation = Density::summation;
  static constexpr bool light_phase_transport_velocity = [] {
    if constexpr (requires { F::light_phase_transport_velocity; })
      return F::light_phase_transport_velocity;
    else
      return false;
  }();
};

}  // namespace sph::detail
