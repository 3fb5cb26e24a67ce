// The surface-tension models of surface_tension.hpp: cohesion here, per kernel;
// the CSF per formulation (detail/csf.hpp). Gather form over the fluid particles' neighbour
// lists (fixed order), so results do not depend on the number of threads.

#include "sph/surface_tension.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sph/constants.hpp"
#include "sph/formulations/formulation.hpp"

namespace sph {
namespace {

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
  std::size_t bytes() const override { return 0; }

 private:
  template <bool Periodic>
  void run(const NeighbourContext<D>& context, Rates<D>& out) {
    const Particles<D>& p = context.particles;
    const NeighbourList<D>& list = context.neighbours;
    const double support2 = kernel_.support2();
    // a_i += 2 a_k sum_{j same phase} m_j grad W(r_ij, H): attraction towards j.
    auto neighbours_of = list.reader();
#pragma omp parallel for schedule(static, 256) firstprivate(neighbours_of)
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      Vec<D> sum{};
      for (const std::uint32_t entry : neighbours_of(i)) {
        const std::uint32_t j = NeighbourList<D>::index(entry);
        if (p.phase[j] != p.phase[i]) continue;
        const Vec<D> d = separation<D, Periodic>(p, list, i, entry);
        const double r2 = norm2(d);
        if (r2 >= support2) continue;
        sum += (p.mass[j] * kernel_.gradient_factor(std::sqrt(r2))) * d;
      }
      out.acceleration[i] += coefficient_[p.phase[i]] * sum;
    }
  }

  KernelEvaluator<Kernel, D> kernel_;
  std::array<double, max_phases> coefficient_{};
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
  if (config.phases.size() > max_phases) throw std::invalid_argument("phases: at most 4 phases are supported");
  if (config.surface_tension_model == SurfaceTensionModel::Cohesion)
    return with_kernel(config.kernel, [&](auto kernel) -> std::unique_ptr<SurfaceTension<D>> {
      using K = decltype(kernel);
      if constexpr (kernel_built(K::name))
        return std::make_unique<Cohesion<D, K>>(config);
      else
        throw std::invalid_argument("kernel: " + kernel_not_built_message(K::name));
    });
  const FormulationEntry& f = formulation(config.formulation);
  if (!f.make_csf)
    throw std::invalid_argument(
        fmt::format("surface_tension_model: csf has no form for formulation '{}' (use cohesion)", f.info.name));
  return f.make_csf(config);
}

template std::unique_ptr<SurfaceTension<2>> make_surface_tension<2>(const PhysicsConfig<2>&);

}  // namespace sph
