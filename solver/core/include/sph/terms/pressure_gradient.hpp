#pragma once
// Pressure gradient: a_i = scale(i) sum_j f_ij x_ij, f_ij from a pair-pressure rule:
//   SeparablePressure     w_j (P_i + P_j): eqs. 8 / 11 of the seed paper
//   HamiltonianPressure   p_i V_i^2 + p_j V_j^2 over m_i (Hu & Adams 2006)
//   GrenierPressure       the same plus the interface repulsion of Grenier et al. 2009
//   RiemannPressure       2 V_j P*_ij, the two-phase Riemann pressure (terms/riemann.hpp)
// A rule that has parameters is built from the configuration.

#include <cmath>
#include <type_traits>

#include "sph/physics.hpp"
#include "sph/terms/pair.hpp"

namespace sph::terms {

// f_ij = w_j (P_i + P_j) (dW/dr)/r, scaled by the weighting's pressure_scale(rho_i):
// eq. 8 (Monaghan) and eq. 11 (Colagrossi-Landrini).
template <class Weighting>
struct SeparablePressure {
  template <class T, class S>
  double pair(const T& i, const S& j, double /*ud*/, double /*r*/, double grad) const {
    return j.w * (i.P + j.P) * grad;
  }
  template <class T>
  double scale(const T& i) const {
    return Weighting::pressure_scale(i.rho);
  }
};

// Hu & Adams 2006 (and the Hamiltonian of Grenier et al. 2009): with V = 1/sigma the
// Lagrangian sum_i m_i (|u_i|^2/2 - e(rho_i)), rho_i = m_i / V_i, gives
//   m_i a_i = -sum_j (p_i V_i^2 + p_j V_j^2) grad W_ij
// (NumberDensityWeighting: w = V, P = p V, so p V^2 = w P). Antisymmetric: momentum is conserved.
struct HamiltonianPressure {
  template <class T, class S>
  double pair(const T& i, const S& j, double /*ud*/, double /*r*/, double grad) const {
    return (i.w * i.P + j.w * j.P) * grad;
  }
  template <class T>
  double scale(const T& i) const {
    return -1.0 / i.m;
  }
};

// Grenier et al. 2009: the Hamiltonian pressure plus, between particles of different
// phases only, a small repulsion eps (|p_i| V_i^2 + |p_j| V_j^2) (GPUSPH's
// apply_pseudo_surface_tension, there with eps = 0.05 by default), which keeps one fluid's
// particles from infiltrating the other. Symmetric in i, j: momentum is conserved.
struct GrenierPressure {
  double epsilon = 0.0;
  GrenierPressure() = default;
  explicit GrenierPressure(const PhysicsConfig<2>& c) : epsilon(c.interface_epsilon) {}

  template <class T, class S>
  double pair(const T& i, const S& j, double /*ud*/, double /*r*/, double grad) const {
    const double other_phase = j.phase != i.phase_real;  // chi_ij
    return (i.w * i.P + j.w * j.P +
            other_phase * epsilon * (i.w * std::abs(i.P) + j.w * std::abs(j.P))) *
           grad;
  }
  template <class T>
  double scale(const T& i) const {
    return -1.0 / i.m;
  }
};

template <class Rule>
struct PressureGradient {
  static constexpr Channel channel = Channel::Pressure;
  static constexpr Part part = Part::Momentum;
  Rule rule{};

  PressureGradient() = default;
  explicit PressureGradient(const PhysicsConfig<2>& c) {
    if constexpr (std::is_constructible_v<Rule, const PhysicsConfig<2>&>) rule = Rule(c);
  }

  template <class T, class S>
  double pair(const T& i, const S& j, double ud, double r, double grad) const {
    return rule.pair(i, j, ud, r, grad);
  }
  template <class T>
  double scale(const T& i) const {
    return rule.scale(i);
  }
};

}  // namespace sph::terms
