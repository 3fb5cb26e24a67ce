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
//   using Density     the continuity term (density channel)
//   using Pressure    the pressure-gradient term (pressure channel)
//   using XsphFilter  which neighbours XSPH averages over
// and is turned into a registry entry by formulation_entry<F>() (formulations/entry.hpp).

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

// A formulation's operators on a frozen particle set (operator verification):
// see terms/weighting.hpp.
struct OperatorWeights {
  double (*volume)(double m_j, double rho_j, double rho_i) = nullptr;
  double (*pressure_magnitude)(double abs_p_i, double rho_i, double abs_p_j, double m_j, double rho_j) = nullptr;
};

struct FormulationEntry {
  FormulationInfo info;
  OperatorWeights operators;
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
