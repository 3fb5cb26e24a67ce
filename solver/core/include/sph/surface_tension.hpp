#pragma once
// Physical surface tension sigma between phase 0 and the others (force per unit
// length in 2D), added to the acceleration after the pair loop. Two models:
//
// csf — continuum surface stress (Lafaurie et al. 1994) in the conservative SPH
//   form of Hu & Adams (2006, J. Comput. Phys. 213), the form Adami, Hu & Adams
//   (2010, J. Comput. Phys. 229) start from. Pass 1, the colour gradient
//   (c = 1 in phase 0, 0 elsewhere):
//     n_i = sum_j (c_j - c_i) V_j grad W_ij                (zero away from the interface)
//   Pass 2, with the capillary stress T = sigma (|n| I - n n^T / |n|) (the
//   projector on the interface, times the surface delta |n|):
//     a_i += -scale(rho_i) sum_j w_j (T~_i + T~_j) . grad W_ij
//   with the formulation's weight w, pressure term T~ (T or T/rho^2) and scale,
//   exactly as eqs. 8 / 11 treat -p I: a_i ~ (1/rho) div T = -(sigma kappa/rho) n delta.
//   Pair forces are antisymmetric (momentum is conserved); on a flat lattice
//   interface the force vanishes; across a circle of radius R the pressure
//   jumps by sigma/R.
//
// cohesion — the van der Waals attraction of Nugent & Posch (2000, Phys. Rev. E
//   62, 4968): an attractive pressure -a rho^2 evaluated with a smoothing length
//   H = 2h, which in their momentum equation gives the pair attraction
//     a_i += 2 a_k sum_{j in phase k} m_j grad W(r_ij, H)    (phase k of i)
//   Here only pairs of the same phase attract (the interface is where partners
//   are missing), and a_k = K / rho0_k^2 so that the cohesive pressure -K is the
//   same in both phases (no bulk pressure jump across a flat interface). The
//   surface energy of a sharp flat interface in the continuum limit is
//     sigma = K M1,   M1 = int |x.e| W(|x|, H) dA = 4 int_0^{2H} r^2 W(r, H) dr (2D),
//   so K = sigma / M1 is set from the requested sigma. On particles the effective
//   sigma differs from this estimate (measured by the static_drop scene).

#include <memory>

#include "sph/boundaries.hpp"
#include "sph/rates.hpp"

namespace sph {

template <int D>
class SurfaceTension {
 public:
  virtual ~SurfaceTension() = default;
  // Adds the surface force to out.acceleration of the fluid particles; the
  // mirror particles take the colour gradient of their source, reflected.
  virtual void add(const NeighbourContext<D>& context, const GhostGenerator<D>& ghosts,
                   Rates<D>& out) = 0;
  // The colour gradient n of every particle (fluid then mirror) of the last add(); csf only.
  virtual const std::vector<Vec<D>>& colour_gradient() const = 0;
  virtual std::size_t bytes() const = 0;
};

// nullptr when sigma = 0: then the term costs nothing.
template <int D>
std::unique_ptr<SurfaceTension<D>> make_surface_tension(const PhysicsConfig<D>& config);

// M1 of the cohesion model for the configuration's kernel with smoothing length H (D = 2).
double cohesion_first_moment(KernelKind kernel, double H);

}  // namespace sph
