#pragma once
// Pressure gradient: a_i = finish(rho_i, sum_j f_ij x_ij), f_ij from a
// pair-pressure rule (eqs. 8 / 11 are the separable rule).

#include "sph/terms/pair.hpp"

namespace sph::terms {

// f_ij = w_j (P_i + P_j) (dW/dr)/r, scaled by the weighting's pressure_scale(rho_i):
// eq. 8 (Monaghan) and eq. 11 (Colagrossi-Landrini).
template <class Weighting>
struct SeparablePressure {
  template <int D>
  static double pair(const Target<D>& i, const Source<D>& j, double grad) {
    return j.w * (i.P + j.P) * grad;
  }
  template <int D>
  static double scale(const Target<D>& i) {
    return Weighting::pressure_scale(i.rho);
  }
};

template <class Rule>
struct PressureGradient {
  static constexpr Channel channel = Channel::Pressure;
  static constexpr Part part = Part::Momentum;

  template <int D>
  double pair(const Target<D>& i, const Source<D>& j, double grad) const {
    return Rule::pair(i, j, grad);
  }
  template <int D>
  double scale(const Target<D>& i) const {
    return Rule::scale(i);
  }
};

}  // namespace sph::terms
