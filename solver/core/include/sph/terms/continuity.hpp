#pragma once
// The density channel: d rho_i/dt = finish(i, sum_j pair(i, j)).
//   Continuity               eqs. 6 / 10 of the seed paper
//   NumberDensityContinuity  Grenier et al. 2009 as GPUSPH has it (the volume's continuity)
//   SummationDensity         Hu & Adams 2006: rho = m sigma is summed, not integrated; the
//                            channel reports d(m sigma)/dt
//   RiemannContinuity        Rezavand, Zhang & Hu 2020 (in terms/riemann.hpp)
// A density term whose `summation` is true is never integrated (integrators/integrator.hpp).

#include "sph/terms/pair.hpp"

namespace sph::terms {

template <class Weighting>
struct Continuity {
  static constexpr Channel channel = Channel::Density;
  static constexpr Part part = Part::Continuity;
  static constexpr bool summation = false;

  template <class T, class S>
  double pair(const T&, const S& j, double ud, double /*r*/, double grad) const {
    return j.w * ud * grad;
  }
  template <class T>
  double finish(const T& i, double sum) const {
    return Weighting::finish_density_rate(sum, i.rho);
  }
};

// d rho_i/dt = rho_i V_i sum_j u_ij . grad W_ij,  V_i = 1/sigma_i: the continuity equation of the
// particle volume omega_i = m_i/rho_i, d ln omega_i/dt = -(1/sigma_i) sum_j u_ij . grad W_ij
// (GPUSPH's SPH_GRENIER integrates exactly this volume; see docs/theory.md).
struct NumberDensityContinuity {
  static constexpr Channel channel = Channel::Density;
  static constexpr Part part = Part::Continuity;
  static constexpr bool summation = false;

  template <class T, class S>
  double pair(const T&, const S&, double ud, double /*r*/, double grad) const {
    return ud * grad;
  }
  template <class T>
  double finish(const T& i, double sum) const {
    return i.rho * i.w * sum;
  }
};

// Hu & Adams 2006: rho_i = m_i sigma_i, sigma_i = sum_j W_ij, set by the number-density pass
// before every evaluation. The channel holds its time derivative
//   d(m_i sigma_i)/dt = m_i sum_j u_ij . grad W_ij
// for diagnostics and the operator verification; the integrators do not integrate it.
struct SummationDensity {
  static constexpr Channel channel = Channel::Density;
  static constexpr Part part = Part::Continuity;
  static constexpr bool summation = true;

  template <class T, class S>
  double pair(const T&, const S&, double ud, double /*r*/, double grad) const {
    return ud * grad;
  }
  template <class T>
  double finish(const T& i, double sum) const {
    return i.m * sum;
  }
};

}  // namespace sph::terms
