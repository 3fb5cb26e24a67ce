#include "walls.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

namespace sph::scenes {
namespace {

class GeometrySurface final : public WallSurface<2> {
 public:
  explicit GeometrySurface(WallGeometry g) : geometry_(std::move(g)) {}
  double penetration(const Vec2& x) const override { return geometry_.penetration(x); }

 private:
  WallGeometry geometry_;
};

WallSlip slip_of(SideKind k) {
  return k == SideKind::NoSlip ? WallSlip::NoSlip : WallSlip::FreeSlip;
}

ParamSpec& declare_wall_model_only(ParameterSchema& s, const std::string& default_model) {
  return s.choice(
      "wall_model", default_model, {"mirror", "dummy"},
      "mirror: mirror particles (exact at flat walls and symmetry planes; at a no-slip wall the "
      "momentum pass sees the image velocity -u, the continuity pass the free-slip one); dummy: "
      "fixed wall "
      "particles with the fluid's pressure extrapolated per phase (Adami et al. 2012), for any "
      "polygon and contact lines");
}

void declare_divergence_velocity(ParameterSchema& s, const std::string& default_divergence) {
  s.choice("wall_divergence_velocity", default_divergence, {"reflected", "wall"},
           "dummy walls only: the wall velocity the continuity equation and XSPH see; reflected: "
           "the fluid's, extrapolated, with its normal part reflected (best at rest); wall: the "
           "wall's own (keeps particles off a wall the flow shears along); docs/theory.md");
}

}  // namespace

void declare_wall_model(ParameterSchema& s, const std::string& default_model,
                        const std::string& default_divergence) {
  declare_wall_model_only(s, default_model);
  declare_divergence_velocity(s, default_divergence);
}

void declare_wall_model(ParameterSchema& s, std::string rule,
                        std::function<ParamValue(const ParameterSet&)> default_model) {
  declare_wall_model_only(s, "mirror").derived(std::move(rule), std::move(default_model));
  declare_divergence_velocity(s, "reflected");
}

void set_divergence_velocity(const ParameterSet& p, Case<2>& c) {
  c.walls.divergence_velocity = p.string("wall_divergence_velocity") == "wall"
                                    ? WallDivergenceVelocity::Wall
                                    : WallDivergenceVelocity::Reflected;
}

bool dummy_walls(const ParameterSet& p) {
  return p.string("wall_model") == "dummy";
}

int wall_layers(const PhysicsConfig<2>& c) {
  const double radius = c.interaction_support() + c.neighbour_skin * c.h;
  return static_cast<int>(std::ceil(radius / c.dx - 1e-9));
}

void build_dummy_walls(const WallGeometry& geometry, Case<2>& c) {
  const Particles<2>& p = c.particles;
  try {
    const WallFill f = geometry.fill(c.physics.dx, wall_layers(c.physics), c.physics.support());
    for (std::size_t k = 0; k < c.physics.phases.size(); ++k) {
      std::vector<Vec2> fluid;
      for (std::size_t i = 0; i < p.fluid_count; ++i)
        if (p.phase[i] == k) fluid.push_back(p.position[i]);
      geometry.check_fluid(fluid, c.physics.phases[k].name + " fluid");
    }
    for (std::size_t w = 0; w < f.size(); ++w)
      c.walls.add(f.position[w], f.normal[w], Vec2{}, f.slip[w] == WallSlip::NoSlip, f.volume[w],
                  f.corner[w] != 0);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  c.walls.surface = std::make_shared<GeometrySurface>(geometry);
}

void apply_wall_model(const ParameterSet& p, Case<2>& c,
                      std::array<std::array<bool, 2>, 2> keep_mirror) {
  if (!dummy_walls(p)) return;
  Boundaries<2>& b = c.boundaries;
  const Vec2 lo = b.domain.lo, hi = b.domain.hi;
  // The sides counter-clockwise around the fluid (the solid on the right of each).
  struct Side {
    int axis, s;
    Vec2 from, to;
  };
  const Side sides[4] = {{1, 0, lo, Vec2{{hi[0], lo[1]}}},
                         {0, 1, Vec2{{hi[0], lo[1]}}, hi},
                         {1, 1, hi, Vec2{{lo[0], hi[1]}}},
                         {0, 0, Vec2{{lo[0], hi[1]}}, lo}};
  bool dummy[4];
  int count = 0;
  for (int k = 0; k < 4; ++k) {
    dummy[k] = b.wall(sides[k].axis, sides[k].s) && !keep_mirror[sides[k].axis][sides[k].s];
    count += dummy[k];
  }
  if (count == 0) return;
  auto kind = [&](int k) { return b.side[sides[k].axis][sides[k].s]; };

  WallGeometry geometry;
  if (count == 4) {
    const WallSlip slip[4] = {slip_of(kind(3)), slip_of(kind(1)), slip_of(kind(0)),
                              slip_of(kind(2))};
    geometry.add(WallShape::box("wall_model", lo, hi, slip));
  } else {
    // Chains of consecutive dummy sides are open walls. Next to a mirror side (a
    // symmetry plane) or an open one they continue by the rows' thickness, so that
    // the fluid there sees a whole wall; next to a periodic side they end on it.
    const double thickness = wall_layers(c.physics) * c.physics.dx;
    for (int start = 0; start < 4; ++start) {
      if (!dummy[start] || dummy[(start + 3) % 4]) continue;
      std::vector<Vec2> points;
      std::vector<WallSlip> slip;
      int k = start;
      const int before = (start + 3) % 4;
      const Vec2 t0 = sides[start].to - sides[start].from;
      const double e0 = kind(before) == SideKind::Periodic ? 0.0 : thickness;
      points.push_back(sides[start].from - (e0 / norm(t0)) * t0);
      while (dummy[k]) {
        points.push_back(sides[k].to);
        slip.push_back(slip_of(kind(k)));
        k = (k + 1) % 4;
        if (k == start) break;
      }
      const int last = (k + 3) % 4;
      const Vec2 t1 = sides[last].to - sides[last].from;
      const double e1 = kind(k) == SideKind::Periodic ? 0.0 : thickness;
      points.back() = points.back() + (e1 / norm(t1)) * t1;
      WallShape shape = WallShape::polyline("wall_model", std::move(points), WallSlip::NoSlip);
      shape.slip = std::move(slip);
      geometry.add(std::move(shape));
    }
  }
  for (int k = 0; k < 4; ++k)
    if (dummy[k]) b.side[sides[k].axis][sides[k].s] = SideKind::Open;
  build_dummy_walls(geometry, c);
  set_divergence_velocity(p, c);
}

}  // namespace sph::scenes
