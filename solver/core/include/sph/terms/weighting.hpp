#pragma once
// How a formulation weights a neighbour: the per-particle fields w (weight)
// and P (pressure term) the pair loop gathers, and how the continuity and
// pressure sums are finished. The seed paper's two formulations differ only here:
//
//   Monaghan (eqs. 6, 8)          w_j = m_j,  P_j = p_j / rho_j^2
//       d rho_i/dt = sum_j m_j u_ij . grad W_ij
//       a_i = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij
//   Colagrossi-Landrini (eqs. 10, 11)   w_j = V_j = m_j / rho_j,  P_j = p_j
//       d rho_i/dt = rho_i sum_j V_j u_ij . grad W_ij
//       a_i = -(1/rho_i) sum_j (p_i + p_j) grad W_ij V_j
//
// and the number-density formulations (Hu & Adams 2006, Grenier et al. 2009) weight by
// the volume of the particle number density, sigma_i = sum_j W_ij over every neighbour:
//   NumberDensity                 w_j = V_j = 1/sigma_j,  P_j = p_j V_j
//       m_i a_i = -sum_j (p_i V_i^2 + p_j V_j^2) grad W_ij     (terms/pressure_gradient.hpp)

#include "sph/formulations/formulation.hpp"

namespace sph::terms {

// Besides the fields, each weighting states its operators on a frozen particle
// set, for the operator verification (OperatorWeights in formulations/formulation.hpp):
// the volume V_ij of its divergence and gradient (div u_i = -sum_j V_ij u_ij . grad W_ij),
// and the size of its pressure pair term times rho_i (for the rounding bound of the sums).

struct MassWeighting {
  static constexpr bool uses_number_density = false;
  static double operator_volume(const OperatorPair& q) { return q.m_j * (1.0 / q.rho_i); }
  static double pressure_magnitude(const OperatorPair& q) {
    return q.m_j * q.abs_p_i * (1.0 / q.rho_i) + q.rho_i * (q.m_j / q.rho_j * q.abs_p_j / q.rho_j);
  }
  static double weight(double mass, double /*rho*/) { return mass; }
  static double mass(double weight, double /*rho*/) { return weight; }
  static double pressure_term(double p, double rho) { return p / (rho * rho); }
  static double finish_density_rate(double sum, double /*rho_i*/) { return sum; }  // eq. 6
  static double pressure_scale(double /*rho_i*/) { return -1.0; }                   // eq. 8
};

struct VolumeWeighting {
  static constexpr bool uses_number_density = false;
  static double operator_volume(const OperatorPair& q) { return q.m_j / q.rho_j; }
  static double pressure_magnitude(const OperatorPair& q) {
    return (q.abs_p_i + q.abs_p_j) * (q.m_j / q.rho_j);
  }
  static double weight(double mass, double rho) { return mass / rho; }
  static double mass(double weight, double rho) { return weight * rho; }
  static double pressure_term(double p, double /*rho*/) { return p; }
  static double finish_density_rate(double sum, double rho_i) { return rho_i * sum; }  // eq. 10
  static double pressure_scale(double rho_i) { return -1.0 / rho_i; }                  // eq. 11
};

// Volumes from the number density (Hu & Adams 2006): V_j = 1/sigma_j, which does not see
// the masses, so a density jump does not enter the volumes. The gather reads sigma from the
// number-density pass; the mass is a field of its own (MassField), since here w != m/rho
// when the density is not the summation m sigma (Grenier et al.). The divergence of these
// formulations uses the target's own volume (d(m_i sigma_i)/dt = m_i sum_j u_ij . grad W_ij).
struct NumberDensityWeighting {
  static constexpr bool uses_number_density = true;
  static double operator_volume(const OperatorPair& q) { return 1.0 / q.sigma_i; }
  // rho_i/m_i (|p_i| V_i^2 + |p_j| V_j^2)
  static double pressure_magnitude(const OperatorPair& q) {
    return q.rho_i / q.m_i *
           (q.abs_p_i / (q.sigma_i * q.sigma_i) + q.abs_p_j / (q.sigma_j * q.sigma_j));
  }
  static double volume(double sigma) { return 1.0 / sigma; }
  static double pressure_term_of_volume(double p, double volume) { return p * volume; }
};

// The mass of a source record, whatever the weighting.
template <class Weighting, class S>
double source_mass(const S& j) {
  if constexpr (Weighting::uses_number_density)
    return j.m;
  else
    return Weighting::mass(j.w, j.rho);
}

}  // namespace sph::terms
