#pragma once
// Walls of a scene: `wall_model = mirror | dummy`, and the dummy-wall particles
// of a polygon geometry (sph/wall_geometry.hpp, sph/dummy_walls.hpp).

#include <array>
#include <functional>
#include <string>

#include "sph/case.hpp"
#include "sph/parameters.hpp"
#include "sph/wall_geometry.hpp"

namespace sph::scenes {

// wall_model: mirror (mirror particles, exact for flat walls) or dummy (fixed wall particles).
// wall_divergence_velocity: what the continuity pass sees at a dummy wall (sph/dummy_walls.hpp).
void declare_wall_model(ParameterSchema& schema, const std::string& default_model = "mirror",
                        const std::string& default_divergence = "reflected");
// The same with wall_model's default derived from earlier parameters (`rule` for `sph list`).
void declare_wall_model(ParameterSchema& schema, std::string rule,
                        std::function<ParamValue(const ParameterSet&)> default_model);
// c.walls.divergence_velocity from wall_divergence_velocity (apply_wall_model calls it).
void set_divergence_velocity(const ParameterSet& p, Case<2>& c);
bool dummy_walls(const ParameterSet& p);

// Rows of wall particles that fill the neighbour-list radius (kernel support + skin).
int wall_layers(const PhysicsConfig<2>& physics);

// Fills c.walls with the particles of `geometry` (its crossing test included) and
// checks that the fluid already in c is neither outside a container, inside an
// obstacle nor behind an open wall. Errors are InputErrors naming the wall's key.
void build_dummy_walls(const WallGeometry& geometry, Case<2>& c);

// With wall_model = dummy, the box's mirror walls (c.boundaries) become dummy walls
// of the same slip, except the sides in `keep_mirror` ([axis][low, high]: symmetry
// planes stay mirror walls). Call after the fluid is placed. With mirror: nothing.
void apply_wall_model(const ParameterSet& p, Case<2>& c,
                      std::array<std::array<bool, 2>, 2> keep_mirror = {});

}  // namespace sph::scenes
