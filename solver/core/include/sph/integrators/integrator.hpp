#pragma once
// Time integrators: one type per scheme, registered by name (integrators.cpp).
// An integrator advances the fluid particles by dt, evaluating the right-hand
// side through the solver as often as its scheme needs:
//   verlet               1 evaluation/step (a momentum pass and a continuity pass), second order:
//                        Stormer-Verlet in (rho, v) around a drift-kick-drift of the positions
//   predictor_corrector  2 evaluations/step, explicit midpoint rule
//   rk4                  4 evaluations/step, classical Runge-Kutta
//   verlet_leapfrog      1 evaluation/step (one fused pass): the two-step Verlet of SPHysics
//                        and DualSPHysics, with an Euler step every 40 steps
// Positions move with the transport velocity u + XSPH velocity.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "sph/checkpoint.hpp"
#include "sph/particles.hpp"
#include "sph/rates.hpp"

namespace sph {

// What an integrator sees of the solver: the state, the rates of the last
// evaluation, and the evaluation itself (overwrites the part of `rates` named).
template <int D>
struct Stepping {
  Particles<D>& particles;
  Rates<D>& rates;
  std::function<void(RatePart)> evaluate;
  bool xsph = false;                // positions move with u + rates.xsph_velocity
  bool velocity_dependent = false;  // some force depends on the velocity (viscosities)
  // false: the density is a summation (FormulationTraits::density_by_summation), set by every
  // evaluation; rates.density_rate is its time derivative, reported, and must not be integrated.
  bool integrate_density = true;
};

template <int D>
class Integrator {
 public:
  virtual ~Integrator() = default;
  // Multi-stage schemes start from all rates at the current state; Verlet reuses
  // the last step's.
  virtual bool needs_rates_at_start() const = 0;
  // Advances by dt. Afterwards `rates` may belong to another state (see needs_rates_at_start).
  virtual void step(Stepping<D>& s, double dt) = 0;
  // Bytes of the scheme's own state (the copies of the state at the step's start).
  virtual std::size_t bytes() const = 0;

  // A scheme that carries fluid-particle state from one step to the next (the two-step
  // Verlet's y_{n-1}) reorders it with the particles, through the solver's scratch buffer...
  virtual void reorder(const std::uint32_t* /*permutation*/, std::size_t /*n*/,
                       std::vector<Vec<D>>& /*scratch*/) {}
  // ...starts its sequence again where the solver changed the state between steps (density
  // re-initialisation, a reflection through a wall), and saves it in checkpoints.
  virtual void restart() {}
  virtual void write_state(StateWriter& /*out*/) const {}
  virtual void read_state(StateReader& /*in*/, std::size_t /*fluid_count*/) {}
};

// v[k] = v[permutation[k]] for k < n, through one buffer of n vectors shared by every field.
template <class T, int D>
void apply_permutation(const std::uint32_t* permutation, std::size_t n, std::vector<T>& v,
                       std::vector<Vec<D>>& scratch) {
  static_assert(std::is_trivially_copyable_v<T> && sizeof(T) <= sizeof(Vec<D>));
  if (v.size() < n) return;  // a field that is not in use
  scratch.resize(n);
  auto* out = reinterpret_cast<std::byte*>(scratch.data());
  for (std::size_t k = 0; k < n; ++k)
    std::memcpy(out + k * sizeof(T), &v[permutation[k]], sizeof(T));
  std::memcpy(v.data(), out, n * sizeof(T));
}

struct IntegratorInfo {
  std::string_view name;
  std::string_view description;
  int evaluations_per_step;
  std::string_view reference;
  std::unique_ptr<Integrator<2>> (*make)();
};

const std::vector<IntegratorInfo>& integrators();
std::vector<std::string> integrator_names();
// std::invalid_argument "integrator: unknown 'x' (expected one of ...)" for an unknown name.
const IntegratorInfo& integrator(std::string_view name);

}  // namespace sph
