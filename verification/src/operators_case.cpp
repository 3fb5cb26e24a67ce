// The `operators` verification case: sweeps, checks, and the files under DIR/operators/.
// quick: regular lattice, h/dx fixed for every interface/ratio/field, h/dx growing for the
//        trigonometric field (straight interface, ratios 1, 0.1, 0.001); seconds.
// full:  every perturbation, interface, ratio and field on both refinement paths; minutes.

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "sph/output.hpp"
#include "sph/verification/operators.hpp"

namespace sph::verification {

using namespace operators;

namespace {

const std::vector<double> refinement_levels = {1.0 / 20, 1.0 / 40, 1.0 / 80, 1.0 / 160};

// E(ratio) of every (interface, level, field, operator) for one formulation, interface region.
using SeriesKey = std::tuple<std::string, double, int, int, int>;
std::map<SeriesKey, std::map<double, const ErrorRow*>> interface_series(
    const std::vector<ErrorRow>& rows, const std::string& formulation) {
  std::map<SeriesKey, std::map<double, const ErrorRow*>> out;
  for (const auto& r : rows)
    if (r.perturbation == 0.0 && r.formulation == formulation && r.region == Region::Interface)
      out[{r.refinement, r.dx, static_cast<int>(r.interface), static_cast<int>(r.field),
           static_cast<int>(r.op)}][r.density_ratio] = &r;
  return out;
}

std::string series_name(const SeriesKey& k) {
  return fmt::format("{} dx=1/{:.0f} {} {} {}", std::get<0>(k), 1.0 / std::get<1>(k),
                     name(static_cast<Interface>(std::get<2>(k))),
                     name(static_cast<Field>(std::get<3>(k))),
                     name(static_cast<Operator>(std::get<4>(k))));
}

}  // namespace

CaseResult operators_case(const CaseContext& ctx) {
  if (ctx.threads > 0) omp_set_num_threads(ctx.threads);
  const bool full = ctx.suite == "full";
  const Materials materials;
  const KernelKind kernel = KernelKind::WendlandC2;
  CaseResult r;

  SweepSpec fixed, growing;
  fixed.dx_levels = growing.dx_levels = refinement_levels;
  fixed.growing = false;
  growing.fixed = false;
  if (full) {
    fixed.perturbations = growing.perturbations = {0.0, 0.05, 0.1, 0.25};
  } else {
    growing.interfaces = {Interface::Straight};
    growing.density_ratios = {1.0, 0.1, 0.001};
    growing.fields = {Field::Trigonometric};
  }
  std::vector<ErrorRow> rows = sweep(fixed, materials);
  {
    std::vector<ErrorRow> g = sweep(growing, materials);
    rows.insert(rows.end(), g.begin(), g.end());
  }
  const std::vector<OrderRow> order_rows = orders(rows, kernel);

  // 1. At density ratio 1 the formulations' operators agree to round-off; away from the
  //    interface at every ratio; the viscous term (shared) everywhere at every ratio.
  {
    double at_one = 0.0, bulk = 0.0, viscous = 0.0;
    for (double perturbation : {0.0, 0.1}) {
      ParticleSet set({.dx = 1.0 / 40, .h_over_dx = 1.4, .perturbation = perturbation});
      for (Interface interface : {Interface::Straight, Interface::Circle}) {
        set.assign_phases(interface, 1.0, materials);
        for (Field field : all_fields)
          for (Operator op : all_operators)
            at_one = std::max(at_one, formulation_disagreement(set, field, op, materials, false));
        set.assign_phases(interface, 0.001, materials);
        for (Field field : all_fields) {
          for (Operator op : all_operators)
            bulk = std::max(bulk, formulation_disagreement(set, field, op, materials, true));
          viscous = std::max(
              viscous, formulation_disagreement(set, field, Operator::Laplacian, materials, false));
        }
      }
    }
    const std::string why =
        "rounding: (n + 10) eps sum_j |term_ij| for each (Higham's bound for a sum of n terms)";
    r.checks.push_back(check_at_most("ratio 1: max |M - CL| / rounding bound", at_one, 1.0, why));
    r.checks.push_back(check_at_most("ratio 0.001, bulk: max |M - CL| / rounding bound", bulk, 1.0,
                                     "beyond a support from the interface rho_j = rho_i: " + why));
    r.checks.push_back(
        check_at_most("ratio 0.001, laplacian: max |M - CL| / rounding bound", viscous, 1.0,
                      "the Morris term uses m_j/(rho_i rho_j) in both formulations: " + why));
  }

  // 2. Regular lattice: eq. 10/11 interface errors do not depend on the density ratio.
  //    With m = rho0 dx^2, m_j/rho_j = dx^2 in both phases: the sums are the same numbers,
  //    so E(ratio) - E(1) is rounding only (Minkowski: |E(r) - E(1)| <= R(r) + R(1)).
  double worst_deviation = 0.0, raw_deviation = 0.0;
  std::string worst_series;
  for (const auto& [key, series] : interface_series(rows, "colagrossi_landrini")) {
    const ErrorRow* one = series.count(1.0) ? series.at(1.0) : nullptr;
    if (!one) continue;
    const double e1 = one->norms.l2, r1 = one->norms.rounding;
    for (const auto& [ratio, row] : series) {
      const double change = std::abs(row->norms.l2 - e1);
      const double deviation = std::max(0.0, change - row->norms.rounding - r1) / std::max(e1, r1);
      if (e1 > r1) raw_deviation = std::max(raw_deviation, change / e1);
      if (deviation >= worst_deviation) {
        worst_deviation = deviation;
        worst_series = series_name(key);
      }
    }
  }
  r.checks.push_back(check_at_most(
      "CL interface L2: max |E(ratio) - E(1)| / E(1) beyond rounding", worst_deviation, 0.01,
      "issue 3: the same within 1 % from ratio 1 to 0.001 (m_j/rho_j = dx^2 in both phases)"));
  r.details["colagrossi_landrini_ratio_deviation"] = {
      {"beyond_rounding", worst_deviation}, {"raw", raw_deviation}, {"series", worst_series}};

  // 3. Regular lattice: Monaghan's interface errors grow at least in proportion to 1/ratio.
  //    Light particle i: eq. 6 = eq. 10 + (1/ratio - 1) S_i, S_i the sum over heavy neighbours;
  //    eq. 8 likewise with p_i/ratio: ratio E(ratio) -> |S| increases as the ratio falls while
  //    the ratio-1 error is small against S.
  double slowest_growth = INFINITY;
  std::string slowest_series;
  for (const auto& [key, series] : interface_series(rows, "monaghan")) {
    if (static_cast<Operator>(std::get<4>(key)) == Operator::Laplacian) continue;
    const bool exact = std::all_of(series.begin(), series.end(), [](const auto& s) {
      return s.second->norms.l2 <= s.second->norms.rounding;
    });
    if (exact) continue;  // constant field, divergence and gradient: (f_j - f_i) = 0 exactly
    const ErrorRow* previous = nullptr;
    for (auto it = series.rbegin(); it != series.rend(); ++it) {  // ratio 1 down to 0.001
      const ErrorRow* row = it->second;
      if (previous) {
        const double growth =
            (row->density_ratio * row->norms.l2) /
            (previous->density_ratio * std::max(previous->norms.l2, previous->norms.rounding));
        if (growth < slowest_growth) {
          slowest_growth = growth;
          slowest_series = fmt::format("{} ratio {} -> {}", series_name(key),
                                       previous->density_ratio, row->density_ratio);
        }
      }
      previous = row;
    }
  }
  r.checks.push_back(check_at_least(
      "Monaghan interface L2: min [r2 E(r2)] / [r1 E(r1)] over consecutive ratios r1 > r2",
      slowest_growth, 1.0,
      "eqs. 6 and 8 weight the other phase by 1/ratio: E = |E1 + (1/r - 1) S|, so the quotient "
      "tends to (1 - r2)/(1 - r1) > 1 where |E1| << |S|"));
  r.details["monaghan_slowest_growth"] = {{"value", slowest_growth}, {"series", slowest_series}};

  // 4. Observed orders, smooth field, regular lattice, h/dx growing: within 0.3 of the analysis.
  // 5. Polynomial fields on the regular lattice: the error is the lattice moment error
  //    exactly (odd moments vanish, even ones are (1 + eps) I): the solver's sums reproduce it.
  double worst_order = 0.0;
  std::string worst_order_row;
  for (const auto& o : order_rows) {
    if (o.perturbation != 0.0 || o.refinement != "growing" || o.field != Field::Trigonometric)
      continue;
    if (std::isnan(o.predicted) || std::isnan(o.l2.order)) continue;
    const double d = std::abs(o.l2.order - o.predicted);
    if (d >= worst_order) {
      worst_order = d;
      worst_order_row =
          fmt::format("{} {} {} ratio {} {}: {:.3f} vs {:.3f}", name(o.op), o.formulation,
                      name(o.region), o.density_ratio, name(o.interface), o.l2.order, o.predicted);
    }
  }
  r.checks.push_back(check_at_most(
      "trigonometric, regular lattice, h ~ dx^0.5: max |order - predicted|", worst_order, 0.3,
      "issue 3; prediction: lattice moment + continuum smoothing error (Quinlan et al. 2006), "
      "or the one-sided sums for Monaghan across the jump (0, pressure -1)"));
  r.details["worst_order"] = worst_order_row;

  double worst_identity = 0.0;
  for (const auto& row : rows) {
    if (row.perturbation != 0.0 || row.region != Region::Bulk ||
        row.formulation != "colagrossi_landrini")
      continue;
    if (row.field != Field::Quadratic &&
        !(row.field == Field::Linear && row.op != Operator::Laplacian))
      continue;
    const double model =
        std::abs(model_relative_error(row.op, kernel, 0.0, row.h / row.dx)) * row.norms.exact_l2;
    const double tolerance = row.norms.rounding + 1e-10 * model;  // + the lattice sum's rounding
    worst_identity = std::max(worst_identity, std::abs(row.norms.l2 - model) / tolerance);
  }
  r.checks.push_back(check_at_most(
      "linear/quadratic fields: |E - |eps(h/dx)| |exact|| / rounding", worst_identity, 1.0,
      "square lattice: sum (x_j - x_i) grad W V = (1 + eps) I, odd moments vanish"));

  // Files.
  namespace fs = std::filesystem;
  fs::create_directories(ctx.out_dir);
  write_file_atomically(ctx.out_dir / "operators.csv", csv(rows));
  write_file_atomically(ctx.out_dir / "operators_orders.csv", orders_csv(order_rows));

  // The viscous term across a viscosity jump (equal nu): reported, not asserted.
  nlohmann::json shear = nlohmann::json::array();
  // At fixed h/dx a piecewise-linear field is scale invariant: rho |a| h / tau is the same at
  // every dx (two levels shown), so |a| itself grows like 1/h.
  for (double dx : {1.0 / 20, 1.0 / 80}) {
    ParticleSet set({.dx = dx, .h_over_dx = 1.4});
    for (double ratio : fixed.density_ratios) {
      const ErrorNorms n = shear_layer_norms(set, ratio, materials, Region::Interface);
      shear.push_back({{"dx", dx}, {"density_ratio", ratio}, {"l2", n.l2}, {"max", n.max}});
    }
  }

  nlohmann::json lattice = nlohmann::json::array();
  for (double hr : {1.0, 1.2, 1.4, 1.4 * std::sqrt(2.0), 2.8, 2.8 * std::sqrt(2.0)}) {
    const double first = lattice_relative_error(Operator::Gradient, kernel, hr);
    const double second = model_relative_error(Operator::Laplacian, kernel, 0.0, hr);
    lattice.push_back({{"h_over_dx", hr}, {"first_derivative", first}, {"laplacian", second}});
  }

  // The error model against the observation, level by level (regular lattice, bulk).
  nlohmann::json model_json = nlohmann::json::array();
  const double kappa = std::sqrt(2.0) * trigonometric_wavenumber();
  for (const std::string path : {"fixed", "growing"})
    for (double dx : refinement_levels) {
      for (Operator op : all_operators) {
        if (op == Operator::PressureGradientBackground) continue;
        for (const auto& row : rows)
          if (row.refinement == path && row.dx == dx && row.perturbation == 0.0 &&
              row.interface == Interface::Straight && row.density_ratio == 1.0 &&
              row.field == Field::Trigonometric && row.op == op &&
              row.formulation == "colagrossi_landrini" &&
              row.region == Region::Bulk) {
            const double observed = row.norms.l2 / row.norms.exact_l2;
            const double model =
                std::abs(model_relative_error(op, kernel, kappa * row.h, row.h / row.dx));
            model_json.push_back({{"refinement", path},
                                  {"dx", dx},
                                  {"h", row.h},
                                  {"operator", name(op)},
                                  {"observed", observed},
                                  {"model", model}});
          }
      }
    }
  r.details["model_vs_observed_trigonometric"] = model_json;

  nlohmann::json orders_json = nlohmann::json::array();
  for (const auto& o : order_rows)
    if (o.perturbation == 0.0 && o.field == Field::Trigonometric)
      orders_json.push_back({{"refinement", o.refinement},
                             {"interface", name(o.interface)},
                             {"density_ratio", o.density_ratio},
                             {"operator", name(o.op)},
                             {"formulation", o.formulation},
                             {"region", name(o.region)},
                             {"order_l2", o.l2.order},
                             {"stderr_l2", o.l2.standard_error},
                             {"predicted", o.predicted}});
  r.details["suite"] = full ? "full" : "quick";
  r.details["files"] = {"operators.csv", "operators_orders.csv", "summary.json"};
  r.details["orders_trigonometric_regular_lattice"] = orders_json;
  r.details["lattice_floor"] = lattice;
  r.details["shear_layer"] = shear;
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : r.checks)
    checks.push_back({{"name", c.name},
                      {"value", c.value},
                      {"relation", c.relation},
                      {"bound", c.bound},
                      {"passed", c.passed},
                      {"why", c.why}});
  write_file_atomically(
      ctx.out_dir / "summary.json",
      nlohmann::json{
          {"case", "operators"}, {"passed", r.passed()}, {"checks", checks}, {"metrics", r.details}}
              .dump(2) +
          "\n");
  return r;
}

}  // namespace sph::verification
