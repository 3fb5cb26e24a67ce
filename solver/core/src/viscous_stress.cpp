// The transpose part of the Newtonian viscous stress (viscous_stress.hpp), per kernel.
// Gather form over the fluid particles' neighbour lists (fixed order), so results do
// not depend on the number of threads.

#include "sph/viscous_stress.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sph/constants.hpp"
#include "sph/kernel.hpp"
#include "sph/memory_use.hpp"

namespace sph {
namespace {

template <int D, class Kernel>
class StressTranspose final : public ViscousStressTerm<D> {
  using Tensor = std::array<double, D * D>;  // [a * D + b]

 public:
  explicit StressTranspose(const PhysicsConfig<D>& c) : kernel_(c.h) {
    for (std::size_t k = 0; k < c.phases.size(); ++k) viscosity_[k] = c.phases[k].dynamic_viscosity();
  }

  void add(const NeighbourContext<D>& context, const GhostGenerator<D>& ghosts,
           Rates<D>& out) override {
    if (context.neighbours.periodic()) return run<true>(context, ghosts, out);
    return run<false>(context, ghosts, out);
  }
  const std::vector<Tensor>& velocity_gradient() const override { return gradient_; }
  std::size_t bytes() const override { return bytes_of(gradient_, stress_); }

 private:
  template <bool Periodic>
  void run(const NeighbourContext<D>& context, const GhostGenerator<D>& ghosts, Rates<D>& out) {
    const Particles<D>& p = context.particles;
    const NeighbourList<D>& list = context.neighbours;
    const std::size_t fluid = p.fluid_count, all = p.size();
    if (all > fluid + ghosts.images())
      throw std::logic_error("viscous_stress = full: dummy wall particles have no velocity gradient");
    const double support2 = kernel_.support2();
    gradient_.resize(all);
    stress_.resize(all);

    // Pass 1: G_i = M_i^-1 B_i, M_ac = -sum V F d_a d_c, B_cb = -sum V F d_c u_ij,b
    // (F the gradient factor, d = x_ij, u_ij = u_i - u_j).
    auto neighbours_of = list.reader();
#pragma omp parallel for schedule(static, 256) firstprivate(neighbours_of)
    for (std::size_t i = 0; i < fluid; ++i) {
      Tensor M{}, B{};
      for (const std::uint32_t entry : neighbours_of(i)) {
        const std::uint32_t j = NeighbourList<D>::index(entry);
        const Vec<D> d = separation<D, Periodic>(p, list, i, entry);
        const double r2 = norm2(d);
        if (r2 >= support2) continue;
        const double FV = kernel_.gradient_factor(std::sqrt(r2)) * p.mass[j] / p.density[j];
        const Vec<D> u = p.velocity[i] - p.velocity[j];
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) {
            M[a * D + b] -= FV * d[a] * d[b];
            B[a * D + b] -= FV * d[a] * u[b];
          }
      }
      gradient_[i] = solve(M, B);
    }
    // An image's field is u'(x') = s u(x) with x' the mirror of x: G'_ab = m_a s_b G_ab
    // (m_a = -1 on a mirrored axis, s the image's velocity signs).
    for (std::size_t k = 0; k < ghosts.images(); ++k) {
      Vec<D> ones;
      for (int a = 0; a < D; ++a) ones[a] = 1.0;
      const Vec<D> m = ghosts.mirror_vector(k, ones), s = ghosts.velocity_signs(k);
      const Tensor& G = gradient_[ghosts.source(k)];
      Tensor& image = gradient_[fluid + k];
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) image[a * D + b] = m[a] * s[b] * G[a * D + b];
    }

    // The kinematic part s_ab = G_ba - delta_ab div u (S = mu s).
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < all; ++j) {
      const Tensor& G = gradient_[j];
      double div = 0.0;
      for (int a = 0; a < D; ++a) div += G[a * D + a];
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) stress_[j][a * D + b] = G[b * D + a] - (a == b ? div : 0.0);
    }

    // Pass 2: a_i,b += (1/rho_i) sum_j V_j mu_ij sum_a (s_i + s_j)_ab grad_a W_ij.
#pragma omp parallel for schedule(static, 256) firstprivate(neighbours_of)
    for (std::size_t i = 0; i < fluid; ++i) {
      const Tensor& si = stress_[i];
      const double mu_i = viscosity_[p.phase[i]];
      Vec<D> sum{};
      for (const std::uint32_t entry : neighbours_of(i)) {
        const std::uint32_t j = NeighbourList<D>::index(entry);
        const Vec<D> d = separation<D, Periodic>(p, list, i, entry);
        const double r2 = norm2(d);
        if (r2 >= support2) continue;
        const Tensor& sj = stress_[j];
        const double mu_j = viscosity_[p.phase[j]];
        const double mu_pair = 2.0 * mu_i * mu_j / std::max(mu_i + mu_j, 1e-300);
        const double f = mu_pair * kernel_.gradient_factor(std::sqrt(r2)) * p.mass[j] / p.density[j];
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) sum[b] += f * (si[a * D + b] + sj[a * D + b]) * d[a];
      }
      out.acceleration[i] += (1.0 / p.density[i]) * sum;
    }
  }

  // M^-1 B for the symmetric M (2D); B itself where M is singular (fewer than two
  // independent directions among the neighbours), as the delta-SPH pre-pass judges it.
  static Tensor solve(const Tensor& M, const Tensor& B) {
    static_assert(D == 2, "the velocity gradient is written for 2D");
    const double m00m11 = M[0] * M[3];
    const double det = m00m11 - M[1] * M[2];
    if (!(std::abs(det) > 1e-6 * std::abs(m00m11))) return B;
    Tensor G;
    for (int b = 0; b < D; ++b) {
      G[0 * D + b] = (M[3] * B[0 * D + b] - M[1] * B[1 * D + b]) / det;
      G[1 * D + b] = (M[0] * B[1 * D + b] - M[2] * B[0 * D + b]) / det;
    }
    return G;
  }

  KernelEvaluator<Kernel, D> kernel_;
  std::array<double, max_phases> viscosity_{};
  std::vector<Tensor> gradient_;
  std::vector<Tensor> stress_;  // the kinematic part s = G^T - (div u) I
};

}  // namespace

template <int D>
std::unique_ptr<ViscousStressTerm<D>> make_viscous_stress_term(const PhysicsConfig<D>& config) {
  if (!config.full_viscous_stress()) return nullptr;
  if (config.phases.size() > max_phases) throw std::invalid_argument("phases: at most 4 phases are supported");
  return with_kernel(config.kernel, [&](auto kernel) -> std::unique_ptr<ViscousStressTerm<D>> {
    using K = decltype(kernel);
    if constexpr (kernel_built(K::name))
      return std::make_unique<StressTranspose<D, K>>(config);
    else
      throw std::invalid_argument("kernel: " + kernel_not_built_message(K::name));
  });
}

template std::unique_ptr<ViscousStressTerm<2>> make_viscous_stress_term<2>(const PhysicsConfig<2>&);

}  // namespace sph
