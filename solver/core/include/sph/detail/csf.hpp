#pragma once
// The continuum surface stress (sph/surface_tension.hpp) in a formulation's own
// weighting: the stress enters exactly as eqs. 8 / 11 treat -p I (and, for the
// number-density weighting, as Hu & Adams 2006 write it: (T_i V_i^2 + T_j V_j^2)/m_i,
// V = 1/sigma). Included by the formulations' registration (detail/formulation_entry.hpp).

#include <array>
#include <cmath>
#include <stdexcept>

#include "sph/surface_tension.hpp"
#include "sph/terms/weighting.hpp"

namespace sph::detail {

template <int D, class Kernel, class Weighting>
class Csf final : public SurfaceTension<D> {
 public:
  explicit Csf(const PhysicsConfig<D>& c) : kernel_(c.h), sigma_(c.surface_tension) {}

  void add(const NeighbourContext<D>& context, const GhostGenerator<D>& ghosts,
           Rates<D>& out) override {
    if constexpr (Weighting::uses_number_density)
      if (!context.number_density)
        throw std::logic_error(
            "csf: this formulation weights by the number density, which is missing");
    if (context.neighbours.periodic()) return run<true>(context, ghosts, out);
    return run<false>(context, ghosts, out);
  }
  const std::vector<Vec<D>>& colour_gradient() const override { return gradient_; }
  std::size_t bytes() const override { return bytes_of(gradient_, stress_); }

 private:
  using Tensor = std::array<std::array<double, D>, D>;

  template <bool Periodic>
  void run(const NeighbourContext<D>& context, const GhostGenerator<D>& ghosts, Rates<D>& out) {
    const Particles<D>& p = context.particles;
    const NeighbourList<D>& list = context.neighbours;
    const std::size_t fluid = p.fluid_count, all = p.size();
    const double support2 = kernel_.support2();
    gradient_.resize(all);
    stress_.resize(all);

    // Pass 1: n_i = sum_j (c_j - c_i) V_j grad W_ij; only pairs across the interface count.
    auto neighbours_of = list.reader();
#pragma omp parallel for schedule(static, 256) firstprivate(neighbours_of)
    for (std::size_t i = 0; i < fluid; ++i) {
      const bool colour_i = p.phase[i] == 0;
      Vec<D> n{};
      for (const std::uint32_t entry : neighbours_of(i)) {
        const std::uint32_t j = NeighbourList<D>::index(entry);
        if ((p.phase[j] == 0) == colour_i) continue;
        const Vec<D> d = separation<D, Periodic>(p, list, i, entry);
        const double r2 = norm2(d);
        if (r2 >= support2) continue;
        const double c_jump = colour_i ? -1.0 : 1.0;  // c_j - c_i
        if constexpr (Weighting::uses_number_density)  // V_j = 1/sigma_j
          n += (c_jump / context.number_density[j] * kernel_.gradient_factor(std::sqrt(r2))) * d;
        else
          n += (c_jump * p.mass[j] / p.density[j] * kernel_.gradient_factor(std::sqrt(r2))) * d;
      }
      gradient_[i] = n;
    }
    for (std::size_t k = 0; k < ghosts.images(); ++k)
      gradient_[fluid + k] = ghosts.mirror_vector(k, gradient_[ghosts.source(k)]);
    // Dummy wall particles (after the mirror ones) carry no interface: T = 0.
    for (std::size_t j = fluid + ghosts.images(); j < all; ++j) gradient_[j] = Vec<D>{};

      // T = sigma (|n| I - n n^T / |n|), as the formulation's pressure term (T or T/rho^2).
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < all; ++j) {
      const Vec<D>& n = gradient_[j];
      const double magnitude = norm(n);
      Tensor& T = stress_[j];
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) {
          double t = 0.0;
          if (magnitude > 0.0) t = sigma_ * ((a == b ? magnitude : 0.0) - n[a] * n[b] / magnitude);
          if constexpr (Weighting::uses_number_density) {  // T V^2, V = 1/sigma
            const double V = 1.0 / context.number_density[j];
            T[a][b] = t * V * V;
          } else {
            T[a][b] = Weighting::pressure_term(t, p.density[j]);
          }
        }
    }

    // Pass 2: a_i += -scale(rho_i) sum_j w_j (T~_i + T~_j) . grad W_ij (eqs. 8 / 11 with -T for p
    // I).
#pragma omp parallel for schedule(static, 256) firstprivate(neighbours_of)
    for (std::size_t i = 0; i < fluid; ++i) {
      const Tensor& Ti = stress_[i];
      Vec<D> sum{};
      for (const std::uint32_t entry : neighbours_of(i)) {
        const std::uint32_t j = NeighbourList<D>::index(entry);
        const Vec<D> d = separation<D, Periodic>(p, list, i, entry);
        const double r2 = norm2(d);
        if (r2 >= support2) continue;
        const Tensor& Tj = stress_[j];
        double f;
        if constexpr (Weighting::uses_number_density)
          f = kernel_.gradient_factor(std::sqrt(r2));
        else
          f = Weighting::weight(p.mass[j], p.density[j]) * kernel_.gradient_factor(std::sqrt(r2));
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) sum[a] += f * (Ti[a][b] + Tj[a][b]) * d[b];
      }
      // Number density (Hu & Adams 2006, their stress form): a_i += (1/m_i) sum_j (T_i V_i^2 + T_j
      // V_j^2) . grad W_ij.
      if constexpr (Weighting::uses_number_density)
        out.acceleration[i] += (1.0 / p.mass[i]) * sum;
      else
        out.acceleration[i] += (-Weighting::pressure_scale(p.density[i])) * sum;
    }
  }

  KernelEvaluator<Kernel, D> kernel_;
  double sigma_;
  std::vector<Vec<D>> gradient_;
  std::vector<Tensor> stress_;
};

}  // namespace sph::detail
