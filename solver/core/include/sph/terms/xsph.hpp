#pragma once
// The seed paper's XSPH velocity correction (its p. 2):
//   u~_i = u_i + eps/2 sum_j m_j/rhobar_ij (u_j - u_i) W_ij = u_i + eps sum_j m_j/(rho_i+rho_j) (u_j - u_i) W_ij
// over the neighbours a filter admits: all (Monaghan) or the particle's own phase
// (Colagrossi-Landrini, so that the light phase is not dragged by the heavy one).

#include "sph/terms/pair.hpp"

namespace sph::terms {

struct AllNeighbours {
  template <int D>
  static double admit(const Target<D>&, const Source<D>&) {
    return 1.0;
  }
  static constexpr bool filters = false;
};

struct SamePhaseNeighbours {
  template <int D>
  static double admit(const Target<D>& i, const Source<D>& j) {
    return j.phase == i.phase_real;
  }
  static constexpr bool filters = true;
};

template <class Weighting, class Filter>
struct Xsph {
  static constexpr Channel channel = Channel::Xsph;
  static constexpr Part part = Part::Continuity;
  double epsilon;

  // The coefficient of (u_j - u_i).
  template <int D>
  double pair(const Target<D>& i, const Source<D>& j, double W) const {
    double factor = Weighting::mass(j.w, j.rho) / (i.rho + j.rho) * W;
    if constexpr (Filter::filters) factor *= Filter::admit(i, j);
    return factor;
  }
  double finish(double sum) const { return epsilon * sum; }
};

}  // namespace sph::terms
