// The time integrators of integrators/integrator.hpp. A summed density
// (Stepping::integrate_density false) is left to the evaluations that set it.

#include <fmt/format.h>

#include <stdexcept>

#include "sph/integrators/integrator.hpp"

namespace sph {
namespace {

template <int D>
Vec<D> transport(const Stepping<D>& s, std::size_t i) {
  return s.xsph ? s.particles.velocity[i] + s.rates.xsph_velocity[i] : s.particles.velocity[i];
}

// rho: half kick with R(x_n, v_n); x: half drift; v: kick with a(x_{n+1/2}, rho_{n+1/2});
// x: half drift; rho: half kick with R(x_{n+1}, v_{n+1}). Velocity-dependent forces
// see v_n + dt/2 a_{n-1/2}. Stormer-Verlet for (rho, v): stable for acoustic modes.
template <int D>
class Verlet final : public Integrator<D> {
 public:
  bool needs_rates_at_start() const override { return false; }
  void step(Stepping<D>& s, double dt) override {
    Particles<D>& p = s.particles;
    const Rates<D>& r = s.rates;
    const std::size_t n = p.fluid_count;
    v0_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      v0_[i] = p.velocity[i];
      if (s.integrate_density) p.density[i] += (0.5 * dt) * r.density_rate[i];
      p.position[i] += (0.5 * dt) * transport(s, i);
      if (s.velocity_dependent) p.velocity[i] += (0.5 * dt) * r.acceleration[i];
    }
    s.evaluate(RatePart::Momentum);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      p.velocity[i] = v0_[i] + dt * r.acceleration[i];
      p.position[i] += (0.5 * dt) * transport(s, i);
    }
    s.evaluate(RatePart::Continuity);
    if (!s.integrate_density) return;  // the continuity pass summed it at x_{n+1}
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) p.density[i] += (0.5 * dt) * r.density_rate[i];
  }

  std::size_t bytes() const override { return bytes_of(v0_); }

 private:
  std::vector<Vec<D>> v0_;
};

// Explicit midpoint: y_{n+1} = y_n + dt f(y_n + dt/2 f(y_n)).
template <int D>
class PredictorCorrector final : public Integrator<D> {
 public:
  bool needs_rates_at_start() const override { return true; }
  void step(Stepping<D>& s, double dt) override {
    Particles<D>& p = s.particles;
    const Rates<D>& r = s.rates;
    const std::size_t n = p.fluid_count;
    x0_.resize(n);
    v0_.resize(n);
    rho0_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      x0_[i] = p.position[i];
      v0_[i] = p.velocity[i];
      rho0_[i] = p.density[i];
      p.position[i] += (0.5 * dt) * transport(s, i);
      p.velocity[i] += (0.5 * dt) * r.acceleration[i];
      if (s.integrate_density) p.density[i] += (0.5 * dt) * r.density_rate[i];
    }
    s.evaluate(RatePart::All);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Vec<D> u_half = transport(s, i);
      p.position[i] = x0_[i] + dt * u_half;
      p.velocity[i] = v0_[i] + dt * r.acceleration[i];
      if (s.integrate_density) p.density[i] = rho0_[i] + dt * r.density_rate[i];
    }
  }

  std::size_t bytes() const override { return bytes_of(x0_, v0_, rho0_); }

 private:
  std::vector<Vec<D>> x0_, v0_;
  std::vector<double> rho0_;
};

// Classical fourth-order Runge-Kutta.
template <int D>
class Rk4 final : public Integrator<D> {
 public:
  bool needs_rates_at_start() const override { return true; }
  void step(Stepping<D>& s, double dt) override {
    Particles<D>& p = s.particles;
    const Rates<D>& r = s.rates;
    const std::size_t n = p.fluid_count;
    x0_.resize(n);
    v0_.resize(n);
    rho0_.resize(n);
    dx_acc_.resize(n);
    dv_acc_.resize(n);
    drho_acc_.resize(n);
    const double stage_dt[3] = {0.5 * dt, 0.5 * dt, dt};
    const double weight[4] = {1.0, 2.0, 2.0, 1.0};
    for (int stage = 0; stage < 4; ++stage) {
      if (stage > 0) s.evaluate(RatePart::All);
      const double wdt = weight[stage] * dt / 6.0;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        const Vec<D> u = transport(s, i);
        if (stage == 0) {
          x0_[i] = p.position[i];
          v0_[i] = p.velocity[i];
          rho0_[i] = p.density[i];
          dx_acc_[i] = Vec<D>{};
          dv_acc_[i] = Vec<D>{};
          drho_acc_[i] = 0.0;
        }
        dx_acc_[i] += wdt * u;
        dv_acc_[i] += wdt * r.acceleration[i];
        drho_acc_[i] += wdt * r.density_rate[i];
        if (stage < 3) {
          p.position[i] = x0_[i] + stage_dt[stage] * u;
          p.velocity[i] = v0_[i] + stage_dt[stage] * r.acceleration[i];
          if (s.integrate_density) p.density[i] = rho0_[i] + stage_dt[stage] * r.density_rate[i];
        } else {
          p.position[i] = x0_[i] + dx_acc_[i];
          p.velocity[i] = v0_[i] + dv_acc_[i];
          if (s.integrate_density) p.density[i] = rho0_[i] + drho_acc_[i];
        }
      }
    }
  }

  std::size_t bytes() const override {
    return bytes_of(x0_, v0_, dx_acc_, dv_acc_) + bytes_of(rho0_, drho_acc_);
  }

 private:
  std::vector<Vec<D>> x0_, v0_, dx_acc_, dv_acc_;
  std::vector<double> rho0_, drho_acc_;
};

// The two-step Verlet of SPHysics and DualSPHysics (Gomez-Gesteira et al. 2012, J. Hydraul.
// Res. 50, 273; Crespo et al. 2015, Comput. Phys. Commun. 187, 204), every rate from one
// fused evaluation at y_n:
//   v_{n+1} = v_{n-1} + (dt_{n-1} + dt_n) a_n,   rho_{n+1} = rho_{n-1} + (dt_{n-1} + dt_n) D_n,
//   x_{n+1} = x_n + dt_n u_n + dt_n^2/2 a_n      (u the transport velocity),
// and every 40th step (and the first, and after the solver changed the state between steps)
// the Euler step v_{n+1} = v_n + dt a_n, rho_{n+1} = rho_n + dt D_n, which couples the two
// interleaved sequences the centred difference leaves apart. 40 is the peers' default. The
// papers write 2 dt_n for dt_{n-1} + dt_n; the sum is the centred difference where dt varies.
// Second order between Euler steps, first order overall through them (a 1/40 share).
template <int D>
class VerletLeapfrog final : public Integrator<D> {
 public:
  static constexpr std::uint64_t euler_interval = 40;

  bool needs_rates_at_start() const override { return true; }
  void step(Stepping<D>& s, double dt) override {
    Particles<D>& p = s.particles;
    const Rates<D>& r = s.rates;
    const std::size_t n = p.fluid_count;
    const bool euler = !primed_ || v_previous_.size() != n || steps_ % euler_interval == 0;
    v_previous_.resize(n);
    rho_previous_.resize(n);
    const double span = euler ? dt : previous_dt_ + dt;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Vec<D> v = p.velocity[i];
      const Vec<D>& a = r.acceleration[i];
      p.position[i] += dt * transport(s, i) + (0.5 * dt * dt) * a;
      p.velocity[i] = (euler ? v : v_previous_[i]) + span * a;
      v_previous_[i] = v;
      if (s.integrate_density) {
        const double rho = p.density[i];
        p.density[i] = (euler ? rho : rho_previous_[i]) + span * r.density_rate[i];
        rho_previous_[i] = rho;
      }
    }
    previous_dt_ = dt;
    primed_ = true;
    ++steps_;
  }

  std::size_t bytes() const override {
    return bytes_of(v_previous_) + bytes_of(rho_previous_);
  }

  void reorder(const std::uint32_t* permutation, std::size_t n,
               std::vector<Vec<D>>& scratch) override {
    if (v_previous_.size() != n) return restart();
    apply_permutation(permutation, n, v_previous_, scratch);
    apply_permutation(permutation, n, rho_previous_, scratch);
  }
  void restart() override {
    primed_ = false;
  }
  void write_state(StateWriter& out) const override {
    out.value<std::uint8_t>(primed_);
    out.value(steps_);
    out.value(previous_dt_);
    out.values(v_previous_);
    out.values(rho_previous_);
  }
  void read_state(StateReader& in, std::size_t fluid_count) override {
    primed_ = in.value<std::uint8_t>() != 0;
    steps_ = in.value<std::uint64_t>();
    previous_dt_ = in.value<double>();
    in.values(v_previous_);
    in.values(rho_previous_);
    if (primed_ && (v_previous_.size() != fluid_count || rho_previous_.size() != fluid_count))
      StateReader::fail("the two-step Verlet's previous state: another particle count");
  }

 private:
  std::vector<Vec<D>> v_previous_;
  std::vector<double> rho_previous_;
  double previous_dt_ = 0.0;
  std::uint64_t steps_ = 0;  // steps taken by this scheme: every euler_interval-th is Euler
  bool primed_ = false;      // y_{n-1} holds the previous step's state
};

template <class T>
std::unique_ptr<Integrator<2>> make() {
  return std::make_unique<T>();
}

}  // namespace

const std::vector<IntegratorInfo>& integrators() {
  static const std::vector<IntegratorInfo> all = {
      {"verlet",
       "symplectic Stormer-Verlet in (rho, v) around a drift-kick-drift of the positions; second "
       "order",
       1, "Verlet 1967; as used for SPH by Monaghan 2005, Rep. Prog. Phys. 68, 1703",
       &make<Verlet<2>>},
      {"predictor_corrector", "explicit midpoint rule; second order", 2,
       "Hairer, Norsett & Wanner, Solving ODEs I", &make<PredictorCorrector<2>>},
      {"rk4", "classical fourth-order Runge-Kutta", 4, "Hairer, Norsett & Wanner, Solving ODEs I",
       &make<Rk4<2>>},
      {"verlet_leapfrog",
       "two-step Verlet v_{n+1} = v_{n-1} + (dt_{n-1} + dt_n) a_n (rho likewise), an Euler step "
       "every 40 steps, all rates from one fused pass, as SPHysics and DualSPHysics; first order "
       "through the Euler steps; with density diffusion, keep cfl at most 0.2",
       1,
       "Gomez-Gesteira et al. 2012, J. Hydraul. Res. 50, 273; Crespo et al. 2015, Comput. Phys. "
       "Commun. 187, 204",
       &make<VerletLeapfrog<2>>},
  };
  return all;
}

std::vector<std::string> integrator_names() {
  std::vector<std::string> names;
  for (const auto& i : integrators()) names.emplace_back(i.name);
  return names;
}

const IntegratorInfo& integrator(std::string_view name) {
  for (const auto& i : integrators())
    if (i.name == name) return i;
  throw std::invalid_argument(fmt::format("integrator: unknown '{}' (expected one of {})", name,
                                          fmt::join(integrator_names(), ", ")));
}

}  // namespace sph
