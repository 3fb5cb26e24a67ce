#pragma once
// A case: everything the solver needs to run, as a scene builds it.

#include <vector>

#include "sph/boundaries.hpp"
#include "sph/dummy_walls.hpp"
#include "sph/particles.hpp"
#include "sph/physics.hpp"
#include "sph/rates.hpp"

namespace sph {

template <int D>
struct Case {
  Particles<D> particles;
  std::vector<ParticleTag> tags;  // per fluid particle, carried through reordering
  PhysicsConfig<D> physics;
  Boundaries<D> boundaries;
  WallParticles<D> walls;  // dummy walls (fixed particles); empty: mirror walls only
};

}  // namespace sph
