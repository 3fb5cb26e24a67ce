// The solver's part of a checkpoint (solver.hpp, "Checkpoints"). Ghost
// particles are not saved: they are a function of the fluid particles, chosen
// at the last list build and refreshed before every pass.

#include "sph/checkpoint.hpp"

#include <algorithm>

#include "sph/solver.hpp"

namespace sph {

template <int D>
void Solver<D>::write_state(StateWriter& out) const {
  const Particles<D>& p = case_.particles;
  const std::size_t n = p.fluid_count;
  out.tag("solver");
  out.value<std::uint64_t>(n);
  out.values(p.position, n);
  out.values(p.velocity, n);
  out.values(p.density, n);
  out.values(p.pressure, n);  // of the last pass, which frames show
  out.values(p.mass, n);
  out.values(p.phase, n);
  out.values(p.id, n);
  out.value<std::uint64_t>(case_.tags.size());
  for (const ParticleTag& tag : case_.tags) {
    out.text(tag.name);
    out.values(tag.values);
  }
  out.values(rates_.acceleration);
  out.values(rates_.density_rate);
  out.values(rates_.xsph_velocity);
  out.value(rates_.pair_count);
  out.values(built_position_);
  out.value<std::uint8_t>(rates_fresh_);
  out.value(time_);
  out.value(steps_);
  out.value(stable_dt_);
  out.value(last_dt_);
  out.value(active_limit_);
  out.value(limit_counts_);
  out.value(last_max_speed_);
  out.value(evaluations_);
  out.value(pair_interactions_);
  out.value(rebuilds_);
  out.value(reflections_);
  out.value<std::uint64_t>(peak_particles_);
  out.value(crossings_);
  out.value(deepest_crossing_);
  out.tag("integrator");
  integrator_->write_state(out);
}

template <int D>
Solver<D>::Solver(Case<D> c, StateReader& in) : Solver(std::move(c), SetUpOnly{}) {

  Particles<D>& p = case_.particles;
  in.tag("solver");
  const auto n = in.value<std::uint64_t>();
  if (n != p.fluid_count)
    StateReader::fail("the checkpoint holds " + std::to_string(n) + " particles, the case " +
                      std::to_string(p.fluid_count));
  in.values(p.position, n, "positions");
  in.values(p.velocity, n, "velocities");
  in.values(p.density, n, "densities");
  in.values(p.pressure, n, "pressures");
  in.values(p.mass, n, "masses");
  in.values(p.phase, n, "phases");
  in.values(p.id, n, "ids");
  for (PhaseId ph : p.phase)
    if (ph >= case_.physics.phases.size()) StateReader::fail("a particle of an unknown phase");
  if (in.value<std::uint64_t>() != case_.tags.size()) StateReader::fail("another set of tags");
  for (ParticleTag& tag : case_.tags) {
    if (in.text() != tag.name) StateReader::fail("another set of tags");
    in.values(tag.values, n, "tag values");
  }
  in.values(rates_.acceleration, n, "accelerations");
  in.values(rates_.density_rate, n, "density rates");
  in.values(rates_.xsph_velocity);
  if (!rates_.xsph_velocity.empty() && rates_.xsph_velocity.size() != n)
    StateReader::fail("XSPH velocities of another length");
  rates_.pair_count = in.value<std::uint64_t>();
  in.values(built_position_, n, "positions of the last list build");
  rates_fresh_ = in.value<std::uint8_t>() != 0;
  time_ = in.value<double>();
  steps_ = in.value<std::uint64_t>();
  stable_dt_ = in.value<double>();
  last_dt_ = in.value<double>();
  active_limit_ = in.value<TimeStepLimit>();
  limit_counts_ = in.value<std::array<std::uint64_t, 3>>();
  last_max_speed_ = in.value<double>();
  evaluations_ = in.value<std::uint64_t>();
  pair_interactions_ = in.value<std::uint64_t>();
  rebuilds_ = in.value<std::uint64_t>();
  reflections_ = in.value<std::uint64_t>();
  peak_particles_ = static_cast<std::size_t>(in.value<std::uint64_t>());
  crossings_ = in.value<std::uint64_t>();
  deepest_crossing_ = in.value<double>();
  in.tag("integrator");
  integrator_->read_state(in, n);
  rebuild_list_at_built_positions();
}

// The mirror particles, the cell grid and the list are functions of the fluid
// positions at the build alone, so rebuilding them from those positions, in the
// particles' current order, gives the list of the interrupted run entry for entry.
template <int D>
void Solver<D>::rebuild_list_at_built_positions() {
  Particles<D>& p = case_.particles;
  const std::size_t n = p.fluid_count;
  p.resize_ghosts(0);
  // The fluid at the build's positions for the search, its own back afterwards.
  std::swap_ranges(built_position_.begin(), built_position_.end(), p.position.begin());
  ghosts_.select(p);
  ghosts_.update(p, eos_);  // their positions; the rest is refreshed before the next pass
  dummy_walls_.append(p);
  grid_.build(p.position.data(), p.size());
  list_.build(grid_, p.position.data(), n, list_radius_, case_.physics.neighbour_storage);
  if (dummy_walls_.active()) {
    dummy_walls_.keep_own_phase(list_, p);
    dummy_walls_.find_neighbours(grid_, p, list_radius_);
  }
  std::swap_ranges(built_position_.begin(), built_position_.end(), p.position.begin());
}

// Solver<2> itself is instantiated in solver.cpp; its members defined here, here.
template void Solver<2>::write_state(StateWriter&) const;
template Solver<2>::Solver(Case<2>, StateReader&);
template void Solver<2>::rebuild_list_at_built_positions();

}  // namespace sph
