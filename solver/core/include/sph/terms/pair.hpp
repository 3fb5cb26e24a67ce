#pragma once
// What a pair term sees. The fused pair loop (sph/detail/pair_loop.hpp)
// gathers one `Source` record per neighbour j, forms the pair geometry once,
// and hands every enabled term the target i, the source j and the scalars of
// the pair it reads (by value: GCC contracts and vectorises scalars passed so
// exactly as if written in the loop, which keeps results bitwise stable; a
// struct of them is not). A term returns coefficients that the loop
// accumulates into a few named channels:
//
//   density    scalar           sum_j c                 (continuity, eqs. 6 / 10)
//   pressure   along x_ij       sum_j c x_ij            (pressure gradient, eqs. 8 / 11)
//   viscous    along x_ij, u_ij sum_j (c_x x_ij + c_u u_ij)   (artificial and laminar viscosity)
//   xsph       along u_j - u_i  sum_j c (u_j - u_i)     (the seed paper's XSPH)
//
// and the channel's owner term turns the sum into the rate in its `finish`.
// Terms return plain doubles, never vectors, so the loop vectorises with one
// lane per neighbour (named scalar reductions: GCC vectorises those, not
// reductions over structs or arrays). The pair scalars are
//   ud = u_ij . x_ij,  r2 = |x_ij|^2,  r = |x_ij|,  grad = (dW/dr)/r (grad_i W_ij = grad x_ij),
//   W = W_ij.
// Terms are templates on the target and source types (the source record grows
// by the extra fields a formulation or an optional term needs, see `Source`).

#include <cstdint>

#include "sph/particles.hpp"

namespace sph::terms {

// Where a term's contribution goes.
enum class Channel { Density, Pressure, Viscous, Xsph };

// Which pass of the right-hand side a term belongs to: the Verlet scheme needs
// the acceleration and the density rate at different states.
enum class Part { Momentum, Continuity };

// One neighbour as the loop reads it: assembled in registers from the particles' x and u
// and the pass's gathered fields (detail/pair_loop.hpp: SourceReader), never stored whole.
// `w` and `P` are the formulation's weight and pressure term of the particle.
// The phase's constants (its reference sound speed and viscosity) are not in the
// record: a term reads them from the target's per-phase tables (source_sound_speed,
// source_viscosity below), which costs a lookup in a 4-entry table and saves 16 bytes a
// neighbour.
// `Extra...` are records of fields that only some formulations or optional terms
// read (below); they are empty bases when absent, so the record keeps its size.
template <int D, class... Extra>
struct Source : Extra... {
  double x[D], u[D];
  double w, P, rho;
  double phase;  // as a double, so the vectorised loop can compare it
};

// Extra source fields.
// The particle's own mass, where the weight w is not m/rho (number-density volumes).
struct MassField {
  double m;
};
// The density diffusion: V = m/rho; with delta-SPH also its renormalised density gradient.
struct VolumeField {
  double volume;
};
template <int D>
struct DensityGradientField : VolumeField {
  double density_gradient[D];
};

// The target particle i.
template <int D>
struct Target {
  double x[D], u[D];
  double rho, P;
  double w;  // the formulation's weight of i (its volume in the number-density formulations)
  double m;  // mass
  double c, mu;
  PhaseId phase;
  double phase_real;  // phase as a double, to compare with Source::phase
  const double* phase_sound_speed;  // per phase: the reference sound speed c0
  const double* phase_viscosity;    // per phase: the dynamic viscosity
};

// The source's phase constants, from the target's tables.
template <class T, class S>
double source_sound_speed(const T& i, const S& j) {
  return i.phase_sound_speed[static_cast<int>(j.phase)];
}
template <class T, class S>
double source_viscosity(const T& i, const S& j) {
  return i.phase_viscosity[static_cast<int>(j.phase)];
}

// The viscous channel's force is c_x x_ij + c_u u_ij; a viscous term gives one coefficient.
enum class ViscousDirection { AlongSeparation, AlongVelocity };

}  // namespace sph::terms
