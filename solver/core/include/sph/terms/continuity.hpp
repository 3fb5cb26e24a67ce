#pragma once
// Continuity: d rho_i/dt = finish(rho_i, sum_j w_j u_ij . grad W_ij)   (eqs. 6 / 10)

#include "sph/terms/pair.hpp"

namespace sph::terms {

template <class Weighting>
struct Continuity {
  static constexpr Channel channel = Channel::Density;
  static constexpr Part part = Part::Continuity;

  template <int D>
  double pair(const Source<D>& j, double ud, double grad) const {
    return j.w * ud * grad;
  }
  template <int D>
  double finish(const Target<D>& i, double sum) const {
    return Weighting::finish_density_rate(sum, i.rho);
  }
};

}  // namespace sph::terms
