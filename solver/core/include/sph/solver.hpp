#pragma once
// The time loop's engine: one step at a time, for any formulation and terms.
//
// Neighbours come from a list with a skin (PhysicsConfig::neighbour_skin),
// rebuilt, with the particles reordered by cell and the mirror particles
// re-chosen, when a particle may have moved more than half the skin. A pass
// of the right-hand side = pressure from the EOS, mirror particles refreshed,
// pair loop over the list, the full viscous stress's passes, surface tension. The integrator
// (integrators/integrator.hpp) advances the state and calls for the passes.
// Positions on a periodic axis are wrapped into the domain at rebuilds only (the
// list's image shifts hold until the next one), so between rebuilds a particle may
// lie outside by less than half the skin.
// Dummy walls (dummy_walls.hpp): their particles follow the mirror particles,
// are re-appended at each rebuild and get their state in every pass.
// Time step: dt = min(cfl h / max(c + |u|), f_force sqrt(h/|a|_max), f_visc h^2/nu_max),
// with each phase's sound speed at its largest current density; with surface
// tension the force limit also holds dt <= f_cap sqrt(rho_min h^3 / (2 pi sigma)).
//
// Checkpoints (checkpoint.cpp): write_state() saves everything the continuation
// depends on, and the constructor from a StateReader continues from it bitwise
// as if never interrupted: the fluid particles in their current order, the
// rates of the last evaluation (Verlet reuses them), the positions of the last
// list build (the list is rebuilt from them without reordering, so every sum
// runs in the same order), time, step, time step and counters.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/case.hpp"
#include "sph/cell_grid.hpp"
#include "sph/formulations/formulation.hpp"
#include "sph/integrators/integrator.hpp"
#include "sph/neighbour_list.hpp"
#include "sph/stability_monitor.hpp"
#include "sph/step_profile.hpp"
#include "sph/surface_tension.hpp"
#include "sph/viscous_stress.hpp"

namespace sph {

enum class TimeStepLimit { Acoustic = 0, Force = 1, Viscous = 2 };

class StateReader;
class StateWriter;

// A case the solver cannot run. `key` names the input that decides it when the
// core knows it (kernel, formulation, ...); `axis` is the domain axis (0 = x,
// 1 = y) whose length is at fault, or -1, so that a scene can name its key.
struct CaseError : std::invalid_argument {
  CaseError(std::string key, int axis, const std::string& what)
      : std::invalid_argument(what), key(std::move(key)), axis(axis) {}
  std::string key;
  int axis;
};

template <int D>
class Solver {
 public:
  explicit Solver(Case<D> c);
  // Continues from a checkpoint of a solver of the same case (the same scene and
  // parameters); throws CheckpointError if the state does not fit the case.
  Solver(Case<D> c, StateReader& state);

  // The checks of the constructor, without allocating anything: throws CaseError.
  static void validate(const Case<D>& c);
  void write_state(StateWriter& out) const;

  double time() const { return time_; }
  std::uint64_t step_count() const { return steps_; }
  const Particles<D>& particles() const { return case_.particles; }
  const std::vector<ParticleTag>& tags() const { return case_.tags; }
  const PhysicsConfig<D>& physics() const { return case_.physics; }
  const Boundaries<D>& boundaries() const { return case_.boundaries; }
  const Rates<D>& rates() const { return rates_; }
  const std::optional<Instability>& instability() const { return instability_; }

  // The stable time step for the current state, and which limit set it.
  double stable_time_step() const { return stable_dt_; }
  TimeStepLimit active_limit() const { return active_limit_; }
  const std::array<std::uint64_t, 3>& limit_counts() const { return limit_counts_; }
  double last_time_step() const { return last_dt_; }

  std::uint64_t evaluations() const { return evaluations_; }
  std::uint64_t neighbour_rebuilds() const { return rebuilds_; }
  std::uint64_t wall_reflections() const { return reflections_; }
  // Dummy walls: fluid particles found beyond a wall surface (summed over steps), the deepest.
  std::uint64_t wall_crossings() const { return crossings_; }
  double deepest_wall_crossing() const { return deepest_crossing_; }
  const DummyWalls<D>& dummy_walls() const { return dummy_walls_; }
  std::uint64_t pair_interactions() const { return pair_interactions_; }
  std::size_t peak_particle_count() const { return peak_particles_; }
  // The allocated bytes of the solver's arrays, by owner.
  std::vector<MemoryUse> memory_use() const;
  // Wall seconds by part of the step, summed over the steps so far (not checkpointed).
  StepProfile profile() const;

  // Advances by min(stable dt, dt_max). Returns false (and sets instability())
  // when the monitor ends the run.
  bool step(double dt_max);

 private:
  struct SetUpOnly {};
  Solver(Case<D> c, SetUpOnly);  // members built, case validated, set_up(): no state yet
  bool advance(double dt_max);  // step() without its timing
  void set_up();                           // everything but the state, after validate()
  void rebuild_list_at_built_positions();  // the list of the last rebuild, no reordering
  void evaluate(RatePart part);  // rates_ (the part named) at the current state
  NeighbourContext<D> context() const;  // what the pair loop and the passes read
  void prepare_sources(RatePart part = RatePart::All);  // pressure, mirror and wall particles
  void wrap_periodic();
  void update_fluid_pressure();  // p_i = EOS of its phase (rho_i)
  void rebuild();          // reorder by cell, choose mirror particles, build the neighbour list
  double max_displacement() const;
  void damp_velocities(double dt);  // until physics.start_damping_time
  bool reflect_through_walls();
  bool scan_and_limit();
  void reinitialise();

  Case<D> case_;
  GhostGenerator<D> ghosts_;
  DummyWalls<D> dummy_walls_;
  CellGrid<D> grid_;
  NeighbourList<D> list_;
  double list_radius_ = 0.0;
  std::vector<Vec<D>> built_position_;
  std::unique_ptr<PairForces<D>> forces_;
  FormulationTraits traits_;            // what the formulation needs around the loop
  std::vector<double> number_density_;  // sigma of every particle (number-density formulations)
  std::vector<Vec<D>> shift_;           // the light phase's transport-velocity shift
  std::unique_ptr<SurfaceTension<D>> surface_tension_;  // null when sigma = 0
  std::unique_ptr<ViscousStressTerm<D>> viscous_stress_;  // null unless viscous_stress = full
  StabilityMonitor<D> monitor_;
  std::vector<Eos> eos_;
  Rates<D> rates_;

  std::unique_ptr<Integrator<D>> integrator_;
  bool rates_fresh_ = false;  // all of rates_ belong to the current state

  std::vector<double> reinit_density_;

  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  double stable_dt_ = 0.0, last_dt_ = 0.0;
  TimeStepLimit active_limit_ = TimeStepLimit::Acoustic;
  std::array<std::uint64_t, 3> limit_counts_{};
  double last_max_speed_ = 0.0;
  std::uint64_t evaluations_ = 0, pair_interactions_ = 0, rebuilds_ = 0, reflections_ = 0;
  std::size_t peak_particles_ = 0;
  std::uint64_t crossings_ = 0;
  double deepest_crossing_ = 0.0;
  std::optional<Instability> instability_;
  StepProfile profile_;  // the pair loop's share includes the gather (profile() splits it)
};

extern template class Solver<2>;

}  // namespace sph
