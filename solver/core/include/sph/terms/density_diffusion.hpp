#pragma once
// delta-SPH density diffusion (Antuono, Colagrossi, Marrone & Molteni 2010, Comput. Phys.
// Commun. 181, 532; Antuono, Colagrossi & Marrone 2012, Comput. Phys. Commun. 183, 2570),
// restricted to each phase as multiphase delta-SPH does (a pair of two phases would move
// density across the interface and break rho = m/V in both):
//   D_i = delta h c_i sum_{j in the phase of i} psi_ij . grad W_ij V_j,   V_j = m_j/rho_j,
//   psi_ij = 2 (rho_j - rho_i) x_ji / |x_ij|^2 - (<grad rho>_i + <grad rho>_j)
// with the renormalised density gradient of the pre-pass (detail/pair_loop.hpp)
//   <grad rho>_i = L_i sum_{j in the phase} (rho_j - rho_i) grad W_ij V_j,
//   L_i = [sum_{j in the phase} x_ji (x) grad W_ij V_j]^-1,
// so psi vanishes on a linear density field (a hydrostatic column is not diffused).
// `density_diffusion_model` chooses what stands for <grad rho> (physics.hpp):
//   antuono             the renormalised gradient above (a pre-pass over the neighbours);
//   fourtakas           the phase's hydrostatic gradient rho0 g / c0^2: Fourtakas et al. 2019
//                       (Comput. Fluids 190, 346) subtract the hydrostatic density difference
//                       rho0 [(1 + rho0 g.x_ji / B)^(1/gamma) - 1] from rho_j - rho_i; to first
//                       order in rho0 g r / B (1e-3 to 1e-2 at c0 = 10 sqrt(g H)) that is
//                       (rho0 / c0^2) g.x_ji, this. Linearised, it keeps psi antisymmetric, so
//                       it moves no mass, and needs no power a pair (nor a pre-pass, nor a
//                       per-particle field: the pair loop takes the target phase's);
//   molteni_colagrossi  zero (Molteni & Colagrossi 2009, Comput. Phys. Commun. 180, 861): it
//                       diffuses the hydrostatic gradient too, ~2 delta rho0 g / c0 at a
//                       support the free surface or an interface cuts.
// With grad W_ij = grad x_ij:  psi_ij . grad W_ij = grad [2 (rho_i - rho_j) - (g_i + g_j) . x_ij]:
// no 1/r^2. psi_ij . grad W_ij is antisymmetric in i, j and c, h are the phase's, so
// sum_i V_i D_i = 0: the diffusion moves no mass (unit test).

#include "sph/terms/pair.hpp"

namespace sph::terms {

struct DensityDiffusion {
  static constexpr Channel channel = Channel::Density;
  static constexpr Part part = Part::Continuity;
  double delta_h;  // delta h

  // g_dot_x = (<grad rho>_i + <grad rho>_j) . x_ij
  template <class T, class S>
  double pair(const T& i, const S& j, double g_dot_x, double grad) const {
    const double same_phase = j.phase == i.phase_real;
    return same_phase * j.volume * grad * (2.0 * (i.rho - j.rho) - g_dot_x);
  }
  template <class T>
  double finish(const T& i, double sum) const {
    return delta_h * i.c * sum;
  }
};

}  // namespace sph::terms
