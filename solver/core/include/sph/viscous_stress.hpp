#pragma once
// The rest of the Newtonian viscous stress, for `viscous_stress = full`.
//
// The pair viscosities (terms/viscosity.hpp, Morris et al. 1997; Hu & Adams 2006)
// discretise div(mu grad u). The Newtonian force of an incompressible fluid is
// div(mu (grad u + grad u^T)); the two differ by
//   div(mu grad u^T) = (grad u)^T grad mu + mu grad(div u),
// which is zero where mu is uniform and the flow solenoidal, but not at an
// interface where mu jumps and the velocity normal to it varies along it (a
// moving bubble; a layered shear flow does not see it). This term adds the
// divergence of
//   S = mu (grad u^T - (div u) I),   div S = (grad u)^T grad mu - (div u) grad mu,
// the missing part without mu grad(div u): S is divergence-free wherever mu is
// uniform, so in the bulk of a phase the term is zero in the continuum and the
// weakly compressible noise in div u does not enter.
//
// Pass 1, the renormalised velocity gradient (all neighbours: u is continuous),
//   G_i = M_i^-1 B_i,  M_i = sum_j V_j x_ji (x) grad W_ij,  B_i = sum_j V_j grad W_ij (x) u_ji,
// G_ab = d_a u_b, exact for a linear field; where M_i is singular, G_i = B_i.
// Pass 2, momentum-conserving (antisymmetric pairs), in the sum form eq. 11 gives p,
//   a_i += (1/rho_i) sum_j V_j mu_ij (s_i + s_j)^T grad W_ij,   s = G^T - (div u) I,
// V_j = m_j / rho_j in every formulation (our choice: the volumes of eq. 10), and the pair
// viscosity mu_ij = 2 mu_i mu_j / (mu_i + mu_j) the Morris term uses (terms/viscosity.hpp).
// The harmonic mean matters: with (S_i + S_j) a light particle next to a heavy one would feel
// mu_heavy / rho_light = 10, 100 times the larger kinematic viscosity in Hysing's case 2, beyond the
// viscous time-step limit; mu_ij <= 2 min(mu_i, mu_j) keeps it within twice its own. Within a
// phase mu_ij = mu; across a jump the force still sums to the continuum's (unit test). Mirror particles take
// their source's gradient transformed as their velocity is (boundaries.hpp: the
// momentum pass's image velocity). Dummy wall particles (dummy_walls.hpp) take the
// Shepard average of their fluid and mirror neighbours' G, as their velocity is the
// fluid's extrapolated: the gradient continued through the wall to zeroth order (our
// choice; for the odd no-slip continuation of a shear flow it is the exact one), with the
// copy's own phase viscosity.

#include <memory>
#include <vector>

#include "sph/boundaries.hpp"
#include "sph/dummy_walls.hpp"
#include "sph/physics.hpp"
#include "sph/rates.hpp"

namespace sph {

template <int D>
class ViscousStressTerm {
 public:
  virtual ~ViscousStressTerm() = default;
  // Adds div S / rho to out.acceleration of the fluid particles.
  virtual void add(const NeighbourContext<D>& context, const GhostGenerator<D>& ghosts,
                   const DummyWalls<D>& walls, Rates<D>& out) = 0;
  virtual std::size_t bytes() const = 0;
};

// nullptr unless `viscous_stress = full` and some phase is viscous: then it costs nothing.
template <int D>
std::unique_ptr<ViscousStressTerm<D>> make_viscous_stress_term(const PhysicsConfig<D>& config);

}  // namespace sph
