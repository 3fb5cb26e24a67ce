// Operator verification with manufactured solutions: particle sets, the
// operators (through the solver's pair loop where the solver has them), error
// norms, order fits and the continuum (smoothing-error) predictions.

#include "sph/verification/operators.hpp"

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <tuple>

#include "sph/constants.hpp"
#include "sph/physics.hpp"
#include "sph/rates.hpp"

namespace sph::verification::operators {

// ---------------------------------------------------------------- fields

double ScalarField::value(const Vec2& x) const {
  double f = c + gx * x[0] + gy * x[1] + axx * x[0] * x[0] + axy * x[0] * x[1] + ayy * x[1] * x[1];
  if (amplitude != 0.0)
    f += amplitude * std::sin(k * x[0] + phase_x) * std::cos(k * x[1] + phase_y);
  return f;
}

Vec2 ScalarField::gradient(const Vec2& x) const {
  Vec2 g{{gx + 2.0 * axx * x[0] + axy * x[1], gy + axy * x[0] + 2.0 * ayy * x[1]}};
  if (amplitude != 0.0) {
    const double sx = std::sin(k * x[0] + phase_x), cx = std::cos(k * x[0] + phase_x);
    const double sy = std::sin(k * x[1] + phase_y), cy = std::cos(k * x[1] + phase_y);
    g[0] += amplitude * k * cx * cy;
    g[1] -= amplitude * k * sx * sy;
  }
  return g;
}

double ScalarField::laplacian(const Vec2& x) const {
  double l = 2.0 * (axx + ayy);
  if (amplitude != 0.0)  // each Fourier mode of sin cos has |kappa|^2 = 2 k^2
    l -= 2.0 * k * k * amplitude * std::sin(k * x[0] + phase_x) * std::cos(k * x[1] + phase_y);
  return l;
}

double trigonometric_wavenumber() {
  return 2.0 * std::numbers::pi;
}

Manufactured manufactured(Field field) {
  // O(1) values and derivatives on the unit target square; generic coefficients (no
  // symmetry with the lattice or the interfaces), and non-zero at the interfaces, so
  // that p_i itself, not only its gradient, is seen by eq. 8 there.
  Manufactured m;
  auto& s = m.scalar;
  auto& u = m.vector[0];
  auto& v = m.vector[1];
  s.c = 1.0;
  u.c = 1.0;
  v.c = -0.5;
  if (field == Field::Constant) return m;
  if (field == Field::Trigonometric) {
    // f = sin(k x + 0.3) cos(k y + 0.7);  u = (sin(k x + 0.3) cos(k y + 0.7), cos(k x + 0.3) sin(k
    // y + 0.7)) so div u = 2 k cos cos and lap u = -2 k^2 u: each is one |kappa| = sqrt(2) k.
    const double k = trigonometric_wavenumber();
    s = ScalarField{.amplitude = 1.0, .k = k, .phase_x = 0.3, .phase_y = 0.7};
    u = s;
    v = ScalarField{.amplitude = 1.0,
                    .k = k,
                    .phase_x = 0.3 + 0.5 * std::numbers::pi,
                    .phase_y = 0.7 - 0.5 * std::numbers::pi};
    return m;
  }
  s.gx = 2.0;  // f = 1 + 2x - y (+ x^2 - xy + 2y^2)
  s.gy = -1.0;
  u.gx = 2.0;  // u = (1 + 2x - y, -0.5 + 0.5x + y) (+ (x^2 - xy + 2y^2, -x^2 + 3xy + y^2))
  u.gy = -1.0;
  v.gx = 0.5;
  v.gy = 1.0;
  if (field == Field::Quadratic) {
    s.axx = 1.0, s.axy = -1.0, s.ayy = 2.0;
    u.axx = 1.0, u.axy = -1.0, u.ayy = 2.0;
    v.axx = -1.0, v.axy = 3.0, v.ayy = 1.0;
  }
  return m;
}

std::string_view name(Field f) {
  switch (f) {
    case Field::Constant:
      return "constant";
    case Field::Linear:
      return "linear";
    case Field::Quadratic:
      return "quadratic";
    case Field::Trigonometric:
      return "trigonometric";
  }
  return "";
}
std::string_view name(Interface i) {
  return i == Interface::Straight ? "straight" : "circle";
}
std::string_view name(Operator o) {
  switch (o) {
    case Operator::Divergence:
      return "divergence";
    case Operator::Gradient:
      return "gradient";
    case Operator::PressureGradient:
      return "pressure_gradient";
    case Operator::PressureGradientBackground:
      return "pressure_gradient_background";
    case Operator::Laplacian:
      return "laplacian";
  }
  return "";
}
std::vector<std::string> paper_first(std::vector<std::string> names) {
  std::stable_partition(names.begin(), names.end(),
                        [](const std::string& n) { return n == "monaghan"; });
  std::stable_partition(names.begin() + (names.front() == "monaghan"), names.end(),
                        [](const std::string& n) { return n == "colagrossi_landrini"; });
  return names;
}

std::string_view name(Region r) {
  return r == Region::Bulk ? "bulk" : "interface";
}

// ---------------------------------------------------------------- particle sets

namespace {

// Uniform in [-1, 1) from the top 53 bits of mt19937_64, whose sequence the C++
// standard fixes (std::uniform_real_distribution is not portable across libraries).
double symmetric_unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-52 - 1.0;
}

}  // namespace

ParticleSet::ParticleSet(const SetSpec& spec) : spec_(spec) {
  const double n_real = 1.0 / spec.dx;
  const int n = static_cast<int>(std::lround(n_real));
  if (n < 4 || std::abs(n_real - n) > 1e-9 * n)
    throw std::invalid_argument("operators: 1/dx must be an integer >= 4");
  const double dx = 1.0 / n;
  spec_.dx = dx;
  // Frame of sources: one support plus the largest displacement of a target outwards and
  // of a frame particle inwards.
  const int frame =
      static_cast<int>(std::ceil(support() / dx + 2.0 * spec.perturbation - 1e-12)) + 1;
  const int sites = n + 2 * frame;
  std::vector<Vec2> displacement(static_cast<std::size_t>(sites) * sites);
  std::mt19937_64 rng(spec.seed);
  for (auto& d : displacement) {
    d[0] = spec.perturbation * dx * symmetric_unit(rng);
    d[1] = spec.perturbation * dx * symmetric_unit(rng);
  }
  auto site = [&](int i, int j) {  // i, j in [-frame, n + frame)
    const Vec2 lattice{{-0.5 + (i + 0.5) * dx, -0.5 + (j + 0.5) * dx}};
    return lattice + displacement[static_cast<std::size_t>(j + frame) * sites + (i + frame)];
  };
  const std::size_t targets = static_cast<std::size_t>(n) * n;
  particles_.reserve(static_cast<std::size_t>(sites) * sites);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) particles_.add(site(i, j), Vec2{}, 1.0, dx * dx, 0);
  std::vector<Vec2> ghosts;
  for (int j = -frame; j < n + frame; ++j)
    for (int i = -frame; i < n + frame; ++i)
      if (i < 0 || j < 0 || i >= n || j >= n) ghosts.push_back(site(i, j));
  const std::size_t framed = targets + ghosts.size();
  // An outer ring, one more frame wide, so that every frame particle a target sees has a
  // full support for its number density sigma = sum W (number-density formulations). Its
  // displacements come from a generator of their own, so the sets above do not change; it
  // lies beyond every target's support, so no target's neighbour list changes either.
  std::mt19937_64 ring_rng(spec.seed + 1);
  for (int j = -2 * frame; j < n + 2 * frame; ++j)
    for (int i = -2 * frame; i < n + 2 * frame; ++i) {
      if (i >= -frame && j >= -frame && i < n + frame && j < n + frame) continue;
      Vec2 x{{-0.5 + (i + 0.5) * dx, -0.5 + (j + 0.5) * dx}};
      x[0] += spec.perturbation * dx * symmetric_unit(ring_rng);
      x[1] += spec.perturbation * dx * symmetric_unit(ring_rng);
      ghosts.push_back(x);
    }
  particles_.resize_ghosts(ghosts.size());
  for (std::size_t g = 0; g < ghosts.size(); ++g) particles_.position[targets + g] = ghosts[g];

  const double half = 0.5 + (frame + 1) * dx;
  grid_ = CellGrid<2>(Box<2>{Vec2{{-half, -half}}, Vec2{{half, half}}}, support(), {false, false});
  grid_.build(particles_.position.data(), particles_.size());
  neighbours_.build(grid_, particles_.position.data(), targets, support());

  // sigma_i = sum_j W_ij of the targets and the frame (the ring's own is never read: 1/dx^2).
  NeighbourList<2> all;
  all.build(grid_, particles_.position.data(), framed, support());
  number_density_.assign(particles_.size(), 1.0 / (dx * dx));
  with_kernel(spec.kernel, [&](auto k) {
    const KernelEvaluator<decltype(k), 2> W(h());
    auto neighbours_of = all.reader();
    for (std::size_t i = 0; i < framed; ++i) {
      double s = 0.0;
      for (const std::uint32_t entry : neighbours_of(i))
        s += W.value(norm(particles_.position[i] - particles_.position[NeighbourList<2>::index(entry)]));
      number_density_[i] = s;
    }
  });
}

void ParticleSet::assign_phases(Interface interface, double density_ratio,
                                const Materials& materials) {
  interface_ = interface;
  density_ratio_ = density_ratio;
  const double dx2 = spec_.dx * spec_.dx;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Vec2& x = particles_.position[i];
    const bool light = interface == Interface::Straight ? x[1] > 0.0 : norm(x) < circle_radius;
    const double rho0 = light ? materials.heavy_density * density_ratio : materials.heavy_density;
    particles_.phase[i] = light ? 1 : 0;
    particles_.density[i] = rho0;
    particles_.mass[i] = rho0 * dx2;
  }
}

double ParticleSet::interface_distance(std::size_t i) const {
  const Vec2& x = particles_.position[i];
  return interface_ == Interface::Straight ? std::abs(x[1]) : std::abs(norm(x) - circle_radius);
}

Region ParticleSet::region(std::size_t i) const {
  return interface_distance(i) < support() ? Region::Interface : Region::Bulk;
}

// ---------------------------------------------------------------- operators

double Estimate::rounding_bound(std::size_t i) const {
  // n - 1 for the sum, and up to ~10 roundings to form each term and to scale the sum
  // (weights, P_i + P_j, the kernel factor, 1/rho_i): (n + 10) eps sum |terms|.
  constexpr double formation_roundings = 10.0;
  return (neighbour_count[i] + formation_roundings) * std::numeric_limits<double>::epsilon() *
         term_magnitude[i];
}

namespace {

// Regularisation of the solver's viscous terms, eta^2 = 0.01 h^2 (sph/constants.hpp).
constexpr double eta2_over_h2 = viscous_regularisation;

PhysicsConfig<2> operator_physics(const ParticleSet& set, Operator op,
                                  const std::string& formulation, const Materials& materials) {
  PhysicsConfig<2> c;
  c.formulation = formulation;
  c.kernel = set.spec().kernel;
  c.h = set.h();
  c.dx = set.spec().dx;
  c.gravity = Vec2{};
  const double rho_heavy = materials.heavy_density;
  const double rho_light = rho_heavy * set.density_ratio();
  // The EOS is not used (the pressure is set directly); gamma = 1, c0 = 1.
  c.phases = {Phase{"heavy", Eos(rho_heavy, 1.0, 1.0, 0.0)},
              Phase{"light", Eos(rho_light, 1.0, 1.0, 0.0)}};
  if (op == Operator::Laplacian) {
    // The same dynamic viscosity in both phases: the harmonic-mean pair viscosity is mu.
    c.phases[0].kinematic_viscosity = materials.dynamic_viscosity / rho_heavy;
    c.phases[1].kinematic_viscosity = materials.dynamic_viscosity / rho_light;
  }
  return c;
}

// The sums here: the gradient (eqs. 6 / 10 form) and, for every operator,
// sum_j |c_ij| (|f_j -+ f_i| + |f_i| + |f_j|) with the terms c_ij (f_j -+ f_i) written as the
// solver forms them; the inputs f are rounded too, and a difference f_j - f_i of rounded
// values carries their rounding, not its own. Vector sizes are 1-norms (bounds on 2-norms).
template <class K, Operator Op>
void sum_terms(const ParticleSet& set, const OperatorWeights& weights, Estimate& e) {
  const Particles<2>& p = set.particles();
  const NeighbourList<2>& list = set.neighbours();
  const KernelEvaluator<K, 2> kernel(set.h());
  const double eta2 = eta2_over_h2 * set.h() * set.h();
  auto l1 = [](const Vec2& v) { return std::abs(v[0]) + std::abs(v[1]); };
  std::vector<double> volume_of(p.size());  // V_j = m_j/rho_j, for the Laplacian's magnitude
  for (std::size_t j = 0; j < p.size(); ++j) volume_of[j] = p.mass[j] / p.density[j];
  const std::vector<double>& sigma = set.number_density();
  auto neighbours_of = list.reader();
#pragma omp parallel for schedule(static, 256) firstprivate(neighbours_of)
  for (std::size_t i = 0; i < set.targets(); ++i) {
    const double rho_i = p.density[i];
    const Vec2 xi = p.position[i], ui = p.velocity[i];
    const double fi = p.pressure[i];  // f for the gradient (the solver is not called), p otherwise
    Vec2 gradient{};
    double magnitude = 0.0;
    const auto neighbours = neighbours_of(i);
    for (const std::uint32_t entry : neighbours) {
      const std::uint32_t j = NeighbourList<2>::index(entry);  // no periodic shifts
      const Vec2 d = xi - p.position[j];
      const double r2 = norm2(d);
      const double F = kernel.gradient_factor(std::sqrt(r2));  // grad_i W_ij = F d
      const double grad_l1 = std::abs(F) * l1(d);
      const OperatorPair pair{p.mass[i], rho_i,        sigma[i], std::abs(fi),
                              p.mass[j], p.density[j], sigma[j], std::abs(p.pressure[j])};
      // e.g. eq. 6: m_j / rho_i;  eq. 10: m_j / rho_j;  number density: 1/sigma_i
      const double volume = weights.volume(pair);
      if constexpr (Op == Operator::Divergence) {
        const Vec2 uj = p.velocity[j];
        magnitude += volume * grad_l1 * (l1(uj - ui) + l1(ui) + l1(uj));
      } else if constexpr (Op == Operator::Gradient) {
        const double fj = p.pressure[j];
        gradient += (volume * (fj - fi) * F) * d;
        magnitude += volume * grad_l1 * (std::abs(fj - fi) + std::abs(fi) + std::abs(fj));
      } else if constexpr (Op == Operator::Laplacian) {
        const Vec2 uj = p.velocity[j];
        const double c = 2.0 * volume_of[j] * std::abs(F) * r2 / (r2 + eta2);
        magnitude += c * (l1(ui - uj) + l1(ui) + l1(uj));
      } else {
        // e.g. eq. 8 times rho_i: rho_i m_j (p_i/rho_i^2 + p_j/rho_j^2);  eq. 11: (p_i + p_j)
        // m_j/rho_j
        magnitude += weights.pressure_magnitude(pair) * grad_l1;
      }
    }
    e.term_magnitude[i] = magnitude;
    e.neighbour_count[i] = neighbours.size();
    if constexpr (Op == Operator::Gradient) e.value[i] = gradient;
  }
}

template <class K>
void sum_terms(const ParticleSet& set, Operator op, const std::string& formulation, Estimate& e) {
  const OperatorWeights& weights = sph::formulation(formulation).operators;
  auto with_formulation_flag = [&]<Operator Op>() { sum_terms<K, Op>(set, weights, e); };
  switch (op) {
    case Operator::Divergence:
      return with_formulation_flag.template operator()<Operator::Divergence>();
    case Operator::Gradient:
      return with_formulation_flag.template operator()<Operator::Gradient>();
    case Operator::PressureGradient:
    case Operator::PressureGradientBackground:
      return with_formulation_flag.template operator()<Operator::PressureGradient>();
    case Operator::Laplacian:
      return with_formulation_flag.template operator()<Operator::Laplacian>();
  }
}

}  // namespace

Estimate evaluate(ParticleSet& set, Operator op, Field field, const std::string& formulation,
                  const Materials& materials) {
  const Manufactured m = manufactured(field);
  Particles<2>& p = set.particles();
  const std::size_t n = set.targets();
  const bool pressure =
      op == Operator::PressureGradient || op == Operator::PressureGradientBackground;
  const double background =
      op == Operator::PressureGradientBackground ? materials.background_pressure : 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& x = p.position[i];
    p.velocity[i] = pressure || op == Operator::Gradient
                        ? Vec2{}
                        : Vec2{{m.vector[0].value(x), m.vector[1].value(x)}};
    p.pressure[i] = pressure || op == Operator::Gradient ? m.scalar.value(x) + background : 0.0;
  }

  Estimate e;
  e.scalar = op == Operator::Divergence;
  e.value.assign(n, Vec2{});
  e.exact.resize(n);
  e.term_magnitude.resize(n);
  e.neighbour_count.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& x = p.position[i];
    switch (op) {
      case Operator::Divergence:
        e.exact[i] = Vec2{{m.vector[0].gradient(x)[0] + m.vector[1].gradient(x)[1], 0.0}};
        break;
      case Operator::Gradient:
      case Operator::PressureGradient:
      case Operator::PressureGradientBackground:
        e.exact[i] = m.scalar.gradient(x);
        break;
      case Operator::Laplacian:
        // Uniform mu: the viscous acceleration is (mu / rho_i) lap u, smooth across the interface.
        e.exact[i] = Vec2{{m.vector[0].laplacian(x), m.vector[1].laplacian(x)}};
        break;
    }
  }

  // A density by summation is the formulation's own: rho = m sigma (restored afterwards, the
  // set serves every formulation).
  const FormulationTraits traits = sph::formulation(formulation).traits;
  std::vector<double> assigned_density;
  if (traits.density_by_summation) {
    assigned_density = p.density;
    for (std::size_t i = 0; i < p.size(); ++i) p.density[i] = p.mass[i] * set.number_density()[i];
  }
  struct Restore {
    Particles<2>& p;
    std::vector<double>& density;
    ~Restore() {
      if (!density.empty()) p.density = density;
    }
  } restore{p, assigned_density};

  with_kernel(set.spec().kernel,
              [&](auto kernel) { sum_terms<decltype(kernel)>(set, op, formulation, e); });
  if (op == Operator::Gradient) return e;

  // The solver's own pair loop: gravity zero, artificial viscosity and XSPH off.
  const PhysicsConfig<2> config = operator_physics(set, op, formulation, materials);
  auto forces = make_pair_forces(config);
  Rates<2> rates;
  forces->evaluate({p, set.neighbours(), nullptr, set.number_density().data()}, rates,
                   op == Operator::Divergence ? RatePart::Continuity : RatePart::Momentum);
  if (op == Operator::Laplacian) {
    // The viscous channel alone: a Riemann P* carries a dissipation Z beta (U_L - U_R) even at
    // p = 0 (rezavand_riemann); the same loop without viscosity gives it (exactly 0 otherwise).
    PhysicsConfig<2> inviscid = config;
    for (auto& phase : inviscid.phases) phase.kinematic_viscosity = 0.0;
    Rates<2> pressure_only;
    make_pair_forces(inviscid)->evaluate(
        {p, set.neighbours(), nullptr, set.number_density().data()}, pressure_only,
        RatePart::Momentum);
    for (std::size_t i = 0; i < n; ++i) rates.acceleration[i] -= pressure_only.acceleration[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double rho_i = p.density[i];
    switch (op) {
      case Operator::Divergence:  // drho/dt = -rho_i div u (eqs. 6 and 10)
        e.value[i] = Vec2{{-rates.density_rate[i] / rho_i, 0.0}};
        break;
      case Operator::PressureGradient:
      case Operator::PressureGradientBackground:  // a = -grad p / rho (eqs. 8 and 11)
        e.value[i] = -rho_i * rates.acceleration[i];
        break;
      case Operator::Laplacian:  // a = (mu / rho_i) lap u
        e.value[i] = (rho_i / materials.dynamic_viscosity) * rates.acceleration[i];
        break;
      case Operator::Gradient:
        break;
    }
  }
  return e;
}

ErrorNorms error_norms(const ParticleSet& set, const Estimate& e, Region region) {
  ErrorNorms out;
  double sum2 = 0.0, rounding2 = 0.0, exact2 = 0.0;
  for (std::size_t i = 0; i < set.targets(); ++i) {
    if (set.region(i) != region) continue;
    const double err = norm(e.value[i] - e.exact[i]);
    ++out.count;
    sum2 += err * err;
    exact2 += norm2(e.exact[i]);
    out.max = std::max(out.max, err);
    rounding2 += std::pow(e.rounding_bound(i), 2);
  }
  if (out.count) {
    out.l2 = std::sqrt(sum2 / out.count);
    out.rounding = std::sqrt(rounding2 / out.count);
    out.exact_l2 = std::sqrt(exact2 / out.count);
  }
  return out;
}

double formulation_disagreement(ParticleSet& set, Field field, Operator op,
                                const Materials& materials, bool bulk_only) {
  const Estimate m = evaluate(set, op, field, std::string("monaghan"), materials);
  const Estimate c = evaluate(set, op, field, std::string("colagrossi_landrini"), materials);
  double worst = 0.0;
  for (std::size_t i = 0; i < set.targets(); ++i) {
    if (bulk_only && set.region(i) != Region::Bulk) continue;
    const double bound = m.rounding_bound(i) + c.rounding_bound(i);
    const double difference = norm(m.value[i] - c.value[i]);
    if (difference > 0.0) worst = std::max(worst, bound > 0.0 ? difference / bound : INFINITY);
  }
  return worst;
}

ErrorNorms shear_layer_norms(ParticleSet& set, double density_ratio, const Materials& materials,
                             Region region) {
  set.assign_phases(Interface::Straight, density_ratio, materials);
  Particles<2>& p = set.particles();
  const double tau = 1.0;
  const double mu_heavy = materials.dynamic_viscosity, mu_light = mu_heavy * density_ratio;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double y = p.position[i][1];
    p.velocity[i] = Vec2{{tau * y / (p.phase[i] == 1 ? mu_light : mu_heavy), 0.0}};
    p.pressure[i] = 0.0;
  }
  PhysicsConfig<2> config =
      operator_physics(set, Operator::Laplacian, std::string("colagrossi_landrini"), materials);
  const double nu = mu_heavy / materials.heavy_density;  // the same in both phases
  config.phases[0].kinematic_viscosity = config.phases[1].kinematic_viscosity = nu;
  Rates<2> rates;
  make_pair_forces(config)->evaluate({p, set.neighbours(), nullptr, set.number_density().data()},
                                     rates, RatePart::Momentum);
  ErrorNorms out;
  double sum2 = 0.0;
  for (std::size_t i = 0; i < set.targets(); ++i) {
    if (set.region(i) != region) continue;
    const double e = p.density[i] * norm(rates.acceleration[i]) * set.h() / tau;
    ++out.count;
    sum2 += e * e;
    out.max = std::max(out.max, e);
  }
  if (out.count) out.l2 = std::sqrt(sum2 / out.count);
  return out;
}

// ---------------------------------------------------------------- sweep

std::vector<ErrorRow> sweep(const SweepSpec& spec, const Materials& materials) {
  std::vector<ErrorRow> rows;
  if (spec.dx_levels.empty()) return rows;
  const double dx0 = spec.dx_levels.front();
  std::vector<std::string> paths;
  if (spec.fixed) paths.push_back("fixed");
  if (spec.growing) paths.push_back("growing");
  for (const auto& path : paths)
    for (double perturbation : spec.perturbations)
      for (std::size_t level = 0; level < spec.dx_levels.size(); ++level) {
        const double dx = spec.dx_levels[level];
        // h = h0 (dx / dx0)^growth_exponent on the growing path: h/dx = h0/dx0 (dx0/dx)^(1 -
        // exponent)
        const double h_over_dx =
            path == "fixed" ? spec.h_over_dx
                            : spec.h_over_dx * std::pow(dx0 / dx, 1.0 - spec.growth_exponent);
        ParticleSet set(
            {.dx = dx, .h_over_dx = h_over_dx, .perturbation = perturbation, .seed = spec.seed});
        for (Interface interface : spec.interfaces)
          for (double ratio : spec.density_ratios) {
            set.assign_phases(interface, ratio, materials);
            for (Field field : spec.fields)
              for (Operator op : all_operators)
                for (const std::string& formulation : spec.formulations) {
                  const Estimate e = evaluate(set, op, field, formulation, materials);
                  for (Region region : {Region::Bulk, Region::Interface}) {
                    ErrorRow row;
                    row.refinement = path;
                    row.level = static_cast<int>(level);
                    row.dx = set.spec().dx;
                    row.h = set.h();
                    row.perturbation = perturbation;
                    row.interface = interface;
                    row.density_ratio = ratio;
                    row.field = field;
                    row.op = op;
                    row.formulation = formulation;
                    row.region = region;
                    row.norms = error_norms(set, e, region);
                    rows.push_back(row);
                  }
                }
          }
      }
  return rows;
}

// ---------------------------------------------------------------- orders

OrderFit fit_order(const std::vector<double>& h, const std::vector<double>& error,
                   const std::vector<double>& rounding) {
  OrderFit fit;
  std::vector<double> x, y;
  for (std::size_t k = 0; k < h.size(); ++k)
    if (error[k] > rounding[k] && error[k] > 0.0) {
      x.push_back(std::log(h[k]));
      y.push_back(std::log(error[k]));
    }
  fit.points = static_cast<int>(x.size());
  fit.exact = x.empty();
  if (x.size() < 3) {
    fit.order = fit.standard_error = std::numeric_limits<double>::quiet_NaN();
    return fit;
  }
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  fit.order = c1;
  fit.standard_error = std::sqrt(cov11);  // from the scatter about the line (GSL)
  return fit;
}

namespace {

double integrate(double (*f)(double, void*), void* params, double upper) {
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
  gsl_function F{f, params};
  double result = 0.0, abserr = 0.0;
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  gsl_integration_qags(&F, 0.0, upper, 1e-13, 1e-11, 1000, w, &result, &abserr);
  gsl_set_error_handler(old);
  gsl_integration_workspace_free(w);
  return result;
}

// eta2: the viscous term's regularisation eta^2 / h^2 (0 for a term without one).
template <class K>
double continuum_relative_error_for(Operator op, double s, double eta2 = eta2_over_h2) {
  // Units of h: W(q) = a_2 shape(q), (dW/dq)/q = a_2 shape'(q)/q, q = r/h, s = kappa h.
  struct Params {
    double s, eta2;
  } params{s, eta2};
  if (op == Operator::Laplacian) {
    // Morris operator on exp(i kappa.x), divided by its exact value -kappa^2:
    //   lambda = -(2 / s^2) 2 pi int F(q) q^2/(q^2 + eta^2) (1 - J0(s q)) q dq,
    // and for s -> 0 ((1 - J0(sq)) / s^2 -> q^2/4):  lambda = -pi int F q^2/(q^2 + eta^2) q^3 dq.
    auto f = [](double q, void* v) {
      const double sq = static_cast<Params*>(v)->s;
      const double F = K::template normalisation<2>() * K::shape_derivative_over_q(q);
      const double eta2 = static_cast<Params*>(v)->eta2;
      const double regularised = q > 0.0 ? q * q / (q * q + eta2) : (eta2 > 0.0 ? 0.0 : 1.0);
      if (sq < 1e-4) return F * regularised * q * q * q;
      return F * regularised * (1.0 - gsl_sf_bessel_J0(sq * q)) * q;
    };
    const double integral = integrate(f, &params, K::support_factor);
    const double lambda = s < 1e-4 ? -std::numbers::pi * integral
                                   : -2.0 * 2.0 * std::numbers::pi * integral / (s * s);
    return lambda - 1.0;
  }
  // First-derivative operators smooth a Fourier mode by W^(kappa h) = 2 pi int W(q) J0(s q) q dq.
  auto f = [](double q, void* v) {
    const double sq = static_cast<Params*>(v)->s;
    return K::template normalisation<2>() * K::shape(q) * gsl_sf_bessel_J0(sq * q) * q;
  };
  return 2.0 * std::numbers::pi * integrate(f, &params, K::support_factor) - 1.0;
}

template <class K>
double lattice_relative_error_for(Operator op, double h_over_dx, double eta2_h2 = eta2_over_h2) {
  // Unit spacing, target at the origin, every lattice point within the support.
  const KernelEvaluator<K, 2> kernel(h_over_dx);
  const int n = static_cast<int>(std::ceil(kernel.support())) + 1;
  const double eta2 = eta2_h2 * h_over_dx * h_over_dx;
  double first = 0.0, second = 0.0;
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      const double r2 = double(i) * i + double(j) * j;
      if (r2 >= kernel.support2()) continue;
      const double F = kernel.gradient_factor(std::sqrt(r2));
      first -= F * i * i;  // (grad f)_x for f = x: sum (x_j - x_i) (grad_i W)_x V_j
      // Morris Laplacian of f = x^2 (exact: 2); the target itself adds 0 (i = 0), also at eta = 0
      if (r2 > 0.0) second -= 2.0 * F * r2 / (r2 + eta2) * i * i;
    }
  if (op == Operator::Laplacian)
    return second / 2.0 - 1.0 - continuum_relative_error_for<K>(op, 0.0, eta2_h2);
  return first - 1.0;
}

// dx^2 sum_j W_ij on the unit lattice: the number density sigma dx^2 of a regular set.
template <class K>
double lattice_number_density(double h_over_dx) {
  const KernelEvaluator<K, 2> kernel(h_over_dx);
  const int n = static_cast<int>(std::ceil(kernel.support())) + 1;
  double sum = 0.0;
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      const double r2 = double(i) * i + double(j) * j;
      if (r2 < kernel.support2()) sum += kernel.value(std::sqrt(r2));
    }
  return sum;
}

// Hu & Adams' inter-particle-averaged viscosity on the regular lattice (terms/viscosity.hpp):
// the Morris sum without eta, with V = 1/sigma = dx^2/S in place of dx^2, S = sigma dx^2.
// e_i = (rho_i/mu) a_i = (rho_i/m_i) (2/sigma^2) sum_j F u_ij: rho_i/m_i = sigma for a density
// by summation (hu_adams: the Morris sum over S), 1/dx^2 otherwise (grenier: over S^2).
template <class K>
double inter_particle_laplacian_error_for(double kappa_h, double h_over_dx, int power) {
  const double morris = lattice_relative_error_for<K>(Operator::Laplacian, h_over_dx, 0.0) +
                        continuum_relative_error_for<K>(Operator::Laplacian, kappa_h, 0.0);
  return (1.0 + morris) / std::pow(lattice_number_density<K>(h_over_dx), power) - 1.0;
}

}  // namespace

double continuum_relative_error(Operator op, KernelKind kernel, double kappa_h) {
  return with_kernel(
      kernel, [&](auto k) { return continuum_relative_error_for<decltype(k)>(op, kappa_h); });
}

double lattice_relative_error(Operator op, KernelKind kernel, double h_over_dx) {
  return with_kernel(
      kernel, [&](auto k) { return lattice_relative_error_for<decltype(k)>(op, h_over_dx); });
}

double model_relative_error(Operator op, KernelKind kernel, double kappa_h, double h_over_dx) {
  return lattice_relative_error(op, kernel, h_over_dx) +
         continuum_relative_error(op, kernel, kappa_h);
}

double inter_particle_laplacian_error(KernelKind kernel, double kappa_h, double h_over_dx,
                                      int power) {
  return with_kernel(kernel, [&](auto k) {
    return inter_particle_laplacian_error_for<decltype(k)>(kappa_h, h_over_dx, power);
  });
}

double predicted_order(Operator op, KernelKind kernel, double kappa, const std::vector<double>& h,
                       const std::vector<double>& h_over_dx) {
  std::vector<double> e, zero(h.size(), 0.0);
  for (std::size_t k = 0; k < h.size(); ++k)
    e.push_back(std::abs(model_relative_error(op, kernel, kappa * h[k], h_over_dx[k])));
  return fit_order(h, e, zero).order;
}

namespace {

// What the analysis predicts for the observed order in h (nan: no single number).
double predicted_for(const std::string& path, double perturbation, Region region,
                     const std::string& formulation, double ratio, Field field, Operator op,
                     KernelKind kernel, const std::vector<double>& h,
                     const std::vector<double>& h_over_dx) {
  constexpr double none = std::numeric_limits<double>::quiet_NaN();
  const bool pressure =
      op == Operator::PressureGradient || op == Operator::PressureGradientBackground;
  // Monaghan across the jump. Eq. 6 = eq. 10 + (1/r - 1) S_i at a light particle (r - 1 at a
  // heavy one), S_i = sum over the other phase of V (f_j - f_i) grad W = O(|grad f|): order 0.
  // Eq. 8 = eq. 11 + ((1 - r)^2 / r) p_i sum_other V grad W - (1 - r) sum_other V (p_j - p_i)
  // grad W (light i; heavy i alike): a p/h term (order -1) plus an O(|grad p|) one (order 0).
  // The p/h term dominates by construction for the constant field and with the background
  // pressure (p_b / (h |grad p|) > 20 at h = 0.07); for the other fields p and h |grad p| are
  // within an order of magnitude over the sweep, the terms mix, and only the limit h -> 0
  // has order -1: no single number.
  const bool jump = region == Region::Interface && formulation == std::string("monaghan") &&
                    ratio != 1.0 && op != Operator::Laplacian;
  // On disordered sets eq. 11's own zeroth-moment error (orders -1 / +1, below) competes
  // with the p/h jump term, so the -1 is claimed on the regular lattice only.
  if (jump) {
    const bool p_dominates = op == Operator::PressureGradientBackground || field == Field::Constant;
    if (pressure) return p_dominates && perturbation == 0.0 ? -1.0 : none;
    return field == Field::Constant ? none : 0.0;
  }
  const bool interface = region == Region::Interface;
  // Rezavand et al.: across the jump the Riemann states weight each side by the other side's
  // impedance Z = rho c, P* = (Z_i p_j + Z_j p_i)/(Z_i + Z_j) in place of (p_i + p_j)/2 and U*
  // alike. The difference, (Z_i - Z_j)/(Z_i + Z_j) (p_j - p_i) = O(h |grad p|), times
  // sum_other V |grad W| = O(1/h): an O(|grad f|) error, order 0, where the impedances differ
  // (ratio != 1: c0 = 1 in both phases here); constant fields stay exact.
  // (The plain gradient is the eq.-10 sum of every formulation, not the solver's: unaffected.)
  if (interface && formulation == "rezavand_riemann" && ratio != 1.0 &&
      (op == Operator::Divergence || pressure))
    return field == Field::Constant ? none : 0.0;
  // Grenier et al.'s interface term, eps sum_other (|p_i| V_i^2 + |p_j| V_j^2) grad W / m_i
  // ~ eps |p| / h at every ratio: order -1 where |p| dominates its consistent error (background
  // pressure, constant field; regular lattice as for Monaghan), no single number otherwise.
  if (interface && formulation == "grenier" && pressure) {
    const bool p_dominates = op == Operator::PressureGradientBackground || field == Field::Constant;
    return p_dominates && perturbation == 0.0 ? -1.0 : none;
  }
  // The inter-particle-averaged viscosity (no eta, volumes 1/sigma): its own lattice model.
  const int sigma_power = formulation == "hu_adams" ? 1 : formulation == "grenier" ? 2 : 0;
  if (perturbation == 0.0 && op == Operator::Laplacian && sigma_power > 0) {
    if (field == Field::Constant || field == Field::Linear) return none;
    const double kappa =
        field == Field::Trigonometric ? std::sqrt(2.0) * trigonometric_wavenumber() : 0.0;
    std::vector<double> e, zero(h.size(), 0.0);
    for (std::size_t k = 0; k < h.size(); ++k)
      e.push_back(std::abs(
          inter_particle_laplacian_error(kernel, kappa * h[k], h_over_dx[k], sigma_power)));
    return fit_order(h, e, zero).order;
  }
  if (perturbation == 0.0) {
    // Regular lattice: odd moments vanish, so constant fields (every operator) and linear
    // fields (Laplacian) are exact; otherwise lattice moment error + smoothing error.
    if (field == Field::Constant || (field == Field::Linear && op == Operator::Laplacian))
      return none;
    const double kappa =
        field == Field::Trigonometric ? std::sqrt(2.0) * trigonometric_wavenumber() : 0.0;
    return predicted_order(op, kernel, kappa, h, h_over_dx);
  }
  // Disordered particles, random-walk estimate over N ~ (h/dx)^2 neighbours: the zeroth
  // moment sum grad W V errs by ~ a (dx/h)^2 / h (pressure: any p != 0), the first moment
  // of the Laplacian by the same (any grad u != 0), the first moment of the difference
  // forms by ~ a (dx/h)^2. Fixed dx/h: orders -1, -1, 0; dx/h ~ h: 1, 1, 2.
  const bool fixed = path == "fixed";
  if (pressure) return fixed ? -1.0 : 1.0;
  if (field == Field::Constant) return none;  // exact: every difference vanishes
  if (op == Operator::Laplacian) return fixed ? -1.0 : 1.0;
  return fixed ? 0.0 : 2.0;
}

}  // namespace

std::vector<OrderRow> orders(const std::vector<ErrorRow>& rows, KernelKind kernel) {
  using Key = std::tuple<std::string, double, int, double, int, int, std::string, int>;
  std::map<Key, std::vector<const ErrorRow*>> groups;
  std::vector<Key> order_of_keys;
  for (const auto& r : rows) {
    Key key{r.refinement,
            r.perturbation,
            static_cast<int>(r.interface),
            r.density_ratio,
            static_cast<int>(r.field),
            static_cast<int>(r.op),
            r.formulation,
            static_cast<int>(r.region)};
    auto [it, inserted] = groups.try_emplace(key);
    if (inserted) order_of_keys.push_back(key);
    it->second.push_back(&r);
  }
  std::vector<OrderRow> out;
  for (const auto& key : order_of_keys) {
    const auto& g = groups[key];
    if (g.size() < 3) continue;
    std::vector<double> h, h_over_dx, l2, mx, rounding;
    for (const ErrorRow* r : g) {
      h.push_back(r->h);
      h_over_dx.push_back(r->h / r->dx);
      l2.push_back(r->norms.l2);
      mx.push_back(r->norms.max);
      rounding.push_back(r->norms.rounding);
    }
    const ErrorRow& first = *g.front();
    OrderRow o;
    o.refinement = first.refinement;
    o.perturbation = first.perturbation;
    o.interface = first.interface;
    o.density_ratio = first.density_ratio;
    o.field = first.field;
    o.op = first.op;
    o.formulation = first.formulation;
    o.region = first.region;
    o.l2 = fit_order(h, l2, rounding);
    o.max = fit_order(h, mx, rounding);
    o.predicted = predicted_for(o.refinement, o.perturbation, o.region, o.formulation,
                                o.density_ratio, o.field, o.op, kernel, h, h_over_dx);
    out.push_back(o);
  }
  return out;
}

// ---------------------------------------------------------------- tables

std::string csv(const std::vector<ErrorRow>& rows) {
  std::string s =
      "refinement,level,dx,h,h_over_dx,perturbation,interface,density_ratio,field,operator,"
      "formulation,region,count,l2,max,rounding,exact_l2\n";
  for (const auto& r : rows)
    s += fmt::format(
        "{},{},{:.10g},{:.10g},{:.6g},{},{},{},{},{},{},{},{},{:.6e},{:.6e},{:.3e},{:.6e}\n",
        r.refinement, r.level, r.dx, r.h, r.h / r.dx, r.perturbation, name(r.interface),
        r.density_ratio, name(r.field), name(r.op), r.formulation, name(r.region), r.norms.count,
        r.norms.l2, r.norms.max, r.norms.rounding, r.norms.exact_l2);
  return s;
}

std::string orders_csv(const std::vector<OrderRow>& rows) {
  std::string s =
      "refinement,perturbation,interface,density_ratio,field,operator,formulation,region,"
      "order_l2,stderr_l2,points_l2,order_max,stderr_max,exact,predicted\n";
  for (const auto& o : rows)
    s += fmt::format("{},{},{},{},{},{},{},{},{:.6g},{:.4g},{},{:.6g},{:.4g},{},{:.6g}\n",
                     o.refinement, o.perturbation, name(o.interface), o.density_ratio,
                     name(o.field), name(o.op), o.formulation, name(o.region), o.l2.order,
                     o.l2.standard_error, o.l2.points, o.max.order, o.max.standard_error,
                     o.l2.exact ? 1 : 0, o.predicted);
  return s;
}

}  // namespace sph::verification::operators
