#pragma once
// The fused pair loop: one gather pass over each fluid particle's neighbour
// list that evaluates every enabled pair term of a formulation (terms/*.hpp).
// Instantiated per (formulation, kernel) in generated translation units
// (solver/core/CMakeLists.txt), so they compile in parallel; within one, per
// combination of the optional terms a part of the right-hand side reads (the
// momentum part sees the viscosities, the continuity part XSPH and the density
// diffusion, whose gradient is computed or prescribed), so a term that is off is not
// compiled in.
//
// Besides the loop, the passes that precede it, each only for what needs it:
//   number density   sigma_i = sum_j W_ij (FormulationTraits::number_density; the solver
//                    runs it and mirrors it, before the pressure: rho = m sigma may follow)
//   density gradient the renormalised <grad rho>_i of delta-SPH, within each phase, before
//                    every continuity part while density_diffusion is on (antuono)
// and after the step the light phase's transport-velocity shift (Rezavand et al. 2020).
//
// Gather form: each fluid particle sums its own neighbours in the list's fixed
// order, so the result does not depend on the number of threads.

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "sph/boundaries.hpp"
#include "sph/constants.hpp"
#include "sph/detail/formulation_types.hpp"
#include "sph/detail/record_buffer.hpp"
#include "sph/kernel.hpp"
#include "sph/rates.hpp"
#include "sph/terms/continuity.hpp"
#include "sph/terms/density_diffusion.hpp"
#include "sph/terms/pressure_gradient.hpp"
#include "sph/terms/viscosity.hpp"
#include "sph/terms/xsph.hpp"

namespace sph::detail {

// The density diffusion's <grad rho>: none (no diffusion), computed by delta-SPH's pre-pass
// (antuono) or the phase's own, prescribed (fourtakas, molteni_colagrossi), which needs no
// per-particle field: every pair it counts is of one phase.
enum class DiffusionGradient { none, computed, prescribed };

// The optional terms a case switches on.
template <bool ArtificialViscosity, bool LaminarViscosity, bool Xsph, DiffusionGradient Diffusion>
struct Options {
  static constexpr bool artificial_viscosity = ArtificialViscosity;
  static constexpr bool laminar_viscosity = LaminarViscosity;
  static constexpr bool xsph = Xsph;
  static constexpr DiffusionGradient diffusion = Diffusion;
};

// The source record: the common fields, the mass where w is not m/rho, with the density
// diffusion V = m/rho, and with delta-SPH the density gradient.
template <int D, bool Mass, DiffusionGradient Diffusion>
struct SourceFor;
template <int D, bool Mass>
struct SourceFor<D, Mass, DiffusionGradient::none> {
  using type = std::conditional_t<Mass, terms::Source<D, terms::MassField>, terms::Source<D>>;
};
template <int D, bool Mass>
struct SourceFor<D, Mass, DiffusionGradient::prescribed> {
  using type = std::conditional_t<Mass, terms::Source<D, terms::MassField, terms::VolumeField>,
                                  terms::Source<D, terms::VolumeField>>;
};
template <int D, bool Mass>
struct SourceFor<D, Mass, DiffusionGradient::computed> {
  using type =
      std::conditional_t<Mass, terms::Source<D, terms::MassField, terms::DensityGradientField<D>>,
                         terms::Source<D, terms::DensityGradientField<D>>>;
};

// What a pass gathers per particle (fluid and mirror) besides the position and velocity
// the particles already hold: the formulation's weight and pressure term, the density, the
// phase as a double (so the vectorised loop can compare it), and with delta-SPH V = m/rho
// and the density gradient (which its pre-pass writes here). 32 bytes (64 with the
// delta-SPH fields) where a whole record, with a copy of x and u, was 64 (88): the
// particle state is not copied. Padded to a power of two: a record that straddles cache lines
// cost the dam break (56 unpadded bytes) a further ~5% (docs/performance.md).
template <int D, bool Gradient>
struct alignas(32) Gathered {
  double w, P, rho, phase;
};
template <int D>
struct alignas(64) Gathered<D, true> {
  double w, P, rho, phase;
  double volume;
  double density_gradient[D];
};

// The source record of neighbour j, assembled where the loop reads it: x, u (and m) from
// the particles, the rest from the pass's gathered fields. Every value is the one a
// gathered copy of the whole record held, so the sums are bitwise those of a copy. Where the
// fields hold no volume (prescribed gradients) V = m/rho is the weight itself if the
// formulation weighs by volume (the same quotient, so the same bits), else divided here.
template <int D, class Source, class G, bool WeightIsVolume = false>
struct SourceReader {
  const Vec<D>* x;
  const Vec<D>* u;
  const double* m;
  const G* gathered;

  Source operator()(std::size_t j) const {
    Source s;
    for (int a = 0; a < D; ++a) {
      s.x[a] = x[j][a];
      s.u[a] = u[j][a];
    }
    s.rho = gathered[j].rho;
    s.w = gathered[j].w;
    s.P = gathered[j].P;
    s.phase = gathered[j].phase;
    if constexpr (std::is_base_of_v<terms::MassField, Source>) s.m = m[j];
    if constexpr (std::is_base_of_v<terms::DensityGradientField<D>, Source>) {
      s.volume = gathered[j].volume;
      for (int a = 0; a < D; ++a) s.density_gradient[a] = gathered[j].density_gradient[a];
    } else if constexpr (std::is_base_of_v<terms::VolumeField, Source>) {
      if constexpr (WeightIsVolume)
        s.volume = s.w;
      else
        s.volume = m[j] / s.rho;
    }
    return s;
  }
};

// Everything the loops of one formulation and kernel read: the terms (built from the
// configuration), the per-phase tables and the scratch of the passes.
template <int D, class Kernel, class Formulation>
struct LoopState {
  using Types = FormulationTypes<Formulation>;
  using Weighting = typename Types::Weighting;
  using Xsph = terms::Xsph<Weighting, typename Types::XsphFilter>;

  explicit LoopState(const PhysicsConfig<D>& config)
      : kernel_(config.h),
        gravity_(config.gravity),
        pressure_(config),
        artificial_viscosity_{config.h, viscous_regularisation * config.h * config.h,
                              config.artificial_viscosity_alpha, config.artificial_viscosity_beta},
        laminar_viscosity_{viscous_regularisation * config.h * config.h},
        xsph_{config.xsph_epsilon},
        diffusion_{config.density_diffusion * config.h} {
    if (config.phases.size() > max_phases)
      throw std::invalid_argument("phases: at most 4 phases are supported");
    for (std::size_t a = 0; a < config.phases.size(); ++a) {
      sound_speed_[a] = config.phases[a].eos.sound_speed0();
      dynamic_viscosity_[a] = config.phases[a].dynamic_viscosity();
      eos_[a] = config.phases[a].eos;
      heaviest_ = std::max(heaviest_, config.phases[a].eos.rho0());
      if (config.density_diffusion_model == DensityDiffusionModel::Fourtakas)
        prescribed_gradient_[a] = (eos_[a].rho0() / (sound_speed_[a] * sound_speed_[a])) * gravity_;
    }
    phase_count_ = config.phases.size();
  }

  KernelEvaluator<Kernel, D> kernel_;
  Vec<D> gravity_;
  typename Types::Density density_{};
  typename Types::Pressure pressure_;
  terms::ArtificialViscosity<Weighting> artificial_viscosity_;
  typename Types::Viscosity laminar_viscosity_;
  Xsph xsph_;
  terms::DensityDiffusion diffusion_;
  std::array<Vec<D>, max_phases> prescribed_gradient_{};  // per phase: fourtakas' (else zero)
  std::array<double, max_phases> sound_speed_{};
  std::array<double, max_phases> dynamic_viscosity_{};
  std::array<Eos, max_phases> eos_{};
  double heaviest_ = 0.0;
  std::size_t phase_count_ = 0;
  double gather_seconds_ = 0.0;
  // The gathered fields of the current part: without or with the delta-SPH fields (whose
  // pre-pass writes the density gradient into them).
  RecordBuffer sources_;
};

// The periodic image shifts in plain doubles, read through a pointer by the vectorised loops:
// GCC gathers from that, not from an array the parallel region shares.
template <int D>
struct ShiftTable {
  explicit ShiftTable(const NeighbourList<D>& list) {
    for (int c = 0; c < NeighbourList<D>::max_shifts; ++c)
      for (int a = 0; a < D; ++a) shifts[c][a] = list.shifts()[c][a];
  }
  double shifts[NeighbourList<D>::max_shifts][D];
};

// sigma_i = sum_j W_ij over the whole list of i (self included), one SIMD lane per neighbour
// as in the pair loop (a scalar loop here cost more than both parts of a step together).
template <int D, class Kernel, class F, bool Periodic>
void number_density_pass(const LoopState<D, Kernel, F>& state, const NeighbourContext<D>& context,
                         std::vector<double>& sigma) {
  const Particles<D>& p = context.particles;
  const NeighbourList<D>& list = context.neighbours;
  sigma.resize(p.size());
  const ShiftTable<D> table(list);
  const double(*const shift_of)[D] = table.shifts;
  const Vec<D>* x = p.position.data();
  const auto& kernel = state.kernel_;
  auto neighbours_of = list.reader();
#pragma omp parallel for schedule(static, 256) firstprivate(neighbours_of)
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    double xi[D];
    for (int a = 0; a < D; ++a) xi[a] = x[i][a];
    double s = 0.0;
    const std::span<const std::uint32_t> neighbours = neighbours_of(i);
    const std::uint32_t* entries = neighbours.data();
    const std::uint32_t last = static_cast<std::uint32_t>(neighbours.size());
#pragma omp simd reduction(+ : s)
    for (std::uint32_t e = 0; e < last; ++e) {
      const std::uint32_t entry = entries[e];
      const std::uint32_t j = entry & NeighbourList<D>::index_mask;
      [[maybe_unused]] const int code = static_cast<int>(entry >> NeighbourList<D>::index_bits);
      double r2 = 0.0;
      for (int a = 0; a < D; ++a) {
        double d = xi[a] - x[j][a];
        if constexpr (Periodic) d -= shift_of[code][a];
        r2 += d * d;
      }
      s += kernel.value(std::sqrt(r2));  // 0 beyond the support
    }
    sigma[i] = s;
  }
}

// delta-SPH: <grad rho>_i = L_i sum_{j same phase} (rho_j - rho_i) grad W_ij V_j,
// L_i = [sum_{j same phase} x_ji (x) grad W_ij V_j]^-1 (symmetric: -F V x_ij x_ij^T).
// Where the matrix is singular (|det| below 1e-6 of the product of its diagonal: fewer than
// two independent same-phase directions) the gradient is set to zero, leaving the
// Molteni-Colagrossi term. Mirror particles: the source's gradient mirrored, except its
// hydrostatic part rho g/c^2, which continues through the wall as the images' pressure does
// (boundaries.hpp): g_image = M (g - h) + h, h = rho_i g / c(rho_i)^2.
// It reads the sources as the pair loop does (x, rho, V = m/rho, phase) and sums like it, one
// SIMD lane per neighbour (the other phase masked to zero), into the gathered fields' own
// density_gradient: fluid particle i writes only its own, which no other reads in the pass.
template <int D, class Kernel, class F, bool Periodic, class Source, class G, bool W>
void density_gradient_pass(LoopState<D, Kernel, F>& state, const NeighbourContext<D>& context,
                           const SourceReader<D, Source, G, W>& source, G* gathered,
                           const double (*shifts)[D]) {
  static_assert(D == 2, "the density-gradient pre-pass is written for 2D");
  const Particles<D>& p = context.particles;
  const NeighbourList<D>& list = context.neighbours;
  const auto g = [gathered](std::size_t j) -> double (&)[D] {
    return gathered[j].density_gradient;
  };
  const auto set = [&g](std::size_t j, const Vec<D>& v) {
    for (int a = 0; a < D; ++a) g(j)[a] = v[a];
  };
  const auto get = [&g](std::size_t j) {
    Vec<D> v;
    for (int a = 0; a < D; ++a) v[a] = g(j)[a];
    return v;
  };
  const auto& kernel = state.kernel_;
  auto neighbours_of = list.reader();
#pragma omp parallel for schedule(runtime) firstprivate(neighbours_of)  // sph/schedule.hpp
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    const double phase_i = gathered[i].phase, rho_i = p.density[i];
    const double x0 = p.position[i][0], x1 = p.position[i][1];
    double a00 = 0.0, a01 = 0.0, a11 = 0.0, b0 = 0.0, b1 = 0.0;
    const std::span<const std::uint32_t> neighbours = neighbours_of(i);
    const std::uint32_t* entries = neighbours.data();
    const std::uint32_t last = static_cast<std::uint32_t>(neighbours.size());
#pragma omp simd reduction(+ : a00, a01, a11, b0, b1)
    for (std::uint32_t e = 0; e < last; ++e) {
      const std::uint32_t entry = entries[e];
      const Source s = source(entry & NeighbourList<D>::index_mask);
      double d0 = x0 - s.x[0], d1 = x1 - s.x[1];
      if constexpr (Periodic) {
        const int code = static_cast<int>(entry >> NeighbourList<D>::index_bits);
        d0 -= shifts[code][0];
        d1 -= shifts[code][1];
      }
      const double same_phase = s.phase == phase_i;
      const double FV = same_phase * kernel.gradient_factor(std::sqrt(d0 * d0 + d1 * d1)) * s.volume;
      a00 -= FV * d0 * d0;
      a01 -= FV * d0 * d1;
      a11 -= FV * d1 * d1;
      const double c = (s.rho - rho_i) * FV;
      b0 += c * d0;
      b1 += c * d1;
    }
    // The fused multiply-adds are written out: left to the compiler, which products it
    // fuses depends on the code around (it changed with the neighbour-list reader), and
    // with it the last bit of g.
    const double a00a11 = a00 * a11;
    const double det = std::fma(-a01, a01, a00a11);
    const bool regular = std::abs(det) > 1e-6 * std::abs(a00a11);
    g(i)[0] = regular ? std::fma(a11, b0, -(a01 * b1)) / det : 0.0;
    g(i)[1] = regular ? std::fma(a00, b1, -(a01 * b0)) / det : 0.0;
  }
  // The images and the wall particles, each from its own source: in parallel, results the same.
  const bool hydrostatic = norm2(state.gravity_) > 0.0;
  const std::size_t images = context.ghosts ? context.ghosts->images() : 0;
  if (images > 0) {
    const GhostGenerator<D>& ghosts = *context.ghosts;
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < images; ++k) {
      const std::uint32_t s = ghosts.source(k);
      Vec<D> h{};
      if (hydrostatic) {
        const double c = state.eos_[p.phase[s]].sound_speed(p.density[s]);
        h = (p.density[s] / (c * c)) * state.gravity_;
      }
      set(p.fluid_count + k, ghosts.mirror_vector(k, get(s) - h) + h);
    }
  }
  // Dummy wall particles (after the images): their state is the hydrostatic extrapolation
  // of Adami's eq. 27 (fixed walls), so their gradient is its hydrostatic part rho g / c^2.
#pragma omp parallel for schedule(static)
  for (std::size_t j = p.fluid_count + images; j < p.size(); ++j) {
    Vec<D> h{};
    if (hydrostatic) {
      const double c = state.eos_[p.phase[j]].sound_speed(p.density[j]);
      h = (p.density[j] / (c * c)) * state.gravity_;
    }
    set(j, h);
  }
}

// The loop over the neighbours of every fluid particle, for the part (Momentum,
// Continuity) and the optional terms Opt. `keep_xsph`: the XSPH velocity is stored (the
// momentum part leaves the last continuity part's in place).
template <class Opt, bool Momentum, bool Continuity, bool Periodic, int D, class Kernel, class F>
void pair_loop(LoopState<D, Kernel, F>& state, const NeighbourContext<D>& context, Rates<D>& out,
               bool keep_xsph) {
  using Types = FormulationTypes<F>;
  using Weighting = typename Types::Weighting;
  constexpr bool xsph = Opt::xsph && Continuity;
  constexpr DiffusionGradient gradient = Continuity ? Opt::diffusion : DiffusionGradient::none;
  constexpr bool diffusion = gradient != DiffusionGradient::none;
  constexpr bool computed_gradient = gradient == DiffusionGradient::computed;
  constexpr bool viscous = Momentum && (Opt::artificial_viscosity || Opt::laminar_viscosity);
  using Source = typename SourceFor<D, Types::number_density, gradient>::type;
  using G = Gathered<D, computed_gradient>;
  using Target = terms::Target<D>;
  const Particles<D>& p = context.particles;

  // Gather what the particles do not hold.
  const std::span<G> gathered = state.sources_.template as<G>(p.size());
  const auto gather_start = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static)
  for (std::size_t j = 0; j < p.size(); ++j) {
    G& s = gathered[j];
    if constexpr (Types::number_density) {
      s.w = Weighting::volume(context.number_density[j]);
      s.P = Weighting::pressure_term_of_volume(p.pressure[j], s.w);
    } else {
      s.w = Weighting::weight(p.mass[j], p.density[j]);
      s.P = Weighting::pressure_term(p.pressure[j], p.density[j]);
    }
    s.rho = p.density[j];
    s.phase = p.phase[j];
    if constexpr (computed_gradient) s.volume = p.mass[j] / p.density[j];
  }
  constexpr bool weight_is_volume = std::is_same_v<Weighting, terms::VolumeWeighting>;
  const SourceReader<D, Source, G, weight_is_volume> source{p.position.data(), p.velocity.data(),
                                                            p.mass.data(), gathered.data()};
  state.gather_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - gather_start).count();
  out.resize(p.fluid_count, keep_xsph);

  const NeighbourList<D>& list = context.neighbours;
  const ShiftTable<D> table(list);
  if constexpr (computed_gradient)
    density_gradient_pass<D, Kernel, F, Periodic>(state, context, source, gathered.data(),
                                                  table.shifts);
  const double(*const shift_of)[D] = table.shifts;
  const G* own = gathered.data();
  const std::size_t fluid = p.fluid_count;
  const double support2 = state.kernel_.support2();
  const auto& kernel = state.kernel_;
  const auto& density_term = state.density_;
  const auto& pressure_term = state.pressure_;
  const auto& artificial_viscosity = state.artificial_viscosity_;
  const auto& laminar_viscosity = state.laminar_viscosity_;
  const auto& xsph_term = state.xsph_;
  const auto& diffusion_term = state.diffusion_;
  std::uint64_t pairs = 0;

  auto neighbours_of = list.reader();
  // The deal is the run's (sph/schedule.hpp: static unless OMP_SCHEDULE says otherwise).
  // Each particle's sum is one thread's, in the list's order: no result depends on it.
#pragma omp parallel for schedule(runtime) reduction(+ : pairs) firstprivate(neighbours_of)
  for (std::size_t i = 0; i < fluid; ++i) {
    Target ti;
    for (int a = 0; a < D; ++a) {
      ti.x[a] = p.position[i][a];
      ti.u[a] = p.velocity[i][a];
    }
    ti.rho = p.density[i];
    ti.P = own[i].P;
    ti.w = own[i].w;
    ti.m = p.mass[i];
    ti.phase = p.phase[i];
    ti.c = state.sound_speed_[ti.phase];
    ti.mu = state.dynamic_viscosity_[ti.phase];
    ti.phase_real = ti.phase;
    ti.phase_sound_speed = state.sound_speed_.data();
    ti.phase_viscosity = state.dynamic_viscosity_.data();
    double gi[3] = {0.0, 0.0, 0.0};  // <grad rho>_i (density diffusion)
    if constexpr (computed_gradient)
      for (int a = 0; a < D; ++a) gi[a] = own[i].density_gradient[a];
    // Prescribed: <grad rho>_i + <grad rho>_j is twice the phase's wherever the pair counts.
    double gij[3] = {0.0, 0.0, 0.0};
    if constexpr (gradient == DiffusionGradient::prescribed)
      for (int a = 0; a < D; ++a)
        gij[a] = state.prescribed_gradient_[ti.phase][a] + state.prescribed_gradient_[ti.phase][a];
    // Named scalar accumulators, one per channel component (the third is unused
    // in 2D), so that the loop vectorises: one lane per neighbour.
    double density_sum = 0.0, diffusion_sum = 0.0;
    double ps0 = 0.0, ps1 = 0.0, ps2 = 0.0;  // pressure
    double dv0 = 0.0, dv1 = 0.0, dv2 = 0.0;  // viscous
    double xs0 = 0.0, xs1 = 0.0, xs2 = 0.0;  // XSPH
    std::uint64_t pairs_i = 0;
    const std::span<const std::uint32_t> neighbours = neighbours_of(i);
    const std::uint32_t* entries = neighbours.data();
    const std::uint32_t first = 0, last = static_cast<std::uint32_t>(neighbours.size());

#pragma omp simd reduction(+ : density_sum, diffusion_sum, pairs_i, ps0, ps1, ps2, dv0, dv1, dv2, xs0, xs1, xs2)
    for (std::uint32_t e = first; e < last; ++e) {
      const std::uint32_t entry = entries[e];
      const Source s = source(entry & NeighbourList<D>::index_mask);
      double d[3] = {0.0, 0.0, 0.0}, uij[3] = {0.0, 0.0, 0.0};  // x_ij, u_ij
      double r2 = 0.0, ud = 0.0;
      // A signed index: GCC gathers with 32-bit signed (or 64-bit) indices, not unsigned ones.
      [[maybe_unused]] const int code = static_cast<int>(entry >> NeighbourList<D>::index_bits);
      for (int a = 0; a < D; ++a) {
        d[a] = ti.x[a] - s.x[a];
        if constexpr (Periodic) d[a] -= shift_of[code][a];
        uij[a] = ti.u[a] - s.u[a];
        r2 += d[a] * d[a];
        ud += uij[a] * d[a];
      }
      pairs_i += r2 < support2;
      const double dist = std::sqrt(r2);
      const double grad = kernel.gradient_factor(dist);  // 0 beyond the support
      if constexpr (Continuity) density_sum += density_term.pair(ti, s, ud, dist, grad);
      if constexpr (diffusion) {
        double g_dot_x = 0.0;
        if constexpr (computed_gradient)
          for (int a = 0; a < D; ++a) g_dot_x += (gi[a] + s.density_gradient[a]) * d[a];
        else
          for (int a = 0; a < D; ++a) g_dot_x += gij[a] * d[a];
        diffusion_sum += diffusion_term.pair(ti, s, g_dot_x, grad);
      }
      if constexpr (Momentum) {
        const double f = pressure_term.pair(ti, s, ud, dist, grad);
        ps0 += f * d[0];
        ps1 += f * d[1];
        ps2 += f * d[2];
      }
      if constexpr (viscous) {
        double along_x = 0.0, along_u = 0.0;  // viscous force = along_x x_ij + along_u u_ij
        if constexpr (Opt::artificial_viscosity)
          along_x = artificial_viscosity.pair(ti, s, ud, r2, grad);
        if constexpr (Opt::laminar_viscosity) along_u = laminar_viscosity.pair(ti, s, r2, grad);
        dv0 += along_x * d[0] + along_u * uij[0];
        dv1 += along_x * d[1] + along_u * uij[1];
        dv2 += along_x * d[2] + along_u * uij[2];
      }
      if constexpr (xsph) {
        const double factor = xsph_term.pair(ti, s, kernel.value(dist));
        xs0 -= factor * uij[0];
        xs1 -= factor * uij[1];
        xs2 -= factor * uij[2];
      }
    }
    const double pressure_sum[3] = {ps0, ps1, ps2}, viscous_sum[3] = {dv0, dv1, dv2},
                 xsph_sum[3] = {xs0, xs1, xs2};
    pairs += pairs_i;
    if constexpr (Continuity) {
      if constexpr (diffusion)
        out.density_rate[i] =
            density_term.finish(ti, density_sum) + diffusion_term.finish(ti, diffusion_sum);
      else
        out.density_rate[i] = density_term.finish(ti, density_sum);
    }
    if constexpr (Momentum) {
      const double scale = pressure_term.scale(ti);
      for (int a = 0; a < D; ++a)
        out.acceleration[i][a] = scale * pressure_sum[a] + viscous_sum[a] + state.gravity_[a];
    }
    if constexpr (xsph)
      for (int a = 0; a < D; ++a) out.xsph_velocity[i][a] = xsph_term.finish(xsph_sum[a]);
  }
  out.pair_count = pairs;
}

// Rezavand et al. 2020, the transport-velocity correction of the light phase, once per
// step as SPHinXsys (2021) applies it: every particle of a phase lighter than the heaviest
// moves by
//   dx_i = (dt^2/2) a_b,i,   a_b,i = -(2 p_b / rho_i) sum_j V_j grad W_ij  (all neighbours),
//   p_b = 10 rho0_k U_k^2,   U_k the phase's current largest speed,
// towards where the kernel sum is even (positions only: no momentum). The other phases stay.
template <int D, class Kernel, class F, bool Periodic>
void light_phase_shift_pass(LoopState<D, Kernel, F>& state, const NeighbourContext<D>& context,
                            double dt, std::vector<Vec<D>>& shift) {
  const Particles<D>& p = context.particles;
  const NeighbourList<D>& list = context.neighbours;
  std::array<double, max_phases> speed2{};
  for (std::size_t i = 0; i < p.fluid_count; ++i)  // serial: a max is order-independent anyway
    speed2[p.phase[i]] = std::max(speed2[p.phase[i]], norm2(p.velocity[i]));
  std::array<double, max_phases> factor{};  // dt^2 p_b (0 for the heaviest phase)
  for (std::size_t k = 0; k < state.phase_count_; ++k)
    if (state.eos_[k].rho0() < state.heaviest_)
      factor[k] = dt * dt * 10.0 * state.eos_[k].rho0() * speed2[k];
  shift.assign(p.fluid_count, Vec<D>{});
  static_assert(D == 2, "the light phase's shift pass is written for 2D");
  const ShiftTable<D> table(list);
  const double(*const shift_of)[D] = table.shifts;
  const Vec<D>* x = p.position.data();
  const double* m = p.mass.data();
  const double* rho = p.density.data();
  const auto& kernel = state.kernel_;
  auto neighbours_of = list.reader();
#pragma omp parallel for schedule(static, 256) firstprivate(neighbours_of)
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    const double f = factor[p.phase[i]];
    if (f == 0.0) continue;
    const double x0 = x[i][0], x1 = x[i][1];
    double s0 = 0.0, s1 = 0.0;
    const std::span<const std::uint32_t> neighbours = neighbours_of(i);
    const std::uint32_t* entries = neighbours.data();
    const std::uint32_t last = static_cast<std::uint32_t>(neighbours.size());
#pragma omp simd reduction(+ : s0, s1)
    for (std::uint32_t e = 0; e < last; ++e) {
      const std::uint32_t entry = entries[e];
      const std::uint32_t j = entry & NeighbourList<D>::index_mask;
      [[maybe_unused]] const int code = static_cast<int>(entry >> NeighbourList<D>::index_bits);
      double d0 = x0 - x[j][0], d1 = x1 - x[j][1];
      if constexpr (Periodic) {
        d0 -= shift_of[code][0];
        d1 -= shift_of[code][1];
      }
      const double c = kernel.gradient_factor(std::sqrt(d0 * d0 + d1 * d1)) * m[j] / rho[j];
      s0 += c * d0;
      s1 += c * d1;
    }
    Vec<D> sum;
    sum[0] = s0;
    sum[1] = s1;
    shift[i] = (-f / rho[i]) * sum;
  }
}

template <int D, class Kernel, class Formulation, class Opt>
class PairLoop final : public PairForces<D> {
  using Types = FormulationTypes<Formulation>;
  // The options each part reads: the momentum part is the same loop whatever XSPH and the
  // density diffusion, the continuity part whatever the viscosities (fewer instantiations).
  using MomentumOpt =
      Options<Opt::artificial_viscosity, Opt::laminar_viscosity, false, DiffusionGradient::none>;
  using ContinuityOpt = Options<false, false, Opt::xsph, Opt::diffusion>;

 public:
  explicit PairLoop(const PhysicsConfig<D>& config) : state_(config) {}

  std::size_t bytes() const override {
    return state_.sources_.bytes();
  }

  void evaluate(const NeighbourContext<D>& context, Rates<D>& out, RatePart part) override {
    if (context.neighbours.periodic()) return dispatch<true>(context, out, part);
    return dispatch<false>(context, out, part);
  }
  void number_density(const NeighbourContext<D>& context, std::vector<double>& sigma) override {
    if (context.neighbours.periodic())
      return number_density_pass<D, Kernel, Formulation, true>(state_, context, sigma);
    return number_density_pass<D, Kernel, Formulation, false>(state_, context, sigma);
  }
  bool light_phase_shift(const NeighbourContext<D>& context, double dt,
                         std::vector<Vec<D>>& shift) override {
    if constexpr (Types::light_phase_transport_velocity) {
      if (context.neighbours.periodic())
        light_phase_shift_pass<D, Kernel, Formulation, true>(state_, context, dt, shift);
      else
        light_phase_shift_pass<D, Kernel, Formulation, false>(state_, context, dt, shift);
      return true;
    }
    return false;
  }
  double gather_seconds() const override { return state_.gather_seconds_; }

 private:
  template <bool Periodic>
  void dispatch(const NeighbourContext<D>& context, Rates<D>& out, RatePart part) {
    if constexpr (Types::number_density)
      if (!context.number_density)
        throw std::logic_error(
            "pair loop: this formulation needs the number density (FormulationTraits)");
    switch (part) {
      case RatePart::All:
        return pair_loop<Opt, true, true, Periodic>(state_, context, out, Opt::xsph);
      case RatePart::Momentum:
        return pair_loop<MomentumOpt, true, false, Periodic>(state_, context, out, Opt::xsph);
      case RatePart::Continuity:
        return pair_loop<ContinuityOpt, false, true, Periodic>(state_, context, out, Opt::xsph);
    }
  }

  LoopState<D, Kernel, Formulation> state_;
};

// The loop for the configuration's optional terms (the one place they are branched on).
template <class Formulation, class Kernel, int D, bool AV, bool Visc, bool Xsph>
std::unique_ptr<PairForces<D>> pick_diffusion(const PhysicsConfig<D>& c) {
  if (c.density_diffusion_on()) {
    if constexpr (FormulationTypes<Formulation>::summation)
      throw std::invalid_argument(fmt::format(
          "density_diffusion: formulation '{}' sums its density (rho = m sigma): there is no "
          "continuity equation to diffuse; set density_diffusion = 0",
          Formulation::info.name));
    else if (c.density_diffusion_model == DensityDiffusionModel::Antuono)
      return std::make_unique<
          PairLoop<D, Kernel, Formulation, Options<AV, Visc, Xsph, DiffusionGradient::computed>>>(
          c);
    else
      return std::make_unique<
          PairLoop<D, Kernel, Formulation, Options<AV, Visc, Xsph, DiffusionGradient::prescribed>>>(
          c);
  }
  return std::make_unique<
      PairLoop<D, Kernel, Formulation, Options<AV, Visc, Xsph, DiffusionGradient::none>>>(c);
}

template <class Formulation, class Kernel, int D, bool AV, bool Visc>
std::unique_ptr<PairForces<D>> pick_xsph(const PhysicsConfig<D>& c) {
  if (c.xsph()) return pick_diffusion<Formulation, Kernel, D, AV, Visc, true>(c);
  return pick_diffusion<Formulation, Kernel, D, AV, Visc, false>(c);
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
