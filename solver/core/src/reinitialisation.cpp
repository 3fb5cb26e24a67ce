// Density re-initialisation (Shepard and first-order MLS), within each phase.

#include <Eigen/Dense>
#include <cmath>

#include "sph/kernel.hpp"
#include "sph/rates.hpp"

namespace sph {
namespace {

template <int D, class Kernel>
void reinitialise_with(const PhysicsConfig<D>& config, const NeighbourContext<D>& context,
                       std::vector<double>& out) {
  const Particles<D>& p = context.particles;
  const NeighbourList<D>& list = context.neighbours;
  const KernelEvaluator<Kernel, D> kernel(config.h);
  const double support2 = kernel.support2();
  const bool mls = config.density_reinit == DensityReinit::Mls;
  using Matrix = Eigen::Matrix<double, D + 1, D + 1>;
  using Vector = Eigen::Matrix<double, D + 1, 1>;
  out.resize(p.fluid_count);

  auto neighbours_of = list.reader();
#pragma omp parallel for schedule(static, 256) firstprivate(neighbours_of)
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    const PhaseId phase_i = p.phase[i];
    double mass_sum = 0.0, volume_sum = 0.0;
    Matrix A = Matrix::Zero();
    // Pass 0 sums Shepard's numerator and denominator and the MLS moment matrix;
    // pass 1 applies the MLS-corrected kernel.
    for (int pass = 0; pass < (mls ? 2 : 1); ++pass) {
      Vector beta = Vector::Zero();
      if (pass == 1) {
        // Scale-free test: |det A| against the product of its diagonal (Hadamard bound);
        // a nearly singular A (few or one-sided neighbours) keeps the Shepard value.
        const double det = A.determinant();
        if (!(std::abs(det) > 1e-6 * A.diagonal().prod())) break;
        beta = A.inverse().col(0);
        mass_sum = 0.0;
      }
      for (const std::uint32_t entry : neighbours_of(i)) {
        const std::uint32_t j = NeighbourList<D>::index(entry);
        if (p.phase[j] != phase_i) continue;
        const Vec<D> d = p.position[i] - p.position[j] - list.shifts()[NeighbourList<D>::code(entry)];
        const double r2 = norm2(d);
        if (r2 >= support2) continue;
        const double W = kernel.value(std::sqrt(r2));
        if (pass == 0) {
          const double V = p.mass[j] / p.density[j];
          mass_sum += p.mass[j] * W;
          volume_sum += V * W;
          if (mls) {
            Vector a;
            a(0) = 1.0;
            for (int c = 0; c < D; ++c) a(c + 1) = d[c];
            A += (W * V) * (a * a.transpose());
          }
        } else {
          double wm = beta(0);
          for (int c = 0; c < D; ++c) wm += beta(c + 1) * d[c];
          mass_sum += p.mass[j] * wm * W;
        }
      }
      out[i] = pass == 0 ? mass_sum / volume_sum : mass_sum;
    }
  }
}

}  // namespace

template <int D>
void reinitialise_density(const PhysicsConfig<D>& config, const NeighbourContext<D>& context,
                          std::vector<double>& density_out) {
  with_kernel(config.kernel, [&](auto kernel) {
    reinitialise_with<D, decltype(kernel)>(config, context, density_out);
  });
}

template void reinitialise_density<2>(const PhysicsConfig<2>&, const NeighbourContext<2>&,
                                      std::vector<double>&);

}  // namespace sph
