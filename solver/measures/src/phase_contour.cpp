#include "sph/measures/phase_contour.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sph/cell_grid.hpp"
#include "sph/measures/iso_contour.hpp"

namespace sph::measures {

double PhaseShape::circularity() const {
  return perimeter > 0.0 ? 2.0 * std::sqrt(M_PI * enclosed_area) / perimeter : NAN;
}

namespace {

// Colour at the nodes x0 + (i, j) * s, i < nx, j < ny (row-major in i).
template <class K>
std::vector<double> colour_on_grid(const Particles<2>& p, PhaseId phase, double h, Vec2 x0,
                                   double s, int nx, int ny) {
  const KernelEvaluator<K, 2> kernel(h);
  const std::size_t n = p.fluid_count;
  Box<2> region{Vec2{{x0[0], x0[1]}}, Vec2{{x0[0] + (nx - 1) * s, x0[1] + (ny - 1) * s}}};
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 2; ++a) {
      region.lo[a] = std::min(region.lo[a], p.position[i][a]);
      region.hi[a] = std::max(region.hi[a], p.position[i][a]);
    }
  CellGrid<2> grid(region, kernel.support(), {false, false});
  grid.build(p.position.data(), n);
  std::vector<double> colour(static_cast<std::size_t>(nx) * ny, 0.0);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny; ++j) {
    std::array<NeighbourRange<2>, CellGrid<2>::max_ranges> ranges;
    for (int i = 0; i < nx; ++i) {
      const Vec2 x{{x0[0] + i * s, x0[1] + j * s}};
      const int count = grid.neighbour_ranges(grid.cell_index(grid.cell_coords(x)), ranges);
      double inside = 0.0, all = 0.0;
      for (int r = 0; r < count; ++r)
        for (std::uint32_t q = ranges[r].begin; q < ranges[r].end; ++q) {
          const std::uint32_t k = grid.order()[q];
          const double w = p.mass[k] / p.density[k] * kernel.value(norm(x - p.position[k]));
          all += w;
          if (p.phase[k] == phase) inside += w;
        }
      colour[static_cast<std::size_t>(j) * nx + i] = all > 0.0 ? inside / all : 0.0;
    }
  }
  return colour;
}

}  // namespace

PhaseShape phase_shape(const Particles<2>& p, PhaseId phase, KernelKind kernel, double h,
                       double grid_spacing) {
  PhaseShape shape;
  Box<2> box{Vec2{{INFINITY, INFINITY}}, Vec2{{-INFINITY, -INFINITY}}};
  for (std::size_t i = 0; i < p.fluid_count; ++i) {
    if (p.phase[i] != phase) continue;
    shape.area += p.mass[i] / p.density[i];
    for (int a = 0; a < 2; ++a) {
      box.lo[a] = std::min(box.lo[a], p.position[i][a]);
      box.hi[a] = std::max(box.hi[a], p.position[i][a]);
    }
  }
  if (!(shape.area > 0.0)) return shape;
  // The contour lies within one support of the phase's particles; one more node
  // each side keeps it off the grid's edge.
  const double margin = support_factor(kernel) * h + grid_spacing;
  const Vec2 x0{{box.lo[0] - margin, box.lo[1] - margin}};
  const int nx = static_cast<int>(std::ceil((box.hi[0] - box.lo[0] + 2 * margin) / grid_spacing)) + 1;
  const int ny = static_cast<int>(std::ceil((box.hi[1] - box.lo[1] + 2 * margin) / grid_spacing)) + 1;
  const std::vector<double> colour = with_kernel(kernel, [&](auto k) {
    return colour_on_grid<decltype(k)>(p, phase, h, x0, grid_spacing, nx, ny);
  });
  const Contour contour = iso_contour(colour, nx, ny, grid_spacing, 0.5);
  shape.perimeter = contour.length;
  shape.enclosed_area = contour.area;
  return shape;
}

}  // namespace sph::measures
