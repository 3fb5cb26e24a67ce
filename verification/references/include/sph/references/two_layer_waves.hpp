#pragma once
// Linear theory of a standing wave on the interface of two layers between rigid
// lids (Lamb, Hydrodynamics, ch. IX), heavy layer below (density 1,
// depth h1), light above (density r, depth h2), surface tension sigma:
//   omega^2 = [g k (1 - r) + sigma k^3] / (coth(k h1) + r coth(k h2)),
// with the potential-flow displacement, pressure and speeds of the mode at its
// largest elevation (t = 0). The interfacial_wave scene starts from it and
// measures against it.

#include <algorithm>
#include <cmath>

#include "sph/vec.hpp"

namespace sph::references {

inline double coth(double x) {
  return 1.0 / std::tanh(x);
}

// The linear mode; heavy density 1.
struct LinearMode {
  double g, k, h1, h2, r, a;  // r = rho2/rho1, a = amplitude
  double sigma = 0.0;

  double inertia() const { return coth(k * h1) + r * coth(k * h2); }
  double omega() const { return std::sqrt((g * k * (1.0 - r) + sigma * k * k * k) / inertia()); }
  // The sigma for which the relation gives `omega_measured`.
  double sigma_for(double omega_measured) const {
    return (omega_measured * omega_measured * inertia() - g * k * (1.0 - r)) / (k * k * k);
  }
  // The largest fluid speed over a period: the slip velocity at the interface, light side
  // or heavy side (a omega coth(k h)).
  double max_speed() const { return a * omega() * std::max(coth(k * h1), coth(k * h2)); }

  // Lagrangian displacement of the particle at rest position (x, y), interface at y = h1.
  Vec2 displacement(double x, double y, bool heavy_phase) const {
    if (heavy_phase) {
      const double s = 1.0 / std::sinh(k * h1), z = k * y;
      return Vec2{
          {-a * std::cosh(z) * s * std::sin(k * x), a * std::sinh(z) * s * std::cos(k * x)}};
    }
    const double s = 1.0 / std::sinh(k * h2), z = k * (h1 + h2 - y);
    return Vec2{{a * std::cosh(z) * s * std::sin(k * x), a * std::sinh(z) * s * std::cos(k * x)}};
  }
  // det(I + grad xi): the area of the lattice cell after the displacement.
  double area_factor(double x, double y, bool heavy_phase) const {
    const double s = heavy_phase ? 1.0 / std::sinh(k * h1) : 1.0 / std::sinh(k * h2);
    const double z = heavy_phase ? k * y : k * (h1 + h2 - y);
    const double C = std::cosh(z) * s * std::cos(k * x), S = std::sinh(z) * s * std::sin(k * x);
    return 1.0 - (a * k) * (a * k) * (C * C + S * S);
  }
  // -rho dphi/dt at t = 0 (largest elevation), at the displaced position (x, y).
  double dynamic_pressure(double x, double y, bool heavy_phase) const {
    const double w2 = omega() * omega();
    if (heavy_phase) return a * w2 / k * std::cosh(k * y) / std::sinh(k * h1) * std::cos(k * x);
    return -r * a * w2 / k * std::cosh(k * (h1 + h2 - y)) / std::sinh(k * h2) * std::cos(k * x);
  }
};

}  // namespace sph::references
