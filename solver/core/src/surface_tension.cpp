// The two surface-tension models of surface_tension.hpp, instantiated per
// kernel and formulation. Gather form over the fluid particles' neighbour
// lists (fixed order), so results do not depend on the number of threads.

#include "sph/surface_tension.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sph {
namespace {

template <int D, class Kernel, class Formulation>
class Csf final : public SurfaceTension<D> {
 public:
  explicit Csf(const PhysicsConfig<D>& c) : kernel_(c.h), sigma_(c.surface_tension) {}

  void add(const NeighbourContext<D>& context, const GhostGenerator<D>& ghosts,
           Rates<D>& out) override {
    if (context.neighbours.periodic()) return run<true>(context, ghosts, out);
    return run<false>(context, ghosts, out);
  }
  const std::vector<Vec<D>>& colour_gradient() const override { return gradient_; }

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
    auto separation = [&](std::size_t i, std::uint32_t entry) {
      Vec<D> d = p.position[i] - p.position[NeighbourList<D>::index(entry)];
      if constexpr (Periodic) d -= list.shifts()[NeighbourList<D>::code(entry)];
      return d;
    };

    // Pass 1: n_i = sum_j (c_j - c_i) V_j grad W_ij; only pairs across the interface count.
#pragma omp parallel for schedule(static, 256)
    for (std::size_t i = 0; i < fluid; ++i) {
      const bool colour_i = p.phase[i] == 0;
      Vec<D> n{};
      for (std::uint32_t e = list.begin(i); e < list.end(i); ++e) {
        const std::uint32_t entry = list.entries()[e];
        const std::uint32_t j = NeighbourList<D>::index(entry);
        if ((p.phase[j] == 0) == colour_i) continue;
        const Vec<D> d = separation(i, entry);
        const double r2 = norm2(d);
        if (r2 >= support2) continue;
        const double c_jump = colour_i ? -1.0 : 1.0;  // c_j - c_i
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
          T[a][b] = Formulation::pressure_term(t, p.density[j]);
        }
    }

    // Pass 2: a_i += -scale(rho_i) sum_j w_j (T~_i + T~_j) . grad W_ij (eqs. 8 / 11 with -T for p
    // I).
#pragma omp parallel for schedule(static, 256)
    for (std::size_t i = 0; i < fluid; ++i) {
      const Tensor& Ti = stress_[i];
      Vec<D> sum{};
      for (std::uint32_t e = list.begin(i); e < list.end(i); ++e) {
        const std::uint32_t entry = list.entries()[e];
        const std::uint32_t j = NeighbourList<D>::index(entry);
        const Vec<D> d = separation(i, entry);
        const double r2 = norm2(d);
        if (r2 >= support2) continue;
        const Tensor& Tj = stress_[j];
        const double f =
            Formulation::weight(p.mass[j], p.density[j]) * kernel_.gradient_factor(std::sqrt(r2));
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) sum[a] += f * (Ti[a][b] + Tj[a][b]) * d[b];
      }
      out.acceleration[i] += (-Formulation::pressure_scale(p.density[i])) * sum;
    }
  }

  KernelEvaluator<Kernel, D> kernel_;
  double sigma_;
  std::vector<Vec<D>> gradient_;
  std::vector<Tensor> stress_;
};

template <int D, class Kernel>
class Cohesion final : public SurfaceTension<D> {
 public:
  explicit Cohesion(const PhysicsConfig<D>& c) : kernel_(c.cohesion_smoothing_factor * c.h) {
    if constexpr (D != 2) throw std::invalid_argument("cohesion: only 2D is calibrated");
    // K = sigma / M1; a_k = K / rho0_k^2, and the pair factor 2 a_k.
    const double K = c.surface_tension / cohesion_first_moment(c.kernel, kernel_.h());
    for (std::size_t k = 0; k < c.phases.size(); ++k) {
      const double rho0 = c.phases[k].eos.rho0();
      coefficient_[k] = 2.0 * K / (rho0 * rho0);
    }
  }

  void add(const NeighbourContext<D>& context, const GhostGenerator<D>&, Rates<D>& out) override {
    if (context.neighbours.periodic()) return run<true>(context, out);
    return run<false>(context, out);
  }
  const std::vector<Vec<D>>& colour_gradient() const override { return empty_; }

 private:
  template <bool Periodic>
  void run(const NeighbourContext<D>& context, Rates<D>& out) {
    const Particles<D>& p = context.particles;
    const NeighbourList<D>& list = context.neighbours;
    const double support2 = kernel_.support2();
    // a_i += 2 a_k sum_{j same phase} m_j grad W(r_ij, H): attraction towards j.
#pragma omp parallel for schedule(static, 256)
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      Vec<D> sum{};
      for (std::uint32_t e = list.begin(i); e < list.end(i); ++e) {
        const std::uint32_t entry = list.entries()[e];
        const std::uint32_t j = NeighbourList<D>::index(entry);
        if (p.phase[j] != p.phase[i]) continue;
        Vec<D> d = p.position[i] - p.position[j];
        if constexpr (Periodic) d -= list.shifts()[NeighbourList<D>::code(entry)];
        const double r2 = norm2(d);
        if (r2 >= support2) continue;
        sum += (p.mass[j] * kernel_.gradient_factor(std::sqrt(r2))) * d;
      }
      out.acceleration[i] += coefficient_[p.phase[i]] * sum;
    }
  }

  KernelEvaluator<Kernel, D> kernel_;
  std::array<double, 4> coefficient_{};
  std::vector<Vec<D>> empty_;
};

}  // namespace

double cohesion_first_moment(KernelKind kernel, double H) {
  return with_kernel(kernel, [&](auto k) {
    using K = decltype(k);
    const KernelEvaluator<K, 2> W(H);
    // 4 int_0^S r^2 W(r) dr by Simpson's rule (W is smooth inside the support).
    const int n = 4000;
    const double S = W.support(), step = S / n;
    double sum = 0.0;
    for (int m = 0; m <= n; ++m) {
      const double r = m * step;
      const double weight = (m == 0 || m == n) ? 1.0 : (m % 2 ? 4.0 : 2.0);
      sum += weight * r * r * W.value(r);
    }
    return 4.0 * sum * step / 3.0;
  });
}

template <int D>
std::unique_ptr<SurfaceTension<D>> make_surface_tension(const PhysicsConfig<D>& config) {
  if (!config.surface_tension_on()) return nullptr;
  if (config.phases.size() > 4) throw std::invalid_argument("at most 4 phases are supported");
  return with_kernel(config.kernel, [&](auto kernel) -> std::unique_ptr<SurfaceTension<D>> {
    using Kernel = decltype(kernel);
    if (config.surface_tension_model == SurfaceTensionModel::Cohesion)
      return std::make_unique<Cohesion<D, Kernel>>(config);
    return with_formulation(
        config.formulation, [&](auto formulation) -> std::unique_ptr<SurfaceTension<D>> {
          return std::make_unique<Csf<D, Kernel, decltype(formulation)>>(config);
        });
  });
}

template std::unique_ptr<SurfaceTension<2>> make_surface_tension<2>(const PhysicsConfig<2>&);
template std::unique_ptr<SurfaceTension<3>> make_surface_tension<3>(const PhysicsConfig<3>&);

}  // namespace sph
