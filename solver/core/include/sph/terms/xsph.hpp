#pragma once
// The seed paper's XSPH velocity correction (its p. 2):
//   u~_i = u_i + eps/2 sum_j m_j/rhobar_ij (u_j - u_i) W_ij = u_i + eps sum_j m_j/(rho_i+rho_j) (u_j - u_i) W_ij
// over the neighbours a filter admits: all (Monaghan) or the particle's own phase
// (Colagrossi-Landrini, so that the light phase is not dragged by the heavy one).

#include "sph/terms/pair.hpp"
#include "sph/terms/weighting.hpp"

namespace sph::terms {

struct AllNeighbours {
  template <class T, class S>
  static double admit(const T&, const S&) {
    return 1.0;
  }
  static constexpr bool filters = false;
};

struct SamePhaseNeighbours {
  template <class T, class S>
  static double admit(const T& i, const S& j) {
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
  template <class T, class S>
  double pair(const T& i, const S& j, double W) const {
    double factor = source_mass<Weighting>(j) / (i.rho + j.rho) * W;
    if constexpr (Filter::filters) factor *= Filter::admit(i, j);
    return factor;
  }
  double finish(double sum) const { return epsilon * sum; }
};

}  // namespace sph::terms
