// The transpose part of the Newtonian viscous stress (viscous_stress.hpp), per kernel.
// Gather form over the fluid particles' neighbour lists (fixed order), so results do
// not depend on the number of threads.

#include "sph/viscous_stress.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>

#include "sph/constants.hpp"
#include "sph/kernel.hpp"
#include "sph/memory_use.hpp"

namespace sph {
namespace {

template <int D, class Kernel>
class StressTranspose final : public ViscousStressTerm<D> {
  static_assert(D == 2, "the full viscous stress is written for 2D");

  // What both passes read of a particle, gathered once: pass 1 writes G_i into t, which then
  // becomes s = G^T - (div u) I in place for pass 2.
  struct Record {
    double x[2], u[2];
    double volume;  // m / rho
    double mu;
    double t[4];  // [a * 2 + b]
  };

 public:
  explicit StressTranspose(const PhysicsConfig<D>& c) : kernel_(c.h) {
    for (std::size_t k = 0; k < c.phases.size(); ++k) viscosity_[k] = c.phases[k].dynamic_viscosity();
  }

  void add(const NeighbourContext<D>& context, const GhostGenerator<D>& ghosts,
           const DummyWalls<D>& walls, Rates<D>& out) override {
    if (context.neighbours.periodic()) return run<true>(context, ghosts, walls, out);
    return run<false>(context, ghosts, walls, out);
  }
  std::size_t bytes() const override { return bytes_of(record_); }

 private:
  template <bool Periodic>
  void run(const NeighbourContext<D>& context, const GhostGenerator<D>& ghosts,
           const DummyWalls<D>& walls, Rates<D>& out) {
    const Particles<D>& p = context.particles;
    const NeighbourList<D>& list = context.neighbours;
    const std::size_t fluid = p.fluid_count, all = p.size();
    if (all != fluid + ghosts.images() + (walls.active() ? walls.copies() : 0))
      throw std::logic_error("viscous_stress = full: particles that are neither fluid, mirror nor wall");
    record_.resize(all);
    Record* rec = record_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < all; ++j) {
      Record& r = rec[j];
      for (int a = 0; a < 2; ++a) {
        r.x[a] = p.position[j][a];
        r.u[a] = p.velocity[j][a];
      }
      r.volume = p.mass[j] / p.density[j];
      r.mu = viscosity_[p.phase[j]];
    }
    double shifts[NeighbourList<D>::max_shifts][2];
    for (int c = 0; c < NeighbourList<D>::max_shifts; ++c)
      for (int a = 0; a < 2; ++a) shifts[c][a] = list.shifts()[c][a];
    const auto& kernel = kernel_;

    // Pass 1: G_i = M_i^-1 B_i, M_ac = -sum V F d_a d_c, B_cb = -sum V F d_c u_ij,b
    // (F the gradient factor, 0 beyond the support; d = x_ij, u_ij = u_i - u_j).
    auto neighbours_of = list.reader();
#pragma omp parallel for schedule(static, 256) firstprivate(neighbours_of)
    for (std::size_t i = 0; i < fluid; ++i) {
      const double x0 = rec[i].x[0], x1 = rec[i].x[1], u0 = rec[i].u[0], u1 = rec[i].u[1];
      double m00 = 0.0, m01 = 0.0, m11 = 0.0, b00 = 0.0, b01 = 0.0, b10 = 0.0, b11 = 0.0;
      const std::span<const std::uint32_t> neighbours = neighbours_of(i);
      const std::uint32_t* entries = neighbours.data();
      const std::uint32_t last = static_cast<std::uint32_t>(neighbours.size());
#pragma omp simd reduction(+ : m00, m01, m11, b00, b01, b10, b11)
      for (std::uint32_t e = 0; e < last; ++e) {
        const std::uint32_t entry = entries[e];
        const Record& s = rec[entry & NeighbourList<D>::index_mask];
        double d0 = x0 - s.x[0], d1 = x1 - s.x[1];
        if constexpr (Periodic) {
          d0 -= shifts[entry >> NeighbourList<D>::index_bits][0];
          d1 -= shifts[entry >> NeighbourList<D>::index_bits][1];
        }
        const double FV = kernel.gradient_factor(std::sqrt(d0 * d0 + d1 * d1)) * s.volume;
        const double w0 = u0 - s.u[0], w1 = u1 - s.u[1];
        m00 -= FV * d0 * d0;
        m01 -= FV * d0 * d1;
        m11 -= FV * d1 * d1;
        b00 -= FV * d0 * w0;
        b01 -= FV * d0 * w1;
        b10 -= FV * d1 * w0;
        b11 -= FV * d1 * w1;
      }
      solve(m00, m01, m11, b00, b01, b10, b11, rec[i].t);
    }
    // An image's field is u'(x') = s u(x) with x' the mirror of x: G'_ab = m_a s_b G_ab
    // (m_a = -1 on a mirrored axis, s the image's velocity signs).
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < ghosts.images(); ++k) {
      const Vec<D> m = ghosts.mirror_vector(k, Vec<D>{{1.0, 1.0}}), sign = ghosts.velocity_signs(k);
      const double* G = rec[ghosts.source(k)].t;
      double* image = rec[fluid + k].t;
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) image[a * 2 + b] = m[a] * sign[b] * G[a * 2 + b];
    }
    if (walls.active()) extrapolate_to_walls(p, walls, rec);
    // In place: s_ab = G_ba - delta_ab div u.
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < all; ++j) {
      double* t = rec[j].t;
      const double div = t[0] + t[3];
      const double g01 = t[1];
      t[0] -= div;
      t[1] = t[2];
      t[2] = g01;
      t[3] -= div;
    }

    // Pass 2: a_i,b += (1/rho_i) sum_j V_j mu_ij sum_a (s_i + s_j)_ab grad_a W_ij.
#pragma omp parallel for schedule(static, 256) firstprivate(neighbours_of)
    for (std::size_t i = 0; i < fluid; ++i) {
      const double x0 = rec[i].x[0], x1 = rec[i].x[1], mu_i = rec[i].mu;
      const double s00 = rec[i].t[0], s01 = rec[i].t[1], s10 = rec[i].t[2], s11 = rec[i].t[3];
      double f0 = 0.0, f1 = 0.0;
      const std::span<const std::uint32_t> neighbours = neighbours_of(i);
      const std::uint32_t* entries = neighbours.data();
      const std::uint32_t last = static_cast<std::uint32_t>(neighbours.size());
#pragma omp simd reduction(+ : f0, f1)
      for (std::uint32_t e = 0; e < last; ++e) {
        const std::uint32_t entry = entries[e];
        const Record& s = rec[entry & NeighbourList<D>::index_mask];
        double d0 = x0 - s.x[0], d1 = x1 - s.x[1];
        if constexpr (Periodic) {
          d0 -= shifts[entry >> NeighbourList<D>::index_bits][0];
          d1 -= shifts[entry >> NeighbourList<D>::index_bits][1];
        }
        const double mu_pair = 2.0 * mu_i * s.mu / std::max(mu_i + s.mu, 1e-300);
        const double c = mu_pair * kernel.gradient_factor(std::sqrt(d0 * d0 + d1 * d1)) * s.volume;
        f0 += c * ((s00 + s.t[0]) * d0 + (s10 + s.t[2]) * d1);
        f1 += c * ((s01 + s.t[1]) * d0 + (s11 + s.t[3]) * d1);
      }
      const double inv_rho = 1.0 / p.density[i];
      out.acceleration[i][0] += inv_rho * f0;
      out.acceleration[i][1] += inv_rho * f1;
    }
  }

  // Each dummy wall particle's G: the Shepard average over its fluid and mirror neighbours
  // (their G is set), shared by its phase copies; zero with no neighbour in the support.
  void extrapolate_to_walls(const Particles<D>& p, const DummyWalls<D>& walls, Record* rec) const {
    const std::size_t n = walls.walls(), begin = walls.begin();
    const double support2 = kernel_.support2();
#pragma omp parallel for schedule(static)
    for (std::size_t w = 0; w < n; ++w) {
      const Vec<D>& x = walls.position(w);
      const std::span<const std::uint32_t> sources = walls.neighbour_sources(w);
      const std::span<const std::uint8_t> shifts = walls.neighbour_shift_codes(w);
      double sum_w = 0.0, G[4] = {0.0, 0.0, 0.0, 0.0};
      for (std::size_t e = 0; e < sources.size(); ++e) {
        const std::uint32_t j = sources[e];
        const double r2 = norm2(x - (p.position[j] + walls.shift(shifts[e])));
        if (r2 >= support2) continue;
        const double W = kernel_.value(std::sqrt(r2));
        sum_w += W;
        for (int c = 0; c < 4; ++c) G[c] += W * rec[j].t[c];
      }
      const double inv = sum_w > 0.0 ? 1.0 / sum_w : 0.0;
      for (std::size_t k = 0; k < walls.phases(); ++k)
        for (int c = 0; c < 4; ++c) rec[begin + k * n + w].t[c] = inv * G[c];
    }
  }

  // G = M^-1 B for the symmetric M; B itself where M is singular (fewer than two independent
  // directions among the neighbours), as the delta-SPH pre-pass judges it. The fused
  // multiply-adds are written out, so the last bit does not depend on the code around.
  static void solve(double m00, double m01, double m11, double b00, double b01, double b10,
                    double b11, double* G) {
    const double m00m11 = m00 * m11;
    const double det = std::fma(-m01, m01, m00m11);
    if (!(std::abs(det) > 1e-6 * std::abs(m00m11))) {
      G[0] = b00, G[1] = b01, G[2] = b10, G[3] = b11;
      return;
    }
    G[0] = std::fma(m11, b00, -(m01 * b10)) / det;
    G[1] = std::fma(m11, b01, -(m01 * b11)) / det;
    G[2] = std::fma(m00, b10, -(m01 * b00)) / det;
    G[3] = std::fma(m00, b11, -(m01 * b01)) / det;
  }

  KernelEvaluator<Kernel, D> kernel_;
  std::array<double, max_phases> viscosity_{};
  std::vector<Record> record_;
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
