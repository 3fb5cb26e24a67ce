#pragma once
// The right-hand side: density rate, acceleration and XSPH velocity of every
// fluid particle, from the particles (fluid + ghosts, pressure filled in) and
// the neighbour list of the fluid particles.

#include <cstdint>
#include <memory>
#include <vector>

#include "sph/memory_use.hpp"
#include "sph/neighbour_list.hpp"
#include "sph/particles.hpp"
#include "sph/physics.hpp"

namespace sph {

template <int D>
struct Rates {
  std::vector<Vec<D>> acceleration;
  std::vector<double> density_rate;
  std::vector<Vec<D>> xsph_velocity;  // empty unless XSPH is on
  std::uint64_t pair_count = 0;       // neighbour pairs (i, j) within the support, this evaluation

  void resize(std::size_t n, bool xsph) {
    acceleration.resize(n);
    density_rate.resize(n);
    xsph_velocity.resize(xsph ? n : 0);
  }
};

// Separation x_i - x_j of a list entry of i (periodic image shift applied).
template <int D, bool Periodic>
Vec<D> separation(const Particles<D>& p, const NeighbourList<D>& list, std::size_t i,
                  std::uint32_t entry) {
  Vec<D> d = p.position[i] - p.position[NeighbourList<D>::index(entry)];
  if constexpr (Periodic) d -= list.shifts()[NeighbourList<D>::code(entry)];
  return d;
}

template <int D>
class GhostGenerator;

// What the pair loop reads, in one place.
template <int D>
struct NeighbourContext {
  const Particles<D>& particles;
  const NeighbourList<D>& neighbours;
  // The mirror particles' generator (null: the sources beyond fluid_count are not mirror
  // images, e.g. the frame of a verification set), for the pre-passes that mirror a field.
  const GhostGenerator<D>* ghosts = nullptr;
  // sigma_i = sum_j W_ij of every particle (fluid, then mirror), for the formulations that
  // weight by the number density (FormulationTraits::number_density); null otherwise.
  const double* number_density = nullptr;
};

// Which part of the right-hand side a pass computes: the Verlet scheme needs
// the acceleration and the density rate at different states.
enum class RatePart {
  All,         // acceleration, density rate, XSPH velocity
  Momentum,    // acceleration only (pressure, viscosities, gravity)
  Continuity,  // density rate and XSPH velocity only
};

template <int D>
class PairForces {
 public:
  virtual ~PairForces() = default;
  // Bytes of the loops' own arrays (the gathered source records, the pre-passes' fields).
  virtual std::size_t bytes() const = 0;
  // Overwrites the part of `out` that `part` names, for the fluid particles.
  virtual void evaluate(const NeighbourContext<D>& context, Rates<D>& out, RatePart part) = 0;
  // The number density sigma_i = sum_j W_ij (self included, every phase and mirror) of the
  // fluid particles, into sigma[0, fluid_count): the pass that precedes the loop of the
  // formulations with FormulationTraits::number_density.
  virtual void number_density(const NeighbourContext<D>& context, std::vector<double>& sigma) = 0;
  // The transport-velocity position shift of the light phase (Rezavand et al. 2020) for a
  // step dt, into shift[0, fluid_count) (zero elsewhere); FormulationTraits::
  // light_phase_transport_velocity. Returns false (and leaves shift alone) for other formulations.
  virtual bool light_phase_shift(const NeighbourContext<D>& context, double dt,
                                 std::vector<Vec<D>>& shift) = 0;
  // Wall seconds spent gathering the source records, summed over the evaluations.
  virtual double gather_seconds() const = 0;
};

// The pair loop of the configuration's formulation (from the registry), kernel
// and enabled terms: the only place where those options are branched on.
std::unique_ptr<PairForces<2>> make_pair_forces(const PhysicsConfig<2>& config);

// Density re-initialisation over neighbours of the same phase (ghosts included):
// Shepard:  rho_i = sum_j m_j W_ij / sum_j V_j W_ij
// MLS (first order, Colagrossi & Landrini 2003): rho_i = sum_j m_j W^MLS_ij,
//   W^MLS_ij = [beta0 + beta.(x_i - x_j)] W_ij, with A beta = e_1,
//   A = sum_j W_ij V_j (1, x_i - x_j)^T (1, x_i - x_j); falls back to Shepard where A is singular.
template <int D>
void reinitialise_density(const PhysicsConfig<D>& config, const NeighbourContext<D>& context,
                          std::vector<double>& density_out);

}  // namespace sph
