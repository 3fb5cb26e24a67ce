#include "sph/measures/iso_contour.hpp"

#include <cmath>

#include "sph/vec.hpp"

namespace sph::measures {
namespace {

// Twice the signed area of a polygon (shoelace).
double twice_area(const Vec2* v, int n) {
  double a = 0.0;
  for (int k = 0; k < n; ++k) a += v[k][0] * v[(k + 1) % n][1] - v[(k + 1) % n][0] * v[k][1];
  return a;
}

}  // namespace

Contour iso_contour(const std::vector<double>& c, int nx, int ny, double s, double level) {
  double length = 0.0, area = 0.0;  // area in units of s^2
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      // Corners counter-clockwise from the bottom left; edge e joins corner e and e+1.
      const std::size_t row = static_cast<std::size_t>(j) * nx, next = row + nx;
      const double v[4] = {c[row + i], c[row + i + 1], c[next + i + 1], c[next + i]};
      const double cx[4] = {0, 1, 1, 0}, cy[4] = {0, 0, 1, 1};
      bool in[4];
      int inside = 0;
      for (int k = 0; k < 4; ++k) inside += in[k] = v[k] > level;
      if (inside == 0) continue;
      if (inside == 4) {
        area += 1.0;
        continue;
      }
      Vec2 crossing[4];
      for (int e = 0; e < 4; ++e) {
        const int a = e, b = (e + 1) % 4;
        if (in[a] == in[b]) continue;
        const double t = (level - v[a]) / (v[b] - v[a]);
        crossing[e] = Vec2{{cx[a] + t * (cx[b] - cx[a]), cy[a] + t * (cy[b] - cy[a])}};
      }
      auto segment = [&](int e0, int e1) { length += s * norm(crossing[e0] - crossing[e1]); };
      const bool saddle = inside == 2 && in[0] == in[2];
      const bool centre_in = 0.25 * (v[0] + v[1] + v[2] + v[3]) > level;
      if (!saddle || centre_in) {
        // The inside part is one polygon: inside corners and crossings, in order.
        Vec2 polygon[8];
        int n = 0;
        for (int k = 0; k < 4; ++k) {
          if (in[k]) polygon[n++] = Vec2{{cx[k], cy[k]}};
          if (in[k] != in[(k + 1) % 4]) polygon[n++] = crossing[k];
        }
        area += 0.5 * twice_area(polygon, n);
      } else {
        // Two inside corners cut off, each a triangle.
        for (int k = 0; k < 4; ++k)
          if (in[k]) {
            const Vec2 t[3] = {crossing[(k + 3) % 4], Vec2{{cx[k], cy[k]}}, crossing[k]};
            area += 0.5 * twice_area(t, 3);
          }
      }
      if (!saddle) {
        int ends[2], m = 0;
        for (int e = 0; e < 4; ++e)
          if (in[e] != in[(e + 1) % 4]) ends[m++] = e;
        segment(ends[0], ends[1]);
        continue;
      }
      // Cut off the two corners whose state differs from the cell centre's;
      // corner k lies between edges k-1 and k.
      for (int k = 0; k < 4; ++k)
        if (in[k] != centre_in) segment((k + 3) % 4, k);
    }
  return {length, area * s * s};
}


}  // namespace sph::measures
