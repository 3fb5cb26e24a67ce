#pragma once
// The one marching-squares contour of the measures: the `level` iso-line of node
// values on a square grid (spacing s, nx x ny nodes, row-major in x), with
// linear interpolation along the cell edges; a saddle cell is resolved by the
// mean of its corners. Every closed or open piece counts.

#include <vector>

namespace sph::measures {

struct Contour {
  double length = 0.0;  // of the curve
  double area = 0.0;    // enclosed by it (where the values are above the level)
};

Contour iso_contour(const std::vector<double>& values, int nx, int ny, double s, double level);

}  // namespace sph::measures
