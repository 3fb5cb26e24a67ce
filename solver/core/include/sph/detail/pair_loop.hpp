#pragma once
// The fused pair loop: one gather pass over each fluid particle's neighbour
// list that evaluates every enabled pair term of a formulation (terms/*.hpp).
// Instantiated per (formulation, kernel) in generated translation units
// (solver/core/CMakeLists.txt), so they compile in parallel; within one, per
// combination of the optional terms, so a term that is off is not compiled in.
//
// Gather form: each fluid particle sums its own neighbours in the list's fixed
// order, so the result does not depend on the number of threads.

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "sph/constants.hpp"
#include "sph/kernel.hpp"
#include "sph/rates.hpp"
#include "sph/terms/continuity.hpp"
#include "sph/terms/pressure_gradient.hpp"
#include "sph/terms/viscosity.hpp"
#include "sph/terms/xsph.hpp"

namespace sph::detail {

// The optional terms a case switches on.
template <bool ArtificialViscosity, bool LaminarViscosity, bool Xsph>
struct Options {
  static constexpr bool artificial_viscosity = ArtificialViscosity;
  static constexpr bool laminar_viscosity = LaminarViscosity;
  static constexpr bool xsph = Xsph;
};

template <int D, class Kernel, class Formulation, class Opt>
class PairLoop final : public PairForces<D> {
  using Weighting = typename Formulation::Weighting;
  using Density = typename Formulation::Density;
  using Pressure = typename Formulation::Pressure;
  using Xsph = terms::Xsph<Weighting, typename Formulation::XsphFilter>;
  using Source = terms::Source<D>;
  using Target = terms::Target<D>;

 public:
  explicit PairLoop(const PhysicsConfig<D>& config)
      : kernel_(config.h),
        gravity_(config.gravity),
        artificial_viscosity_{config.h, viscous_regularisation * config.h * config.h,
                              config.artificial_viscosity_alpha, config.artificial_viscosity_beta},
        laminar_viscosity_{viscous_regularisation * config.h * config.h},
        xsph_{config.xsph_epsilon} {
    if (config.phases.size() > max_phases)
      throw std::invalid_argument("phases: at most 4 phases are supported");
    for (std::size_t a = 0; a < config.phases.size(); ++a) {
      sound_speed_[a] = config.phases[a].eos.sound_speed0();
      dynamic_viscosity_[a] = config.phases[a].dynamic_viscosity();
    }
  }

  void evaluate(const NeighbourContext<D>& context, Rates<D>& out, RatePart part) override {
    if (context.neighbours.periodic()) return dispatch<true>(context, out, part);
    return dispatch<false>(context, out, part);
  }

 private:
  template <bool Periodic>
  void dispatch(const NeighbourContext<D>& context, Rates<D>& out, RatePart part) {
    switch (part) {
      case RatePart::All: return loop<true, true, Periodic>(context, out);
      case RatePart::Momentum: return loop<true, false, Periodic>(context, out);
      case RatePart::Continuity: return loop<false, true, Periodic>(context, out);
    }
  }

  void gather_sources(const Particles<D>& p) {
    source_.resize(p.size());
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < p.size(); ++j) {
      Source& s = source_[j];
      for (int a = 0; a < D; ++a) {
        s.x[a] = p.position[j][a];
        s.u[a] = p.velocity[j][a];
      }
      s.w = Weighting::weight(p.mass[j], p.density[j]);
      s.P = Weighting::pressure_term(p.pressure[j], p.density[j]);
      s.rho = p.density[j];
      s.c = sound_speed_[p.phase[j]];
      s.mu = dynamic_viscosity_[p.phase[j]];
      s.phase = p.phase[j];
    }
  }

  // Periodic: entries may refer to a periodic image (x_j + shift); without
  // periodic axes the shift is never looked up.
  template <bool Momentum, bool Continuity, bool Periodic>
  void loop(const NeighbourContext<D>& context, Rates<D>& out) {
    constexpr bool xsph = Opt::xsph && Continuity;
    constexpr bool viscous = Momentum && (Opt::artificial_viscosity || Opt::laminar_viscosity);
    const Particles<D>& p = context.particles;
    gather_sources(p);
    out.resize(p.fluid_count, Opt::xsph);

    const Source* src = source_.data();
    const NeighbourList<D>& list = context.neighbours;
    const std::uint32_t* entries = list.entries();
    // A local copy in plain doubles, gathered by the vectorised loop.
    double shifts[NeighbourList<D>::max_shifts][D];
    for (int c = 0; c < NeighbourList<D>::max_shifts; ++c)
      for (int a = 0; a < D; ++a) shifts[c][a] = list.shifts()[c][a];
    const std::size_t fluid = p.fluid_count;
    const double support2 = kernel_.support2();
    std::uint64_t pairs = 0;

#pragma omp parallel for schedule(static, 256) reduction(+ : pairs)
    for (std::size_t i = 0; i < fluid; ++i) {
      Target ti;
      for (int a = 0; a < D; ++a) {
        ti.x[a] = p.position[i][a];
        ti.u[a] = p.velocity[i][a];
      }
      ti.rho = src[i].rho;
      ti.P = src[i].P;
      ti.phase = p.phase[i];
      ti.c = sound_speed_[ti.phase];
      ti.mu = dynamic_viscosity_[ti.phase];
      ti.phase_real = ti.phase;
      // Named scalar accumulators, one per channel component (the third is unused
      // in 2D), so that the loop vectorises: one lane per neighbour.
      double density_sum = 0.0;
      double ps0 = 0.0, ps1 = 0.0, ps2 = 0.0;  // pressure
      double dv0 = 0.0, dv1 = 0.0, dv2 = 0.0;  // viscous
      double xs0 = 0.0, xs1 = 0.0, xs2 = 0.0;  // XSPH
      std::uint64_t pairs_i = 0;
      const std::uint32_t first = list.begin(i), last = list.end(i);

#pragma omp simd reduction(+ : density_sum, pairs_i, ps0, ps1, ps2, dv0, dv1, dv2, xs0, xs1, xs2)
      for (std::uint32_t e = first; e < last; ++e) {
        const std::uint32_t entry = entries[e];
        const Source& s = src[entry & NeighbourList<D>::index_mask];
        double d[3] = {0.0, 0.0, 0.0}, uij[3] = {0.0, 0.0, 0.0};  // x_ij, u_ij
        double r2 = 0.0, ud = 0.0;
        for (int a = 0; a < D; ++a) {
          d[a] = ti.x[a] - s.x[a];
          if constexpr (Periodic) d[a] -= shifts[entry >> NeighbourList<D>::index_bits][a];
          uij[a] = ti.u[a] - s.u[a];
          r2 += d[a] * d[a];
          ud += uij[a] * d[a];
        }
        pairs_i += r2 < support2;
        const double dist = std::sqrt(r2);
        const double grad = kernel_.gradient_factor(dist);  // 0 beyond the support
        if constexpr (Continuity) density_sum += density_.pair(s, ud, grad);
        if constexpr (Momentum) {
          const double f = pressure_.pair(ti, s, grad);
          ps0 += f * d[0];
          ps1 += f * d[1];
          ps2 += f * d[2];
        }
        if constexpr (viscous) {
          double along_x = 0.0, along_u = 0.0;  // viscous force = along_x x_ij + along_u u_ij
          if constexpr (Opt::artificial_viscosity) along_x = artificial_viscosity_.pair(ti, s, ud, r2, grad);
          if constexpr (Opt::laminar_viscosity) along_u = laminar_viscosity_.pair(ti, s, r2, grad);
          dv0 += along_x * d[0] + along_u * uij[0];
          dv1 += along_x * d[1] + along_u * uij[1];
          dv2 += along_x * d[2] + along_u * uij[2];
        }
        if constexpr (xsph) {
          const double factor = xsph_.pair(ti, s, kernel_.value(dist));
          xs0 -= factor * uij[0];
          xs1 -= factor * uij[1];
          xs2 -= factor * uij[2];
        }
      }
      const double pressure_sum[3] = {ps0, ps1, ps2}, viscous_sum[3] = {dv0, dv1, dv2},
                   xsph_sum[3] = {xs0, xs1, xs2};
      pairs += pairs_i;
      if constexpr (Continuity) out.density_rate[i] = density_.finish(ti, density_sum);
      if constexpr (Momentum) {
        const double scale = pressure_.scale(ti);
        for (int a = 0; a < D; ++a)
          out.acceleration[i][a] = scale * pressure_sum[a] + viscous_sum[a] + gravity_[a];
      }
      if constexpr (xsph)
        for (int a = 0; a < D; ++a) out.xsph_velocity[i][a] = xsph_.finish(xsph_sum[a]);
    }
    out.pair_count = pairs;
  }

  KernelEvaluator<Kernel, D> kernel_;
  Vec<D> gravity_;
  Density density_{};
  Pressure pressure_{};
  terms::ArtificialViscosity<Weighting> artificial_viscosity_;
  terms::LaminarViscosity<Weighting> laminar_viscosity_;
  Xsph xsph_;
  std::array<double, max_phases> sound_speed_{};
  std::array<double, max_phases> dynamic_viscosity_{};
  std::vector<Source> source_;
};

// The loop for the configuration's optional terms (the one place they are branched on).
template <class Formulation, class Kernel, int D, bool AV, bool Visc>
std::unique_ptr<PairForces<D>> pick_xsph(const PhysicsConfig<D>& c) {
  if (c.xsph()) return std::make_unique<PairLoop<D, Kernel, Formulation, Options<AV, Visc, true>>>(c);
  return std::make_unique<PairLoop<D, Kernel, Formulation, Options<AV, Visc, false>>>(c);
}

template <class Formulation, class Kernel, int D, bool AV>
std::unique_ptr<PairForces<D>> pick_viscosity(const PhysicsConfig<D>& c) {
  if (c.laminar_viscosity()) return pick_xsph<Formulation, Kernel, D, AV, true>(c);
  return pick_xsph<Formulation, Kernel, D, AV, false>(c);
}

template <class Formulation, class Kernel, int D = 2>
std::unique_ptr<PairForces<D>> make_pair_loop(const PhysicsConfig<D>& c) {
  if (c.artificial_viscosity()) return pick_viscosity<Formulation, Kernel, D, true>(c);
  return pick_viscosity<Formulation, Kernel, D, false>(c);
}

}  // namespace sph::detail

namespace sph::detail {

template <class Formulation, class Kernel>
std::unique_ptr<PairForces<2>> pair_loop_for(const PhysicsConfig<2>& config) {
  return make_pair_loop<Formulation, Kernel>(config);
}

}  // namespace sph::detail
