#pragma once
// Operator verification with manufactured solutions (issue 3).
//
// The discrete operators of both formulations, evaluated on particle sets where
// the exact answer is known:
//   divergence          eq. 6 (m_j/rho_i) vs eq. 10 (m_j/rho_j)   -- the solver's continuity pass
//   gradient            eq. 6 form vs eq. 10 form                  -- here (not in the solver)
//   pressure gradient   eq. 8 vs eq. 11, with and without a background pressure -- momentum pass
//   laminar viscosity   Morris et al. (1997) Laplacian, as the solver has it    -- momentum pass
//
// A set is a square lattice of spacing dx covering the target square
// [-1/2, 1/2]^2, optionally perturbed, inside a frame of source-only particles
// (ghosts) at least one support wide: every target has a full support, so no
// edge exclusion is needed and the fields need not be periodic. Two phases are
// split by the line y = 0 (light above) or by the circle |x| = 1/4 (light inside),
// with equal spacing in both and m = rho0 dx^2.

#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "sph/cell_grid.hpp"
#include "sph/formulations/formulation.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbour_list.hpp"
#include "sph/particles.hpp"
#include "sph/vec.hpp"
#include "sph/verification/verification.hpp"

namespace sph::verification::operators {

// f = c + gx x + gy y + axx x^2 + axy x y + ayy y^2 + A sin(k x + phase_x) cos(k y + phase_y)
struct ScalarField {
  double c = 0.0, gx = 0.0, gy = 0.0, axx = 0.0, axy = 0.0, ayy = 0.0;
  double amplitude = 0.0, k = 0.0, phase_x = 0.0, phase_y = 0.0;
  double value(const Vec2& x) const;
  Vec2 gradient(const Vec2& x) const;
  double laplacian(const Vec2& x) const;
};

enum class Field { Constant, Linear, Quadratic, Trigonometric };
inline constexpr std::array<Field, 4> all_fields = {Field::Constant, Field::Linear,
                                                    Field::Quadratic, Field::Trigonometric};

// A scalar field (pressure, gradient) and a vector field (divergence, Laplacian) of one kind.
struct Manufactured {
  ScalarField scalar;
  std::array<ScalarField, 2> vector;
};
Manufactured manufactured(Field field);
// Wave number of the trigonometric fields: k = 2 pi (one period across the target square);
// every Fourier mode of them has |kappa| = sqrt(2) k.
double trigonometric_wavenumber();

enum class Interface { Straight, Circle };
inline constexpr double circle_radius = 0.25;

enum class Operator {
  Divergence,
  Gradient,
  PressureGradient,
  PressureGradientBackground,
  Laplacian
};
inline constexpr std::array<Operator, 5> all_operators = {
    Operator::Divergence, Operator::Gradient, Operator::PressureGradient,
    Operator::PressureGradientBackground, Operator::Laplacian};

enum class Region { Bulk, Interface };

std::string_view name(Field);
std::string_view name(Interface);
std::string_view name(Operator);
std::string_view name(Region);
// The formulation names with the seed paper's two first (monaghan, colagrossi_landrini).
std::vector<std::string> paper_first(std::vector<std::string> names);

// What the operators act on, besides the fields.
struct Materials {
  double heavy_density = 1000.0;      // rho0 of the heavy phase (not 1: at ratio 1 the two
                                      // formulations then differ in rounding, not bitwise)
  double dynamic_viscosity = 1e-3;    // mu, the same in both phases (see laplacian_exact)
  double background_pressure = 10.0;  // added for PressureGradientBackground (fields are O(1))
};

struct SetSpec {
  double dx = 1.0 / 40.0;
  double h_over_dx = 1.4;
  double perturbation = 0.0;  // each coordinate displaced by U(-a, a) dx, a = perturbation
  std::uint64_t seed = 3;
  KernelKind kernel = KernelKind::WendlandC2;
};

// Positions and neighbour list: independent of phases and fields, so one set
// serves every interface, density ratio and field.
class ParticleSet {
 public:
  explicit ParticleSet(const SetSpec& spec);

  const SetSpec& spec() const { return spec_; }
  double h() const { return spec_.h_over_dx * spec_.dx; }
  double support() const { return support_factor(spec_.kernel) * h(); }
  std::size_t targets() const { return particles_.fluid_count; }

  // Phase, density rho0 of the phase and mass rho0 dx^2 of every particle.
  void assign_phases(Interface interface, double density_ratio, const Materials& materials);
  Interface interface() const { return interface_; }
  double density_ratio() const { return density_ratio_; }
  // Distance of target i from the interface, and its region.
  double interface_distance(std::size_t i) const;
  Region region(std::size_t i) const;

  Particles<2>& particles() { return particles_; }
  const Particles<2>& particles() const { return particles_; }
  const NeighbourList<2>& neighbours() const { return neighbours_; }
  // sigma_i = sum_j W_ij of every particle (positions only), for the number-density formulations.
  const std::vector<double>& number_density() const { return number_density_; }

 private:
  SetSpec spec_;
  Particles<2> particles_;
  CellGrid<2> grid_;
  NeighbourList<2> neighbours_;
  std::vector<double> number_density_;
  Interface interface_ = Interface::Straight;
  double density_ratio_ = 1.0;
};

// One operator of one formulation on every target: the estimate (scalars in
// component 0), the exact value, and sum_j |c_ij| (|f_j -+ f_i| + |f_i| + |f_j|) for
// a term c_ij (f_j -+ f_i): the size of the terms and of their rounded inputs, so
// that a rounding bound can be put on the estimate.
struct Estimate {
  bool scalar = false;
  std::vector<Vec2> value, exact;
  std::vector<double> term_magnitude;
  std::vector<std::uint32_t> neighbour_count;
  // A priori bound on the rounding error of value[i] (Higham: recursive summation
  // of n terms errs by at most (n - 1) eps sum |terms|; a few more eps per term for
  // forming it): (n + 4) eps sum_j |term_ij|.
  double rounding_bound(std::size_t i) const;
};

// Sets the fields, runs the solver's pass (or the gradient here) and collects the estimate.
// Acceleration a is turned into an operator estimate: pressure gradient -rho_i a_i, Laplacian
// rho_i a_i / mu; divergence -(drho/dt)_i / rho_i (eqs. 6 and 10 both give drho/dt = -rho_i div u).
Estimate evaluate(ParticleSet& set, Operator op, Field field, const std::string& formulation,
                  const Materials& materials);

struct ErrorNorms {
  std::size_t count = 0;
  double l2 = 0.0;  // root mean square of |estimate - exact| over the region
  double max = 0.0;
  double rounding = 0.0;  // root mean square of the rounding bounds: l2 below it is round-off
  double exact_l2 = 0.0;  // root mean square of |exact|, for relative errors
};
ErrorNorms error_norms(const ParticleSet& set, const Estimate& e, Region region);

// Largest |Monaghan_i - ColagrossiLandrini_i| / (rounding bound of each, summed) over the
// targets (those of the bulk only if bulk_only): at most 1 where they agree to round-off.
double formulation_disagreement(ParticleSet& set, Field field, Operator op,
                                const Materials& materials, bool bulk_only);

// The laminar-viscosity term across a viscosity jump (straight interface, equal kinematic
// viscosity, so mu_light / mu_heavy = density ratio): the two-layer shear flow
// u = (tau y / mu(y), 0), whose shear stress tau is continuous, so div(mu grad u) = 0 and
// the exact acceleration is zero. Norms of rho_i |a_i| h / tau (the flux imbalance in
// units of the stress over a smoothing length).
ErrorNorms shear_layer_norms(ParticleSet& set, double density_ratio, const Materials& materials,
                             Region region);

// One line of operators.csv.
struct ErrorRow {
  std::string refinement;  // "fixed" (h/dx constant), "growing" (h ~ dx^0.5)
  int level = 0;
  double dx = 0.0, h = 0.0, perturbation = 0.0;
  Interface interface = Interface::Straight;
  double density_ratio = 1.0;
  Field field = Field::Constant;
  Operator op = Operator::Divergence;
  std::string formulation = "colagrossi_landrini";
  Region region = Region::Bulk;
  ErrorNorms norms;
};

struct SweepSpec {
  std::vector<double> perturbations = {0.0};
  std::vector<Interface> interfaces = {Interface::Straight, Interface::Circle};
  std::vector<double> density_ratios = {1.0, 0.5, 0.1, 0.01, 0.001};
  std::vector<Field> fields = {all_fields.begin(), all_fields.end()};
  std::vector<double> dx_levels = {1.0 / 20, 1.0 / 40, 1.0 / 80, 1.0 / 160};
  bool fixed = true;    // h/dx = h_over_dx at every level
  bool growing = true;  // h/dx = h_over_dx (dx0/dx)^(1 - growth_exponent)
  double h_over_dx = 1.4;
  double growth_exponent = 0.5;  // h ~ dx^growth_exponent on the growing path
  std::uint64_t seed = 3;
  std::vector<std::string> formulations = paper_first(formulation_names());  // every registered one
};
std::vector<ErrorRow> sweep(const SweepSpec& spec, const Materials& materials);

// Observed order: least-squares slope of log(error) against log(h) (GSL), with
// its standard error; nan where fewer than three levels are above round-off.
struct OrderFit {
  double order = 0.0, standard_error = 0.0;
  int points = 0;
  bool exact = false;  // every level at round-off: the operator is exact for this field
};
OrderFit fit_order(const std::vector<double>& h, const std::vector<double>& error,
                   const std::vector<double>& rounding);

// The error model of the regular lattice (Quinlan et al. 2006: smoothing error plus
// discretisation error), both signed and relative to the exact value:
// - continuum (dx/h -> 0, smoothing alone) for a Fourier mode of wave number kappa:
//   W^(kappa h) - 1 for the first-derivative operators, and for the Laplacian
//   (Morris operator with eta^2 = 0.01 h^2) / (-kappa^2) - 1; at kappa = 0 the Laplacian
//   keeps the bias of eta (-1.6 % for Wendland C2), the others are exact;
// - lattice: the moment of the infinite square lattice minus its continuum value
//   (first moment sum (x_j - x_i) (grad_i W)_x V_j for the first-derivative operators,
//   the Morris Laplacian of x^2 for the Laplacian): the floor at this h/dx.
double continuum_relative_error(Operator op, KernelKind kernel, double kappa_h);
double lattice_relative_error(Operator op, KernelKind kernel, double h_over_dx);
double model_relative_error(Operator op, KernelKind kernel, double kappa_h, double h_over_dx);
// Order the model predicts over the (h, h/dx) of a refinement path for a field of
// wave number kappa (0 for the polynomial fields).
double predicted_order(Operator op, KernelKind kernel, double kappa, const std::vector<double>& h,
                       const std::vector<double>& h_over_dx);

// One line of the order table.
struct OrderRow {
  std::string refinement;
  double perturbation = 0.0;
  Interface interface = Interface::Straight;
  double density_ratio = 1.0;
  Field field = Field::Constant;
  Operator op = Operator::Divergence;
  std::string formulation = "colagrossi_landrini";
  Region region = Region::Bulk;
  OrderFit l2, max;
  double predicted = 0.0;  // nan where the analysis gives no single number
};
std::vector<OrderRow> orders(const std::vector<ErrorRow>& rows, KernelKind kernel);

std::string csv(const std::vector<ErrorRow>& rows);
std::string orders_csv(const std::vector<OrderRow>& rows);
// Markdown tables of these files: studies/verify_report.py.

}  // namespace sph::verification::operators

namespace sph::verification {
// The `operators` case (registered in cases.cpp): ctx.suite "quick" or "full".
CaseResult operators_case(const CaseContext& ctx);
}  // namespace sph::verification
