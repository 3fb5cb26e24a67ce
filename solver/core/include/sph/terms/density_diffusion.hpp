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
