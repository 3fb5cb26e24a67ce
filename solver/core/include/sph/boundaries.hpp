#pragma once
// Boundaries of an axis-aligned box: per side a free-slip or no-slip wall
// (mirror particles), periodic, or open.
//
// A wall is represented by the mirror images of the fluid particles within one
// kernel support of it (Colagrossi & Landrini 2003, sec. 2.3): the image has the
// same mass and phase; its velocity is reflected (free slip: normal component
// reversed, so a free-slip wall is also a symmetry plane; no slip: the whole
// velocity reversed, so it vanishes on the wall). Near a corner the particle is
// also mirrored through both walls. With gravity, the image pressure carries the
// hydrostatic increment p_g = p_i + rho_i g.(x_g - x_i), so a column at rest is
// in balance up to the wall; its density follows from the phase's EOS.

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sph/box.hpp"
#include "sph/eos.hpp"
#include "sph/particles.hpp"

namespace sph {

enum class SideKind : std::uint8_t { Open, FreeSlip, NoSlip, Periodic };

inline std::string_view to_string(SideKind k) {
  switch (k) {
    case SideKind::Open: return "open";
    case SideKind::FreeSlip: return "free_slip";
    case SideKind::NoSlip: return "no_slip";
    case SideKind::Periodic: return "periodic";
  }
  return "?";
}

template <int D>
struct Boundaries {
  Box<D> domain;
  std::array<std::array<SideKind, 2>, D> side{};  // [axis][0 = low side, 1 = high side]

  bool periodic(int axis) const { return side[axis][0] == SideKind::Periodic; }
  bool wall(int axis, int s) const {
    return side[axis][s] == SideKind::FreeSlip || side[axis][s] == SideKind::NoSlip;
  }
  std::array<bool, D> periodic_axes() const {
    std::array<bool, D> p{};
    for (int a = 0; a < D; ++a) p[a] = periodic(a);
    return p;
  }

  void validate(double support) const {
    for (int a = 0; a < D; ++a) {
      if ((side[a][0] == SideKind::Periodic) != (side[a][1] == SideKind::Periodic))
        throw std::invalid_argument("boundaries: a periodic axis must be periodic on both sides");
      if (!(domain.length(a) > 0.0))
        throw std::invalid_argument("boundaries: the domain has zero or negative length");
      if ((wall(a, 0) || wall(a, 1)) && domain.length(a) < 2.0 * support)
        throw std::invalid_argument(
            "boundaries: a walled axis must be at least two kernel supports long");
    }
  }
};

// With mirror particles the fluid next to a wall is one half of a flow that is
// symmetric about it, so a particle that steps slightly across the wall is its
// image stepping in: it is reflected back with its normal velocity reversed.
// A crossing deeper than `limit` means the wall failed (reported, not hidden).
struct WallReflection {
  std::uint64_t reflected = 0;
  double deepest = 0.0;
  std::size_t offender = static_cast<std::size_t>(-1);  // lowest index beyond `limit`
  bool too_deep() const { return offender != static_cast<std::size_t>(-1); }
};

template <int D>
WallReflection reflect_through_walls(Particles<D>& p, const Boundaries<D>& b, double limit) {
  WallReflection r;
  std::uint64_t reflected = 0;
  double deepest = 0.0;
  std::size_t offender = r.offender;
#pragma omp parallel for schedule(static) reduction(+ : reflected) reduction(max : deepest) \
    reduction(min : offender)
  for (std::size_t i = 0; i < p.fluid_count; ++i)
    for (int a = 0; a < D; ++a)
      for (int s = 0; s < 2; ++s) {
        if (!b.wall(a, s)) continue;
        const double wall = s == 0 ? b.domain.lo[a] : b.domain.hi[a];
        const double beyond = s == 0 ? wall - p.position[i][a] : p.position[i][a] - wall;
        if (!(beyond > 0.0)) continue;
        deepest = std::max(deepest, beyond);
        if (beyond > limit) offender = std::min(offender, i);
        p.position[i][a] = 2.0 * wall - p.position[i][a];
        p.velocity[i][a] = -p.velocity[i][a];
        ++reflected;
      }
  r.reflected = reflected;
  r.deepest = deepest;
  r.offender = offender;
  return r;
}

// The velocity an image takes. A no-slip wall's image reverses the whole velocity
// (the odd continuation through a wall where it vanishes): right for the shear
// stress, but in the continuity equation it reverses the tangential part of the
// divergence next to the wall, a spurious compression wherever the flow along the
// wall varies along it. The continuity pass (divergence, XSPH) therefore sees the
// symmetric image at every wall, as at a free-slip one (docs/theory.md, boundaries).
enum class ImageVelocity : std::uint8_t {
  AsWall,     // no slip: -u; free slip: normal part reversed
  Reflected,  // normal part reversed at every wall
};

// Chooses the fluid particles to mirror (those within `radius` of a wall, the
// kernel support plus the neighbour-list skin) and refreshes the images from
// their sources before every pass; the set of images changes only at select().
template <int D>
class GhostGenerator {
 public:
  GhostGenerator(const Boundaries<D>& boundaries, double radius, const Vec<D>& gravity)
      : boundaries_(boundaries), radius_(radius), gravity_(gravity) {
    for (int a = 0; a < D; ++a)
      for (int s = 0; s < 2; ++s) {
        any_wall_ = any_wall_ || boundaries_.wall(a, s);
        no_slip_ = no_slip_ || boundaries_.side[a][s] == SideKind::NoSlip;
      }
    hydrostatic_ = norm2(gravity_) > 0.0;
  }

  // Some wall is no-slip: the momentum and continuity passes see different image velocities.
  bool no_slip() const { return no_slip_; }

  // Picks the images and sizes `p` for them. Deterministic for any thread count
  // (count, scan, fill).
  void select(Particles<D>& p) {
    const std::size_t n = p.fluid_count;
    if (!any_wall_) {
      p.resize_ghosts(0);
      source_.clear();
      mirror_.clear();
      return;
    }
    offset_.resize(n + 1);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) offset_[i + 1] = image_count(p.position[i]);
    offset_[0] = 0;
    for (std::size_t i = 0; i < n; ++i) offset_[i + 1] += offset_[i];
    const std::size_t ghosts = offset_[n];
    source_.resize(ghosts);
    mirror_.resize(ghosts);
    p.resize_ghosts(ghosts);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (offset_[i + 1] == offset_[i]) continue;
      std::array<int, D> near_side;
      near_walls(p.position[i], near_side);
      std::size_t g = offset_[i];
      // Every non-empty combination of the near walls, at most one per axis:
      // bit a of the code mirrors through axis a, bit D + a says the high wall.
      for (int mask = 1; mask < (1 << D); ++mask) {
        std::uint8_t code = 0;
        bool usable = true;
        for (int a = 0; a < D; ++a) {
          if (!(mask >> a & 1)) continue;
          if (near_side[a] < 0) usable = false;
          code |= static_cast<std::uint8_t>(1 << a | (near_side[a] == 1) << (D + a));
        }
        if (!usable) continue;
        source_[g] = static_cast<std::uint32_t>(i);
        mirror_[g] = code;
        ++g;
      }
    }
  }

  // Writes the images' state from their sources (fluid pressure must be current).
  void update(Particles<D>& p, const std::vector<Eos>& eos,
              ImageVelocity velocity = ImageVelocity::AsWall) const {
    const std::size_t n = p.fluid_count;
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < source_.size(); ++k) {
      const std::uint32_t i = source_[k];
      const std::size_t g = n + k;
      Vec<D> x = p.position[i];
      for (int a = 0; a < D; ++a) {
        if (!(mirror_[k] >> a & 1)) continue;
        const double wall = mirror_[k] >> (D + a) & 1 ? boundaries_.domain.hi[a]
                                                       : boundaries_.domain.lo[a];
        x[a] = 2.0 * wall - x[a];
      }
      const Vec<D> sign = velocity_signs(k, velocity);
      Vec<D> u;
      for (int a = 0; a < D; ++a) u[a] = sign[a] * p.velocity[i][a];  // exact: sign is +-1
      p.position[g] = x;
      p.velocity[g] = u;
      p.mass[g] = p.mass[i];
      p.phase[g] = p.phase[i];
      if (hydrostatic_) {
        const double pg = p.pressure[i] + p.density[i] * dot(gravity_, x - p.position[i]);
        p.pressure[g] = pg;
        p.density[g] = eos[p.phase[i]].density(pg);
      } else {
        p.pressure[g] = p.pressure[i];
        p.density[g] = p.density[i];
      }
    }
  }

  // The fluid source of image k (particle fluid_count + k), and a vector of the
  // source as the image sees it (components along the mirrored axes reversed).
  std::uint32_t source(std::size_t k) const { return source_[k]; }
  std::size_t images() const { return source_.size(); }
  std::size_t bytes() const {
    return offset_.capacity() * sizeof(std::uint32_t) + source_.capacity() * sizeof(std::uint32_t) +
           mirror_.capacity();
  }
  Vec<D> mirror_vector(std::size_t k, Vec<D> v) const {
    for (int a = 0; a < D; ++a)
      if (mirror_[k] >> a & 1) v[a] = -v[a];
    return v;
  }
  // The signs by which image k's velocity components follow its source's (update() applies
  // them; the full viscous stress maps the velocity gradient with them): the diagonal of the
  // map u_source -> u_image.
  Vec<D> velocity_signs(std::size_t k, ImageVelocity velocity = ImageVelocity::AsWall) const {
    Vec<D> s;
    for (int a = 0; a < D; ++a) s[a] = 1.0;
    for (int a = 0; a < D; ++a) {
      if (!(mirror_[k] >> a & 1)) continue;
      const int side = mirror_[k] >> (D + a) & 1;
      if (velocity == ImageVelocity::AsWall && boundaries_.side[a][side] == SideKind::NoSlip) s = -s;
      else s[a] = -s[a];
    }
    return s;
  }

  void generate(Particles<D>& p, const std::vector<Eos>& eos) {
    select(p);
    update(p, eos);
  }

 private:
  // near_side[a]: 0 (low wall), 1 (high wall) or -1 (none) within the radius.
  void near_walls(const Vec<D>& x, std::array<int, D>& near_side) const {
    for (int a = 0; a < D; ++a) {
      near_side[a] = -1;
      if (boundaries_.wall(a, 0) && x[a] - boundaries_.domain.lo[a] < radius_) near_side[a] = 0;
      else if (boundaries_.wall(a, 1) && boundaries_.domain.hi[a] - x[a] < radius_)
        near_side[a] = 1;
    }
  }

  std::uint32_t image_count(const Vec<D>& x) const {
    std::array<int, D> near_side;
    near_walls(x, near_side);
    std::uint32_t c = 1;
    for (int a = 0; a < D; ++a) c *= near_side[a] >= 0 ? 2 : 1;
    return c - 1;
  }

  const Boundaries<D>& boundaries_;
  double radius_;
  Vec<D> gravity_;
  bool any_wall_ = false;
  bool hydrostatic_ = false;
  bool no_slip_ = false;
  std::vector<std::uint32_t> offset_;  // per fluid particle: its first image
  std::vector<std::uint32_t> source_;
  std::vector<std::uint8_t> mirror_;
};

}  // namespace sph
