// Why Monaghan's formulation fails in its first steps at small density ratios:
// the first-step acceleration of a light particle next to a flat interface at rest,
// against its closed form. At rest u_ij = 0, so the continuity sums (eqs. 6 and 10)
// vanish exactly; the kick comes from the momentum equation.
//
// Derivation (lattice of spacing dx, masses m_j = rho_j dx^2, so V_j = dx^2; heavy
// rho_X below the interface y_I, light rho_Y = r rho_X above; hydrostatic pressure
// p(y), continuous, slopes rho_X g and rho_Y g; light particle i at y_i = y_I + d).
// Let S = dx^2 sum_{j heavy} grad W_ij = -s e_y (it points to the heavy side; s > 0,
// s -> w1(d) = int W(sqrt(xi^2 + d^2)) dxi in the continuum) and use
// dx^2 sum_all grad W_ij = 0 and dx^2 sum_all (y_j - y_i) grad W_ij = e_y (lattice moments).
//   eq. 8 (Monaghan): a_i = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij + g
//     with p_j = p_i + dp_j: the p_i part gives -p_i S [(rho_X - rho_Y)/rho_Y^2 + 1/rho_X -
//     1/rho_Y] = p_i s (1 - r)^2 / (r^2 rho_X) e_y; the dp_j part cancels g except for the pressure
//     kink, -g (1 - r) d s e_y. So
//       a_y = s [p_i (1 - r)^2 / (r^2 rho_X) - g (1 - r) d]:        grows like 1/r^2.
//   eq. 11 (Colagrossi-Landrini): a_i = -(1/rho_i) sum_j (p_i + p_j) V_j grad W_ij + g:
//     the p_i part vanishes (sum_all grad W = 0), the dp_j part leaves the kink only:
//       a_y = g (1 - r)/r T,  T = dx^2 sum_{j heavy} (y_j - y_I) dW_ij/dy_i:  grows like 1/r.
// Neglected: the densities' hydrostatic variation (g H/c^2 = 1% here) and the lattice
// moments' error (a few %, docs/theory.md): the tolerance below is 3% of the largest
// term plus 0.1 g.

#include <catch2/catch.hpp>
#include <cmath>

#include "sph/kernel.hpp"
#include "sph/run.hpp"

using namespace sph;

namespace {

Solver<2> hydrostatic_at_rest(const std::string& formulation, double ratio, int resolution) {
  std::map<std::string, RawValue> input;
  for (const std::string& s :
       {"formulation=" + formulation, "density_ratio=" + std::to_string(ratio),
        "resolution=" + std::to_string(resolution)}) {
    auto [k, v] = parse_override(s);
    input[k] = v;
  }
  const Scene& scene = *find_scene("hydrostatic");
  BuiltScene built = scene.build(resolve_scene_input(scene, input));
  return Solver<2>(std::move(built.initial));
}

// s and T of the derivation, summed over a lattice half plane of spacing dx below
// the interface, for a particle at height d above it (Wendland C2).
std::pair<double, double> lattice_sums(double dx, double h, double d) {
  const KernelEvaluator<WendlandC2, 2> kernel(h);
  double s = 0.0, T = 0.0;
  const int reach = static_cast<int>(std::ceil(kernel.support() / dx)) + 2;
  for (int row = 0; row < reach; ++row)
    for (int col = -reach; col <= reach; ++col) {
      const double x = col * dx, y = -(row + 0.5) * dx;  // heavy lattice points
      const double dy = d - y;                           // y_i - y_j > 0
      const double r = std::hypot(x, dy);
      const double dWdy = kernel.gradient_factor(r) * dy;  // d W_ij / d y_i < 0
      s -= dx * dx * dWdy;
      T += dx * dx * y * dWdy;
    }
  return {s, T};
}

}  // namespace

TEST_CASE(
    "first step at rest: the density rate is zero, the light interface particle's kick is eq. 8's",
    "[formulation][interface]") {
  const int resolution = 20;  // H/dx, H = 1: interface at y = 0.5, dx = 0.05, h = 1.5 dx
  const double dx = 1.0 / resolution, h = 1.5 * dx, g = 1.0, y_interface = 0.5;
  for (double ratio : {0.5, 0.1, 0.05, 0.01})
    for (const char* formulation : {"monaghan", "colagrossi_landrini"}) {
      Solver<2> solver = hydrostatic_at_rest(formulation, ratio, resolution);
      const Particles<2>& p = solver.particles();
      const Rates<2>& rates = solver.rates();
      int checked = 0;
      for (std::size_t i = 0; i < p.fluid_count; ++i) {
        CHECK(rates.density_rate[i] == 0.0);  // u_ij = 0: eqs. 6 and 10 vanish exactly
        const double d = p.position[i][1] - y_interface;
        if (p.phase[i] != 1 || d > dx || std::abs(p.position[i][0] - 0.5) > 0.25) continue;
        const auto [s, T] = lattice_sums(dx, h, d);
        const double rho_heavy = 1.0;
        const double kick =
            s * p.pressure[i] * (1 - ratio) * (1 - ratio) / (ratio * ratio * rho_heavy);
        const double kink = s * g * (1 - ratio) * d;
        const bool monaghan = std::string(formulation) == "monaghan";
        const double predicted = monaghan ? kick - kink : g * (1 - ratio) / ratio * T;
        const double tolerance =
            0.03 * (monaghan ? std::max(kick, kink) : std::abs(predicted)) + 0.1 * g;
        INFO(formulation << ", ratio " << ratio << ": a_y " << rates.acceleration[i][1]
                         << ", predicted " << predicted << " (s = " << s << ", T = " << T
                         << ", p_i = " << p.pressure[i] << ")");
        CHECK(std::abs(rates.acceleration[i][1] - predicted) <= tolerance);
        ++checked;
      }
      CHECK(checked >= 8);
    }
}
