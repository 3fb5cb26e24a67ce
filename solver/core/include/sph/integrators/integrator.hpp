#pragma once
// Time integrators: one type per scheme, registered by name (integrators.cpp).
// An integrator advances the fluid particles by dt, evaluating the right-hand
// side through the solver as often as its scheme needs:
//   verlet               1 evaluation/step (a momentum pass and a continuity pass), second order:
//                        Stormer-Verlet in (rho, v) around a drift-kick-drift of the positions
//   predictor_corrector  2 evaluations/step, explicit midpoint rule
//   rk4                  4 evaluations/step, classical Runge-Kutta
// Positions move with the transport velocity u + XSPH velocity.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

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
};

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
