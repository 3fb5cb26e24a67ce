#include "sph/measures/interface_measures.hpp"

#include <algorithm>
#include <cmath>

#include "sph/cell_grid.hpp"

namespace sph::measures {
namespace {

// Calls f(j, d) for every fluid particle j != i within radius of x_i (d = x_i - x_j).
template <class F>
void for_neighbours(const CellGrid<2>& grid, const std::vector<Vec2>& x, std::size_t i,
                    double radius, F&& f) {
  std::array<NeighbourRange<2>, CellGrid<2>::max_ranges> ranges;
  const int n = grid.neighbour_ranges(grid.cell_index(grid.cell_coords(x[i])), ranges);
  const double r2 = radius * radius;
  for (int r = 0; r < n; ++r)
    for (std::uint32_t q = ranges[r].begin; q < ranges[r].end; ++q) {
      const std::uint32_t j = grid.order()[q];
      if (j == i) continue;
      const Vec2 d = x[i] - (x[j] + ranges[r].shift);
      if (norm2(d) < r2) f(j, d);
    }
}

CellGrid<2> grid_for(const std::vector<Vec2>& x, const Boundaries<2>& b, double radius) {
  Box<2> region = b.domain;
  for (int a = 0; a < 2; ++a)
    if (!b.periodic(a)) {
      region.lo[a] -= radius;
      region.hi[a] += radius;
    }
  CellGrid<2> grid(region, radius, b.periodic_axes());
  grid.build(x.data(), x.size());
  return grid;
}

}  // namespace

std::vector<double> other_phase_fraction(const Particles<2>& p, const Boundaries<2>& boundaries,
                                         double radius) {
  const std::vector<Vec2> x(p.position.begin(), p.position.begin() + p.fluid_count);
  const CellGrid<2> grid = grid_for(x, boundaries, radius);
  std::vector<double> fraction(x.size(), 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < x.size(); ++i) {
    int all = 0, other = 0;
    for_neighbours(grid, x, i, radius, [&](std::uint32_t j, const Vec2&) {
      ++all;
      other += p.phase[j] != p.phase[i];
    });
    fraction[i] = all ? static_cast<double>(other) / all : 0.0;
  }
  return fraction;
}

namespace {

// Median over particles with an other-phase particle within `radius` of the distance to the nearest.
double median_gap(const Particles<2>& p, const Boundaries<2>& boundaries, double radius) {
  const std::vector<Vec2> x(p.position.begin(), p.position.begin() + p.fluid_count);
  const CellGrid<2> grid = grid_for(x, boundaries, radius);
  std::vector<double> nearest(x.size(), INFINITY);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < x.size(); ++i) {
    double nearest2 = INFINITY;
    for_neighbours(grid, x, i, radius, [&](std::uint32_t j, const Vec2& d) {
      if (p.phase[j] != p.phase[i]) nearest2 = std::min(nearest2, norm2(d));
    });
    nearest[i] = std::sqrt(nearest2);
  }
  std::vector<double> close;
  for (double d : nearest)
    if (std::isfinite(d)) close.push_back(d);
  if (close.empty()) return NAN;
  auto middle = close.begin() + static_cast<std::ptrdiff_t>(close.size() / 2);
  std::nth_element(close.begin(), middle, close.end());
  return *middle;
}

}  // namespace

InterfaceMeasures measure_interface(const Particles<2>& p, const Boundaries<2>& boundaries,
                                    double dx, double support, double fit_radius,
                                    double stray_threshold) {
  InterfaceMeasures m;
  m.gap = median_gap(p, boundaries, 2.0 * dx) / dx;
  const std::vector<double> touching = other_phase_fraction(p, boundaries, 1.5 * dx);
  const std::vector<double> within_support = other_phase_fraction(p, boundaries, support);
  std::vector<Vec2> x;
  std::vector<PhaseId> phase;
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    if (within_support[i] > stray_threshold) ++m.stray_particles;
    if (touching[i] > 0.0) {
      x.push_back(p.position[i]);
      phase.push_back(p.phase[i]);
    }
  }
  m.interface_particles = x.size();
  if (x.empty()) return m;

  const CellGrid<2> grid = grid_for(x, boundaries, fit_radius);
  // Squared distances per particle, summed in index order below: a reduction
  // across threads would make the sum depend on their number.
  std::vector<double> distance2(x.size(), 0.0);
  std::vector<char> fitted_at(x.size(), 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < x.size(); ++i) {
    // Principal axis of the same-phase interface particles around i (i included).
    double n = 1.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;
    for_neighbours(grid, x, i, fit_radius, [&](std::uint32_t j, const Vec2& d) {
      if (phase[j] != phase[i]) return;
      n += 1.0;
      sx -= d[0];
      sy -= d[1];
      sxx += d[0] * d[0];
      sxy += d[0] * d[1];
      syy += d[1] * d[1];
    });
    if (n < 3.0) continue;  // an isolated particle has no local interface to deviate from
    const double mx = sx / n, my = sy / n;
    const double cxx = sxx / n - mx * mx, cxy = sxy / n - mx * my, cyy = syy / n - my * my;
    // Smallest eigenvalue's eigenvector of the covariance is the line's normal.
    const double half_trace = 0.5 * (cxx + cyy);
    const double disc = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
    const double lambda_min = half_trace - disc;
    double nx = cxy, ny = lambda_min - cxx;
    if (std::abs(nx) + std::abs(ny) < 1e-300) {
      nx = cxx <= cyy ? 1.0 : 0.0;
      ny = cxx <= cyy ? 0.0 : 1.0;
    }
    const double len = std::hypot(nx, ny);
    // Distance of i (at the origin of d, i.e. -mean relative to the centroid) to the line.
    const double distance = std::abs((-mx) * nx + (-my) * ny) / len;
    distance2[i] = distance * distance;
    fitted_at[i] = 1;
  }
  double sum2 = 0.0;
  std::size_t fitted = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (fitted_at[i]) {
      sum2 += distance2[i];
      ++fitted;
    }
  m.roughness = fitted ? std::sqrt(sum2 / fitted) / dx : 0.0;
  return m;
}

}  // namespace sph::measures
