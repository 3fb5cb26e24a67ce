#pragma once
// Smoothing kernels W(r, h) with compact support `support_factor * h`.
//
// Each kernel is a type, so the pair loops are instantiated per kernel and the
// kernel evaluation inlines. `KernelEvaluator<K, D>` binds h once and gives
//   value(r)            = W(r, h)
//   gradient_factor(r)  = (dW/dr) / r, so that grad_i W_ij = gradient_factor * (x_i - x_j).

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>

#include "sph/kernels_built.hpp"

namespace sph {

// Wendland (1995) C2, written with support 2h: W = a_D (1 - q/2)^4 (2q + 1), q = r/h.
struct WendlandC2 {
  static constexpr std::string_view name = "wendland_c2";
  static constexpr double support_factor = 2.0;
  template <int D>
  static constexpr double normalisation() {  // a_D * h^D
    if constexpr (D == 2) return 7.0 / (4.0 * std::numbers::pi);
    else return 21.0 / (16.0 * std::numbers::pi);
  }
  // Branch-free (t clamps to 0 outside the support), so the pair loop needs no test.
  static constexpr double shape(double q) {
    const double t = std::max(0.0, 1.0 - 0.5 * q);
    const double t2 = t * t;
    return t2 * t2 * (2.0 * q + 1.0);
  }
  // (dW/dq) / q: finite at q = 0, so no division by r.
  static constexpr double shape_derivative_over_q(double q) {
    const double t = std::max(0.0, 1.0 - 0.5 * q);
    return -5.0 * t * t * t;
  }
};

// Monaghan & Lattanzio (1985) cubic B-spline, support 2h.
struct CubicSpline {
  static constexpr std::string_view name = "cubic_spline";
  static constexpr double support_factor = 2.0;
  template <int D>
  static constexpr double normalisation() {
    if constexpr (D == 2) return 10.0 / (7.0 * std::numbers::pi);
    else return 1.0 / std::numbers::pi;
  }
  static constexpr double shape(double q) {
    if (q >= 2.0) return 0.0;
    if (q >= 1.0) {
      const double t = 2.0 - q;
      return 0.25 * t * t * t;
    }
    return 1.0 - 1.5 * q * q + 0.75 * q * q * q;
  }
  static constexpr double shape_derivative_over_q(double q) {
    if (q >= 2.0) return 0.0;
    if (q >= 1.0) {
      const double t = 2.0 - q;
      return -0.75 * t * t / q;  // q >= 1 here: no singularity
    }
    return -3.0 + 2.25 * q;
  }
};

// Quintic spline of Morris, Fox & Zhu (1997), support 3h.
struct QuinticSpline {
  static constexpr std::string_view name = "quintic_spline";
  static constexpr double support_factor = 3.0;
  template <int D>
  static constexpr double normalisation() {
    if constexpr (D == 2) return 7.0 / (478.0 * std::numbers::pi);
    else return 1.0 / (120.0 * std::numbers::pi);
  }
  static constexpr double pow5(double x) { return x * x * x * x * x; }
  static constexpr double pow4(double x) { return x * x * x * x; }
  static constexpr double shape(double q) {
    if (q >= 3.0) return 0.0;
    double w = pow5(3.0 - q);
    if (q < 2.0) w -= 6.0 * pow5(2.0 - q);
    if (q < 1.0) w += 15.0 * pow5(1.0 - q);
    return w;
  }
  static constexpr double shape_derivative_over_q(double q) {
    if (q >= 3.0) return 0.0;
    // Near q = 0 the bracket vanishes like q: evaluate it as a polynomial in q there.
    if (q < 1.0) {
      // -5(3-q)^4 + 30(2-q)^4 - 75(1-q)^4 = q (-120 + 120 q^2 - 50 q^3)  for q < 1
      return -120.0 + q * q * (120.0 - 50.0 * q);
    }
    double dw = -5.0 * pow4(3.0 - q);
    if (q < 2.0) dw += 30.0 * pow4(2.0 - q);
    return dw / q;
  }
};

template <class K, int D>
class KernelEvaluator {
 public:
  explicit KernelEvaluator(double h)
      : h_(h),
        inv_h_(1.0 / h),
        value_scale_(K::template normalisation<D>() / std::pow(h, D)),
        gradient_scale_(value_scale_ / (h * h)),
        support_(K::support_factor * h),
        support2_(support_ * support_) {}

  double h() const { return h_; }
  double support() const { return support_; }
  double support2() const { return support2_; }

  double value(double r) const { return value_scale_ * K::shape(r * inv_h_); }
  // (dW/dr)/r = a_D/h^D * (1/h^2) * (dW/dq)/q
  double gradient_factor(double r) const {
    return gradient_scale_ * K::shape_derivative_over_q(r * inv_h_);
  }

 private:
  double h_, inv_h_, value_scale_, gradient_scale_, support_, support2_;
};

enum class KernelKind { WendlandC2, CubicSpline, QuinticSpline };

inline double support_factor(KernelKind k) {
  switch (k) {
    case KernelKind::WendlandC2: return WendlandC2::support_factor;
    case KernelKind::CubicSpline: return CubicSpline::support_factor;
    case KernelKind::QuinticSpline: return QuinticSpline::support_factor;
  }
  return 0.0;
}

// The kernel registry: every kernel a case may name.
struct KernelInfo {
  std::string_view name;
  std::string_view description;
  double support_factor;  // support = support_factor h
  KernelKind kind;
  std::string_view reference;
};

inline constexpr std::array<KernelInfo, 3> kernels{{
    {WendlandC2::name, "Wendland C2, support 2h (about 28 neighbours at h = 1.5 dx)", WendlandC2::support_factor,
     KernelKind::WendlandC2, "Wendland 1995, Adv. Comput. Math. 4, 389"},
    {CubicSpline::name, "cubic B-spline, support 2h", CubicSpline::support_factor, KernelKind::CubicSpline,
     "Monaghan & Lattanzio 1985, Astron. Astrophys. 149, 135"},
    {QuinticSpline::name, "quintic spline, support 3h", QuinticSpline::support_factor, KernelKind::QuinticSpline,
     "Morris, Fox & Zhu 1997, J. Comput. Phys. 136, 214"},
}};

// std::invalid_argument "kernel: unknown 'x' (expected one of ...)" for an unknown name.
inline KernelKind kernel_kind(std::string_view name) {
  std::string names;
  for (const KernelInfo& k : kernels) {
    if (k.name == name) return k.kind;
    names += (names.empty() ? "" : ", ") + std::string(k.name);
  }
  throw std::invalid_argument("kernel: unknown '" + std::string(name) + "' (expected one of " + names + ")");
}

inline std::string_view kernel_name(KernelKind kind) {
  for (const KernelInfo& k : kernels)
    if (k.kind == kind) return k.name;
  return "?";
}

// Whether this binary holds the pair loops of the kernel (SPH_KERNELS_BUILT).
constexpr bool kernel_built(std::string_view name) {
  for (std::string_view k : kernels_built)
    if (k == name) return true;
  return false;
}
inline bool kernel_built(KernelKind kind) {
  return kernel_built(kernel_name(kind));
}

inline std::string kernel_not_built_message(std::string_view name) {
  std::string built;
  for (std::string_view k : kernels_built) built += (built.empty() ? "" : ", ") + std::string(k);
  return "'" + std::string(name) + "' is not built into this binary (built: " + built +
         "; configure with -DSPH_KERNELS_BUILT= for all)";
}

// Calls f(K{}) with the kernel type: the one runtime branch, taken outside the loops.
template <class F>
decltype(auto) with_kernel(KernelKind k, F&& f) {
  switch (k) {
    case KernelKind::CubicSpline: return f(CubicSpline{});
    case KernelKind::QuinticSpline: return f(QuinticSpline{});
    case KernelKind::WendlandC2: break;
  }
  return f(WendlandC2{});
}

}  // namespace sph
