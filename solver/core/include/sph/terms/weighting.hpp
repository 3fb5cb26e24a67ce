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

namespace sph::terms {

// Besides the fields, each weighting states its operators on a frozen particle
// set, for the operator verification: the volume V_ij of its divergence and
// gradient (div u_i = -sum_j V_ij u_ij . grad W_ij), and the size of its
// pressure pair term times rho_i (for the rounding bound of the sums).

struct MassWeighting {
  static double operator_volume(double m_j, double /*rho_j*/, double rho_i) { return m_j * (1.0 / rho_i); }
  static double pressure_magnitude(double abs_p_i, double rho_i, double abs_p_j, double m_j, double rho_j) {
    return m_j * abs_p_i * (1.0 / rho_i) + rho_i * (m_j / rho_j * abs_p_j / rho_j);
  }
  static double weight(double mass, double /*rho*/) { return mass; }
  static double mass(double weight, double /*rho*/) { return weight; }
  static double pressure_term(double p, double rho) { return p / (rho * rho); }
  static double finish_density_rate(double sum, double /*rho_i*/) { return sum; }  // eq. 6
  static double pressure_scale(double /*rho_i*/) { return -1.0; }                   // eq. 8
};

struct VolumeWeighting {
  static double operator_volume(double m_j, double rho_j, double /*rho_i*/) { return m_j / rho_j; }
  static double pressure_magnitude(double abs_p_i, double /*rho_i*/, double abs_p_j, double m_j, double rho_j) {
    return (abs_p_i + abs_p_j) * (m_j / rho_j);
  }
  static double weight(double mass, double rho) { return mass / rho; }
  static double mass(double weight, double rho) { return weight * rho; }
  static double pressure_term(double p, double /*rho*/) { return p; }
  static double finish_density_rate(double sum, double rho_i) { return rho_i * sum; }  // eq. 10
  static double pressure_scale(double rho_i) { return -1.0 / rho_i; }                  // eq. 11
};

}  // namespace sph::terms
