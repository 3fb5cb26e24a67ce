#include "sph/solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <type_traits>
#include <cmath>
#include <limits>
#include <numbers>

#include "sph/constants.hpp"
#include "sph/formulations/formulation.hpp"

namespace sph {
namespace {

template <int D>
Box<D> grid_region(const Boundaries<D>& b, double radius, const WallParticles<D>& walls) {
  // Walls and open sides: room for one layer of mirror particles (or escapees),
  // and the dummy wall particles.
  Box<D> r = b.domain;
  for (int a = 0; a < D; ++a) {
    if (b.periodic(a)) continue;
    r.lo[a] -= radius;
    r.hi[a] += radius;
    for (const Vec<D>& x : walls.position) {
      r.lo[a] = std::min(r.lo[a], x[a] - 0.5 * radius);
      r.hi[a] = std::max(r.hi[a], x[a] + 0.5 * radius);
    }
  }
  return r;
}

}  // namespace

template <int D>
void Solver<D>::validate(const Case<D>& c) {
  const PhysicsConfig<D>& cfg = c.physics;
  if (!(cfg.h > 0.0) || !(cfg.dx > 0.0))
    throw CaseError("h_over_dx", -1, "the smoothing length and the particle spacing must be > 0");
  if (cfg.phases.empty()) throw CaseError("", -1, "at least one phase is needed");
  if (cfg.phases.size() > max_phases)
    throw CaseError("", -1, fmt::format("at most {} phases are supported", max_phases));
  if (!find_formulation(cfg.formulation))
    throw CaseError("formulation", -1, fmt::format("unknown '{}'", cfg.formulation));
  try {
    integrator(cfg.integrator);
  } catch (const std::invalid_argument&) {
    throw CaseError("integrator", -1, fmt::format("unknown '{}'", cfg.integrator));
  }
  if (cfg.surface_tension_on() && !cfg.cohesion() && !formulation(cfg.formulation).make_csf)
    throw CaseError(
        "surface_tension_model", -1,
        fmt::format("csf has no form for formulation '{}' (use cohesion)", cfg.formulation));
  if (!(cfg.neighbour_skin >= 0.0)) throw CaseError("", -1, "the neighbour skin must be >= 0");
  // What only the pair loop's factory knows (a kernel not built into this binary, density
  // diffusion with a summed density); its messages start with the key. The loop object is
  // small: no particle is allocated.
  try {
    (void)make_pair_forces(cfg);
  } catch (const std::invalid_argument& e) {
    throw CaseError("", -1, e.what());
  }

  const Particles<D>& p = c.particles;
  if (p.fluid_count == 0) throw CaseError("resolution", -1, "the case has no particles");
  if (p.fluid_count >= (std::size_t(1) << NeighbourList<D>::index_bits) / 2)
    throw CaseError(
        "resolution", -1,
        fmt::format("{} particles: the neighbour list holds at most {} with their mirror particles",
                    p.fluid_count, std::size_t(1) << NeighbourList<D>::index_bits));
  for (PhaseId ph : p.phase)
    if (ph >= cfg.phases.size()) throw CaseError("", -1, "a particle has an unknown phase");
  for (const auto& tag : c.tags)
    if (tag.values.size() != p.fluid_count)
      throw CaseError("", -1, "tag '" + tag.name + "' has the wrong length");

  // The domain must hold the neighbour search: two supports across a walled
  // axis (the mirror layers of both walls), three cells across a periodic one.
  const double radius = cfg.interaction_support() + cfg.neighbour_skin * cfg.h;
  const Boundaries<D>& b = c.boundaries;
  const char* axis_name = "xyz";
  for (int a = 0; a < D; ++a) {
    if ((b.side[a][0] == SideKind::Periodic) != (b.side[a][1] == SideKind::Periodic))
      throw CaseError("", a, "a periodic axis must be periodic on both sides");
    const double length = b.domain.length(a);
    if (!(length > 0.0) || !std::isfinite(length))
      throw CaseError("", a, fmt::format("the domain's {} extent must be > 0", axis_name[a]));
    const bool walled = b.wall(a, 0) || b.wall(a, 1);
    if (walled && length < 2.0 * radius)
      throw CaseError(
          "", a,
          fmt::format("the walled {} axis is {:.6g} long, less than two kernel supports "
                      "plus the list skin (2 x {:.6g} at h_over_dx = {:.6g})",
                      axis_name[a], length, radius, cfg.h / cfg.dx));
    if (b.periodic(a) && std::floor(length / radius) < 3.0)
      throw CaseError("", a,
                      fmt::format("the periodic {} axis is {:.6g} long, less than three kernel "
                                  "supports plus the list skin (3 x {:.6g} at h_over_dx = {:.6g})",
                                  axis_name[a], length, radius, cfg.h / cfg.dx));
  }
}

template <int D>
Solver<D>::Solver(Case<D> c, SetUpOnly)
    : case_(std::move(c)),
      ghosts_(case_.boundaries,
              case_.physics.interaction_support() + case_.physics.neighbour_skin * case_.physics.h,
              case_.physics.gravity),
      dummy_walls_(case_.walls, case_.physics),
      monitor_(case_.physics.monitor, case_.boundaries, case_.physics.phases) {
  validate(case_);
  set_up();
}

template <int D>
Solver<D>::Solver(Case<D> c) : Solver(std::move(c), SetUpOnly{}) {
  rebuild();
  if (traits_.density_by_summation) {
    // rho = m sigma: the scene's initial density defines the mass, m_i = rho_i / sigma_i, so
    // that the summation starts from the scene's state (on a lattice sigma differs from
    // 1/dx^2 by the kernel's lattice-sum error, which would otherwise offset every pressure).
    Particles<D>& p = case_.particles;
    ghosts_.update(p, eos_);
    forces_->number_density({p, list_}, number_density_);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < p.fluid_count; ++i) p.mass[i] = p.density[i] / number_density_[i];
  }
  evaluate(RatePart::All);
  scan_and_limit();
}

template <int D>
void Solver<D>::set_up() {
  const PhysicsConfig<D>& cfg = case_.physics;
  Particles<D>& p = case_.particles;
  list_radius_ = cfg.interaction_support() + cfg.neighbour_skin * cfg.h;
  case_.boundaries.validate(list_radius_);

  for (const auto& ph : cfg.phases) eos_.push_back(ph.eos);
  grid_ = CellGrid<D>(grid_region(case_.boundaries, list_radius_, case_.walls), list_radius_,
                      case_.boundaries.periodic_axes());
  forces_ = make_pair_forces(cfg);
  traits_ = formulation(cfg.formulation).traits;
  integrator_ = integrator(cfg.integrator).make();
  surface_tension_ = make_surface_tension(cfg);
  viscous_stress_ = make_viscous_stress_term(cfg);
  // Room for mirror particles up to a quarter of the fluid, and the dummy walls' copies;
  // more reallocate once.
  p.reserve(p.fluid_count + p.fluid_count / 4 + 64 + dummy_walls_.copies());
}

template <int D>
void Solver<D>::wrap_periodic() {
  Particles<D>& p = case_.particles;
  const Box<D>& box = case_.boundaries.domain;
  for (int a = 0; a < D; ++a) {
    if (!case_.boundaries.periodic(a)) continue;
    const double L = box.length(a);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < p.fluid_count; ++i) {
      double& xa = p.position[i][a];
      if (xa >= box.hi[a]) xa -= L;
      else if (xa < box.lo[a]) xa += L;
    }
  }
}

template <int D>
NeighbourContext<D> Solver<D>::context() const {
  return {case_.particles, list_, &ghosts_,
          traits_.number_density ? number_density_.data() : nullptr};
}

template <int D>
void Solver<D>::prepare_sources(RatePart part) {
  const PartTimer timer(profile_[StepPart::Sources]);
  Particles<D>& p = case_.particles;
  // No wrapping here: the list's periodic shifts were computed for the positions
  // at its build, so particles wrap only in rebuild() (they overshoot a periodic
  // side by less than half the skin until then).
  if (traits_.number_density) {
    // sigma_i = sum_j W_ij needs the images at their current positions first (their
    // pressure is refreshed below); an image's sigma is its source's (the mirror image of
    // its neighbourhood). With the density by summation, rho_i = m_i sigma_i.
    ghosts_.update(p, eos_);
    forces_->number_density({p, list_}, number_density_);
    for (std::size_t k = 0; k < ghosts_.images(); ++k)
      number_density_[p.fluid_count + k] = number_density_[ghosts_.source(k)];
    dummy_walls_.number_density(number_density_);
    if (traits_.density_by_summation) {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < p.fluid_count; ++i) p.density[i] = p.mass[i] * number_density_[i];
    }
  }
  update_fluid_pressure();
  ghosts_.update(p, eos_,
                 part == RatePart::Continuity ? ImageVelocity::Reflected : ImageVelocity::AsWall);
  dummy_walls_.update(p, eos_, part);
}

template <int D>
void Solver<D>::update_fluid_pressure() {
  Particles<D>& p = case_.particles;
  // Chunks dealt in turn, not halves: the phases lie in index ranges (the grid's order), and
  // gamma = 7's pressure is a product where any other gamma's is a pow, ~10 times dearer.
#pragma omp parallel for schedule(static, 256)
  for (std::size_t i = 0; i < p.fluid_count; ++i)
    p.pressure[i] = eos_[p.phase[i]].pressure(p.density[i]);
}

template <int D>
void Solver<D>::evaluate(RatePart part) {
  // No-slip walls give the two parts different wall velocities (boundaries.hpp, dummy_walls.hpp).
  if (part == RatePart::All && (ghosts_.no_slip() || dummy_walls_.splits_passes())) {
    evaluate(RatePart::Momentum);
    evaluate(RatePart::Continuity);
    rates_fresh_ = true;
    return;
  }
  prepare_sources(part);
  const NeighbourContext<D> context = this->context();
  {
    const PartTimer timer(profile_[StepPart::PairLoop]);
    forces_->evaluate(context, rates_, part);
  }
  if (viscous_stress_ && part != RatePart::Continuity) {
    const PartTimer timer(profile_[StepPart::PairLoop]);
    viscous_stress_->add(context, ghosts_, dummy_walls_, rates_);
  }
  if (surface_tension_ && part != RatePart::Continuity) {
    const PartTimer timer(profile_[StepPart::SurfaceTension]);
    surface_tension_->add(context, ghosts_, rates_);
  }
  // A right-hand side is counted once: by its momentum part.
  if (part != RatePart::Continuity) {
    ++evaluations_;
    pair_interactions_ += rates_.pair_count;
  }
  rates_fresh_ = part == RatePart::All;
}

template <int D>
void Solver<D>::reinitialise() {
  prepare_sources();
  const PartTimer timer(profile_[StepPart::Other]);
  const NeighbourContext<D> context = this->context();
  reinitialise_density(case_.physics, context, reinit_density_);
  Particles<D>& p = case_.particles;
  std::copy(reinit_density_.begin(), reinit_density_.end(), p.density.begin());
  rates_fresh_ = false;
  integrator_->restart();
}

// Sorts the fluid particles by cell (neighbours close in memory), chooses the
// mirror particles and builds the neighbour list.
template <int D>
void Solver<D>::rebuild() {
  const PartTimer timer(profile_[StepPart::Rebuild]);
  Particles<D>& p = case_.particles;
  p.resize_ghosts(0);
  wrap_periodic();
  grid_.build(p.position.data(), p.fluid_count);
  // The positions at the last build are dead until the end of this one: their array is the
  // reorder buffer meanwhile (one array less at the peak).
  const std::uint32_t* perm = grid_.order().data();  // the fluid only, sorted by cell
  const std::size_t n = p.fluid_count;
  apply_permutation(perm, n, p.position, built_position_);
  apply_permutation(perm, n, p.velocity, built_position_);
  apply_permutation(perm, n, p.density, built_position_);
  apply_permutation(perm, n, p.pressure, built_position_);
  apply_permutation(perm, n, p.mass, built_position_);
  apply_permutation(perm, n, p.phase, built_position_);
  apply_permutation(perm, n, p.id, built_position_);
  for (auto& tag : case_.tags) apply_permutation(perm, n, tag.values, built_position_);
  apply_permutation(perm, n, rates_.acceleration, built_position_);
  apply_permutation(perm, n, rates_.density_rate, built_position_);
  apply_permutation(perm, n, rates_.xsph_velocity, built_position_);
  integrator_->reorder(perm, n, built_position_);

  ghosts_.select(p);
  update_fluid_pressure();
  ghosts_.update(p, eos_);
  dummy_walls_.append(p);
  peak_particles_ = std::max(peak_particles_, p.size());
  grid_.build(p.position.data(), p.size());
  list_.build(grid_, p.position.data(), p.fluid_count, list_radius_, case_.physics.neighbour_storage);
  if (dummy_walls_.active()) {
    dummy_walls_.keep_own_phase(list_, p);
    dummy_walls_.find_neighbours(grid_, p, list_radius_);
    dummy_walls_.update(p, eos_, RatePart::All);
  }
  built_position_.assign(p.position.begin(), p.position.begin() + p.fluid_count);
  ++rebuilds_;
}

template <int D>
void Solver<D>::damp_velocities(double dt) {
  const PartTimer timer(profile_[StepPart::Other]);
  const double factor = std::exp(-dt * 20.0 / case_.physics.start_damping_time);
  Particles<D>& p = case_.particles;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.fluid_count; ++i) p.velocity[i] = factor * p.velocity[i];
  integrator_->restart();  // the velocities changed outside the scheme
}

template <int D>
bool Solver<D>::reflect_through_walls() {
  const PartTimer timer(profile_[StepPart::Other]);
  Particles<D>& p = case_.particles;
  const MonitorBounds& bounds = case_.physics.monitor;
  const WallReflection r =
      sph::reflect_through_walls(p, case_.boundaries, bounds.max_wall_penetration * case_.physics.dx);
  reflections_ += r.reflected;
  if (r.reflected > 0) integrator_->restart();  // their velocity changed outside the scheme
  if (r.too_deep()) {
    instability_ = Instability{
        time_, steps_,
        fmt::format("particle {} ({}) crossed a wall by more than {} dx", p.id[r.offender],
                    case_.physics.phases[p.phase[r.offender]].name, bounds.max_wall_penetration)};
    return false;
  }
  if (dummy_walls_.active()) {
    // A dummy wall is no symmetry plane: a particle beyond it is counted, not put back.
    const double dx = case_.physics.dx;
    const WallCrossing c = dummy_walls_.crossings(p, bounds.max_wall_penetration * dx);
    crossings_ += c.count;
    deepest_crossing_ = std::max(deepest_crossing_, c.deepest / dx);
    if (c.too_deep()) {
      const Vec<D>& x = p.position[c.offender];
      std::string at;
      for (int a = 0; a < D; ++a) at += fmt::format("{}{:.4g}", a ? ", " : "", x[a]);
      instability_ = Instability{
          time_, steps_,
          fmt::format("particle {} ({}) crossed a wall at ({}), more than {} dx beyond its surface",
                      p.id[c.offender], case_.physics.phases[p.phase[c.offender]].name, at,
                      bounds.max_wall_penetration)};
      return false;
    }
  }
  return true;
}

template <int D>
double Solver<D>::max_displacement() const {
  const Particles<D>& p = case_.particles;
  double d2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : d2)
  for (std::size_t i = 0; i < p.fluid_count; ++i)
    d2 = std::max(d2, norm2(p.position[i] - built_position_[i]));
  return std::sqrt(d2);
}

template <int D>
bool Solver<D>::scan_and_limit() {
  const PartTimer timer(profile_[StepPart::Monitor]);
  const Particles<D>& p = case_.particles;
  const PhysicsConfig<D>& cfg = case_.physics;
  const StateScan s = monitor_.scan(p, rates_.acceleration);
  if (s.offender != std::numeric_limits<std::size_t>::max()) {
    instability_ = Instability{time_, steps_, monitor_.explain(p, rates_.acceleration, s.offender)};
    return false;
  }
  double c_max = 0.0;
  for (std::size_t k = 0; k < cfg.phases.size(); ++k)
    if (s.max_density[k] > 0.0)
      c_max = std::max(c_max, cfg.phases[k].eos.sound_speed(s.max_density[k]));
  last_max_speed_ = std::sqrt(s.max_speed2);
  const double acoustic = cfg.cfl * cfg.h / (c_max + last_max_speed_);
  const double a_max = std::sqrt(s.max_acceleration2);
  double force = a_max > 0.0 ? cfg.force_dt_factor * std::sqrt(cfg.h / a_max)
                             : std::numeric_limits<double>::infinity();
  if (cfg.surface_tension_on()) {
    // Capillary waves at the particle scale (Brackbill et al. 1992).
    double rho_min = std::numeric_limits<double>::infinity();
    for (const auto& ph : cfg.phases) rho_min = std::min(rho_min, ph.eos.rho0());
    force = std::min(force, cfg.capillary_dt_factor *
                                std::sqrt(rho_min * cfg.h * cfg.h * cfg.h /
                                          (2.0 * std::numbers::pi * cfg.surface_tension)));
  }
  const double nu = cfg.max_kinematic_viscosity();
  const double viscous = nu > 0.0 ? cfg.viscous_dt_factor * cfg.h * cfg.h / nu
                                  : std::numeric_limits<double>::infinity();
  stable_dt_ = acoustic;
  active_limit_ = TimeStepLimit::Acoustic;
  if (force < stable_dt_) {
    stable_dt_ = force;
    active_limit_ = TimeStepLimit::Force;
  }
  if (viscous < stable_dt_) {
    stable_dt_ = viscous;
    active_limit_ = TimeStepLimit::Viscous;
  }
  if (!(stable_dt_ > 0.0) || !std::isfinite(stable_dt_)) {
    instability_ = Instability{time_, steps_, "time step collapsed to zero or non-finite"};
    return false;
  }
  return true;
}

template <int D>
bool Solver<D>::step(double dt_max) {
  // The integrator's own share: the step's time not in a timed part.
  const auto start = std::chrono::steady_clock::now();
  const auto timed = [this] {
    double sum = 0.0;
    for (double s : profile_.seconds) sum += s;
    return sum;
  };
  const double timed_before = timed();
  const bool ok = advance(dt_max);
  const double whole = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  profile_[StepPart::Integrator] += std::max(0.0, whole - (timed() - timed_before));
  return ok;
}

template <int D>
bool Solver<D>::advance(double dt_max) {
  if (instability_) return false;
  const PhysicsConfig<D>& cfg = case_.physics;
  Particles<D>& p = case_.particles;
  // Rebuild while no particle can have moved half the skin by the end of this
  // step (a particle moves at most about dt |u|_max, with a factor for acceleration).
  const double skin = cfg.neighbour_skin * cfg.h;
  double displacement = 0.0;
  {
    const PartTimer timer(profile_[StepPart::Monitor]);
    displacement = max_displacement();
  }
  if (displacement + rebuild_speed_factor * stable_dt_ * last_max_speed_ >= 0.5 * skin) rebuild();

  // For the multi-stage schemes the stable dt comes from a fresh evaluation at y_n.
  if (integrator_->needs_rates_at_start() && !rates_fresh_) {
    evaluate(RatePart::All);
    if (!scan_and_limit()) return false;
  }
  const double dt = std::min(stable_dt_, dt_max);
  Stepping<D> stepping{p,
                       rates_,
                       [this](RatePart part) { evaluate(part); },
                       cfg.xsph(),
                       cfg.artificial_viscosity() || cfg.laminar_viscosity(),
                       !traits_.density_by_summation};
  integrator_->step(stepping, dt);
  rates_fresh_ = false;
  if (traits_.light_phase_transport_velocity) {
    const PartTimer timer(profile_[StepPart::Other]);
    // Rezavand et al. 2020: the light phase's transport-velocity shift, once per step, at
    // the step's final positions (the images follow them first).
    ghosts_.update(p, eos_);
    if (forces_->light_phase_shift(context(), dt, shift_)) {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < p.fluid_count; ++i) p.position[i] += shift_[i];
    }
  }
  time_ += dt;
  last_dt_ = dt;
  ++steps_;
  if (time_ <= cfg.start_damping_time) damp_velocities(dt);
  if (!reflect_through_walls()) return false;
  ++limit_counts_[static_cast<int>(active_limit_)];

  // A summed density (rho = m sigma) is already a kernel sum: re-initialising it would be
  // undone by the next evaluation, so it is skipped.
  if (cfg.density_reinit != DensityReinit::None && cfg.density_reinit_interval > 0 &&
      steps_ % cfg.density_reinit_interval == 0 && !traits_.density_by_summation)
    reinitialise();
  return scan_and_limit();
}

template <int D>
StepProfile Solver<D>::profile() const {
  StepProfile out = profile_;
  out[StepPart::Gather] = forces_->gather_seconds();
  out[StepPart::PairLoop] -= out[StepPart::Gather];
  return out;
}

template <int D>
std::vector<MemoryUse> Solver<D>::memory_use() const {
  const Particles<D>& p = case_.particles;
  std::size_t tags = 0;
  for (const auto& tag : case_.tags) tags += bytes_of(tag.values);
  return {
      {"particles", bytes_of(p.position, p.velocity) + bytes_of(p.density, p.pressure, p.mass) +
                        bytes_of(p.phase) + bytes_of(p.id)},
      {"scene tags", tags},
      {"neighbour list", list_.bytes()},
      {"cell grid", grid_.bytes()},
      {"mirror particles' selection", ghosts_.bytes()},
      {"dummy walls' neighbours", dummy_walls_.bytes()},
      {"pair loop (gathered fields, pre-passes)", forces_->bytes()},
      {"rates", bytes_of(rates_.acceleration, rates_.xsph_velocity) + bytes_of(rates_.density_rate)},
      {"integrator", integrator_->bytes()},
      {"positions at the last rebuild (its reorder buffer meanwhile)", bytes_of(built_position_)},
      {"number density, light-phase shift, re-initialisation",
       bytes_of(number_density_, reinit_density_) + bytes_of(shift_)},
      {"surface tension", surface_tension_ ? surface_tension_->bytes() : 0},
      {"full viscous stress", viscous_stress_ ? viscous_stress_->bytes() : 0},
  };
}

template class Solver<2>;

}  // namespace sph
