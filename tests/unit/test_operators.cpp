// Operator verification (issue 3): the three claims, on small sets, and the machinery they rest on.

#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "sph/verification/operators.hpp"

using namespace sph;
using namespace sph::verification::operators;

namespace {

const Materials materials;
const std::vector<double> ratios = {1.0, 0.5, 0.1, 0.01, 0.001};

}  // namespace

TEST_CASE("manufactured fields: exact derivatives match central differences", "[operators]") {
  // Central differences err by O(step^2 f''') ~ 1e-8 here, far below the tolerance.
  const double step = 1e-4;
  for (Field field : all_fields) {
    const Manufactured m = manufactured(field);
    for (const ScalarField& f : {m.scalar, m.vector[0], m.vector[1]})
      for (const Vec2& x : {Vec2{{0.1, -0.2}}, Vec2{{-0.37, 0.41}}}) {
        const Vec2 ex{{step, 0.0}}, ey{{0.0, step}};
        const double dfx = (f.value(x + ex) - f.value(x - ex)) / (2 * step);
        const double dfy = (f.value(x + ey) - f.value(x - ey)) / (2 * step);
        const double lap = (f.value(x + ex) + f.value(x - ex) + f.value(x + ey) + f.value(x - ey) -
                            4 * f.value(x)) /
                           (step * step);
        INFO("field " << name(field));
        CHECK(f.gradient(x)[0] == Approx(dfx).margin(1e-6));
        CHECK(f.gradient(x)[1] == Approx(dfy).margin(1e-6));
        CHECK(f.laplacian(x) == Approx(lap).margin(1e-3));  // 1e-16 / step^2 rounding
      }
  }
}

TEST_CASE("continuum error model: the smoothing error is second order in kappa h", "[operators]") {
  // 1 - W^(s) = s^2 <r^2>/4 + O(s^4), <r^2> = 2 pi int W r^3 dr = 5/9 h^2 for Wendland C2 in 2D
  // (7/(4 pi) 2 pi int_0^2 (1 - q/2)^4 (2q + 1) q^3 dq = 5/9).
  const double s = 1e-2;
  const double e = continuum_relative_error(Operator::Gradient, KernelKind::WendlandC2, s);
  CHECK(e == Approx(-s * s * (5.0 / 9.0) / 4.0).epsilon(1e-3));
  // The Laplacian's eta^2 = 0.01 h^2 leaves a bias at s -> 0: -int F q^5/(q^2+eta^2) / int F q^3
  // = -1.63 % (Wendland C2); it is what the solver's Morris term converges to.
  const double bias = continuum_relative_error(Operator::Laplacian, KernelKind::WendlandC2, 0.0);
  CHECK(bias == Approx(-0.0163).margin(5e-4));
  CHECK(continuum_relative_error(Operator::Laplacian, KernelKind::WendlandC2, 1e-3) ==
        Approx(bias).margin(1e-6));
}

TEST_CASE("at density ratio 1 the formulations' operators agree to round-off", "[operators]") {
  // heavy_density = 1000, so m_j/rho_j and p/rho^2 are rounded: the sums differ in the last
  // bits, bounded by (n + 10) eps sum |terms| each.
  for (double perturbation : {0.0, 0.25}) {
    ParticleSet set({.dx = 1.0 / 20, .h_over_dx = 1.4, .perturbation = perturbation});
    for (Interface interface : {Interface::Straight, Interface::Circle}) {
      set.assign_phases(interface, 1.0, materials);
      for (Field field : all_fields)
        for (Operator op : all_operators) {
          INFO(name(op) << " " << name(field) << " perturbation " << perturbation);
          CHECK(formulation_disagreement(set, field, op, materials, false) <= 1.0);
        }
    }
    // ... and the measure is not blind: across a jump the formulations differ by far more.
    set.assign_phases(Interface::Straight, 0.5, materials);
    CHECK(formulation_disagreement(set, Field::Linear, Operator::Divergence, materials, false) >
          1e6);
  }
}

TEST_CASE(
    "regular lattice: eq. 10/11 interface errors do not depend on the density ratio, "
    "Monaghan's grow at least like 1/ratio",
    "[operators]") {
  ParticleSet set({.dx = 1.0 / 20, .h_over_dx = 1.4});
  for (Interface interface : {Interface::Straight, Interface::Circle})
    for (Field field : all_fields)
      for (Operator op : all_operators) {
        std::map<double, ErrorNorms> cl, m;
        for (double ratio : ratios) {
          set.assign_phases(interface, ratio, materials);
          cl[ratio] = error_norms(
              set, evaluate(set, op, field, std::string("colagrossi_landrini"), materials),
              Region::Interface);
          m[ratio] =
              error_norms(set, evaluate(set, op, field, std::string("monaghan"), materials),
                          Region::Interface);
        }
        INFO(name(interface) << " " << name(op) << " " << name(field));
        // m_j / rho_j = dx^2 in both phases: the eq. 10/11 sums are the same numbers at every
        // ratio, so E(ratio) - E(1) is rounding (Minkowski on the per-particle bounds).
        const ErrorNorms& one = cl[1.0];
        for (double ratio : ratios)
          CHECK(std::abs(cl[ratio].l2 - one.l2) <=
                0.01 * one.l2 + cl[ratio].rounding + one.rounding);
        // Monaghan: light particle error = E1 + (1/r - 1) S (S: sum over heavy neighbours), so
        // r E(r) rises towards |S| as r falls: E grows at least like 1/r. The Laplacian is
        // shared by both formulations; constant fields leave (f_j - f_i) = 0 in eq. 6.
        const bool exact = m[0.5].l2 <= m[0.5].rounding;
        if (op == Operator::Laplacian || exact) {
          for (double ratio : ratios)
            CHECK(std::abs(m[ratio].l2 - cl[ratio].l2) <= m[ratio].rounding + cl[ratio].rounding);
          continue;
        }
        for (std::size_t k = 1; k < ratios.size(); ++k) {
          const double r1 = ratios[k - 1], r2 = ratios[k];
          CHECK(r2 * m[r2].l2 >= r1 * std::max(m[r1].l2, m[r1].rounding));
        }
      }
}

TEST_CASE("regular lattice, h ~ dx^0.5: observed orders of the smooth field match the analysis",
          "[operators]") {
  SweepSpec spec;
  spec.interfaces = {Interface::Straight};
  spec.density_ratios = {1.0, 0.001};
  spec.fields = {Field::Trigonometric};
  spec.fixed = false;
  spec.formulations = {"monaghan", "colagrossi_landrini"};  // the analysis is of these two
  const auto rows = sweep(spec, materials);
  const auto fits = orders(rows, KernelKind::WendlandC2);
  int compared = 0;
  for (const auto& o : fits) {
    if (std::isnan(o.predicted)) continue;
    INFO(name(o.op) << " " << o.formulation << " " << name(o.region) << " ratio "
                    << o.density_ratio << ": " << o.l2.order << " vs " << o.predicted);
    CHECK(std::abs(o.l2.order - o.predicted) <= 0.3);  // issue 3
    ++compared;
  }
  // Every (operator, formulation, region, ratio) has a prediction but Monaghan's pressure
  // gradient without background pressure across the jump (p/h and grad p terms mix).
  CHECK(compared == 5 * 2 * 2 * 2 - 1);
}

TEST_CASE("polynomial fields on the regular lattice: the error is the lattice moment error",
          "[operators]") {
  // Square lattice: sum (x_j - x_i) (grad_i W)^T V_j = (1 + eps) I and the odd moments
  // vanish, so linear and quadratic fields see exactly eps (the Laplacian: its second moment).
  for (double h_over_dx : {1.4, 2.0}) {
    ParticleSet set({.dx = 1.0 / 20, .h_over_dx = h_over_dx});
    set.assign_phases(Interface::Straight, 1.0, materials);
    for (Field field : {Field::Linear, Field::Quadratic})
      for (Operator op : all_operators) {
        if (field == Field::Linear && op == Operator::Laplacian) continue;  // exact
        const ErrorNorms n = error_norms(
            set, evaluate(set, op, field, std::string("colagrossi_landrini"), materials),
            Region::Bulk);
        const double model =
            std::abs(model_relative_error(op, KernelKind::WendlandC2, 0.0, h_over_dx)) * n.exact_l2;
        INFO(name(op) << " " << name(field) << " h/dx " << h_over_dx);
        CHECK(std::abs(n.l2 - model) <= n.rounding + 1e-10 * model);
      }
  }
}
