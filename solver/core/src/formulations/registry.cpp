// The formulation registry: the built-in formulations, one line each, and the
// ones registered at run time (tests).

#include <fmt/format.h>

#include <stdexcept>

#include "sph/detail/formulation_entry.hpp"
#include "sph/formulations/colagrossi_landrini.hpp"
#include "sph/formulations/grenier.hpp"
#include "sph/formulations/hu_adams.hpp"
#include "sph/formulations/monaghan.hpp"
#include "sph/formulations/rezavand_riemann.hpp"

namespace sph {
namespace {

std::vector<FormulationEntry>& registry() {
  static std::vector<FormulationEntry> all = {
      detail::formulation_entry<formulations::ColagrossiLandrini>(),
      detail::formulation_entry<formulations::Monaghan>(),
      detail::formulation_entry<formulations::HuAdams>(),
      detail::formulation_entry<formulations::Grenier>(),
      detail::formulation_entry<formulations::RezavandRiemann>(),
  };
  return all;
}

}  // namespace

const std::vector<FormulationEntry>& all_formulations() { return registry(); }

std::vector<std::string> formulation_names() {
  std::vector<std::string> names;
  for (const auto& f : registry()) names.emplace_back(f.info.name);
  return names;
}

const FormulationEntry* find_formulation(std::string_view name) {
  for (const auto& f : registry())
    if (f.info.name == name) return &f;
  return nullptr;
}

const FormulationEntry& formulation(std::string_view name) {
  if (const FormulationEntry* f = find_formulation(name)) return *f;
  throw std::invalid_argument(fmt::format("formulation: unknown '{}' (expected one of {})", name,
                                          fmt::join(formulation_names(), ", ")));
}

void register_formulation(FormulationEntry entry) {
  if (find_formulation(entry.info.name))
    throw std::invalid_argument(fmt::format("formulation: '{}' is registered twice", entry.info.name));
  registry().push_back(entry);
}

}  // namespace sph

namespace sph {

std::unique_ptr<PairForces<2>> make_pair_forces(const PhysicsConfig<2>& config) {
  return formulation(config.formulation).make_pair_forces(config);
}

}  // namespace sph
