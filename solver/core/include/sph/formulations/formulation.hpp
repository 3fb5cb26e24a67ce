#pragma once
// Formulations are named compositions of pair terms (terms/*.hpp), each
// registered once (formulations/registry.cpp) with its name, a one-line
// description, the equations it implements and the reference. The registry is
// the only place that knows them: the scene schema's choices, `sph list`,
// summary.json, the unit tests and the studies all read it.
//
// A formulation type provides
//   static constexpr FormulationInfo info;
//   using Weighting   the per-particle fields w, P and the finishes (terms/weighting.hpp)
//   using Density     the continuity term (density channel), or a summation density
//                     (terms/continuity.hpp: then the integrators do not integrate rho)
//   using Pressure    the pressure-gradient term (pressure channel), from config
//   using XsphFilter  which neighbours XSPH averages over
// and optionally
//   using Viscosity   the laminar-viscosity term (default: Morris et al. 1997)
//   static constexpr bool light_phase_transport_velocity   a position shift of the light
//                     phase after each step (Rezavand et al. 2020; detail/pair_loop.hpp)
// and is turned into a registry entry by formulation_entry<F>() (detail/formulation_entry.hpp).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sph/physics.hpp"

namespace sph {

template <int D>
class PairForces;
template <int D>
class SurfaceTension;

struct FormulationInfo {
  std::string_view name;
  std::string_view description;  // one line
  std::string_view equations;    // paper and equation numbers
  std::string_view reference;
};

// What the operator weights see of a pair (target i, source j): masses, densities,
// number densities sigma = sum W and |p|.
struct OperatorPair {
  double m_i, rho_i, sigma_i, abs_p_i;
  double m_j, rho_j, sigma_j, abs_p_j;
};

// A formulation's operators on a frozen particle set (operator verification):
// see terms/weighting.hpp.
struct OperatorWeights {
  // V_ij of the divergence and of the gradient in the same form: -sum_j V_ij (f_j - f_i) grad W_ij.
  double (*volume)(const OperatorPair&) = nullptr;
  // The size of one pressure pair term times rho_i, for the rounding bound.
  double (*pressure_magnitude)(const OperatorPair&) = nullptr;
  // The volumes do not see the density (m_j/rho_j = dx^2 on the verification sets, or
  // 1/sigma): the interface errors are the same at every density ratio.
  bool density_ratio_independent = false;
};

// What the solver must do around the pair loop for a formulation.
struct FormulationTraits {
  bool number_density = false;        // a pass sigma_i = sum_j W_ij before the loop
  bool density_by_summation = false;  // rho_i = m_i sigma_i: the integrators do not integrate rho
  bool light_phase_transport_velocity = false;  // a position shift of the light phase per step
};

struct FormulationEntry {
  FormulationInfo info;
  OperatorWeights operators;
  FormulationTraits traits;
  std::unique_ptr<PairForces<2>> (*make_pair_forces)(const PhysicsConfig<2>&) = nullptr;
  // The continuum surface stress in the formulation's own form; nullptr if it has none.
  std::unique_ptr<SurfaceTension<2>> (*make_csf)(const PhysicsConfig<2>&) = nullptr;
};

// Every registered formulation, the built-in ones first, in registration order.
const std::vector<FormulationEntry>& all_formulations();
std::vector<std::string> formulation_names();
// nullptr when no formulation has that name.
const FormulationEntry* find_formulation(std::string_view name);
// The entry; std::invalid_argument "formulation: unknown 'x' (expected one of ...)" otherwise.
const FormulationEntry& formulation(std::string_view name);
// Adds a formulation (e.g. a test-only one); std::invalid_argument if the name is taken.
void register_formulation(FormulationEntry entry);

}  // namespace sph
