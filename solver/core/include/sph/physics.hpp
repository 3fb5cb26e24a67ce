#pragma once
// What a case asks the solver to compute: formulation, kernel, phases and the
// terms that are switched on. A term that is off costs nothing: the pair loop
// is instantiated per combination of enabled terms (see rates.hpp).

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "sph/eos.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbour_storage.hpp"
#include "sph/vec.hpp"

namespace sph {

struct Phase {
  std::string name;                  // e.g. "heavy", "light": used in column names
  Eos eos;
  double kinematic_viscosity = 0.0;  // nu; laminar viscosity is on if any phase has nu > 0
  double dynamic_viscosity() const { return eos.rho0() * kinematic_viscosity; }
};

enum class DensityReinit { None, Shepard, Mls };
// The density gradients in the diffusion's psi_ij (terms/density_diffusion.hpp): antuono,
// each particle's renormalised gradient (a pre-pass); fourtakas, the phase's hydrostatic
// gradient rho0 g / c0^2; molteni_colagrossi, none.
enum class DensityDiffusionModel { Antuono, Fourtakas, MolteniColagrossi };
enum class SurfaceTensionModel { Csf, Cohesion };  // see surface_tension.hpp
// laplacian: the pair viscosities' div(mu grad u); full: plus the rest of
// div(mu (grad u + grad u^T)) where mu varies (viscous_stress.hpp).
enum class ViscousStressForm { Laplacian, Full };

// Bounds of the stability monitor: crossing any ends the run as `unstable`.
// Each is judged against the particle's own phase: its Mach number |u|/c0 with
// its phase's reference sound speed, its density against its phase's rho0.
struct MonitorBounds {
  double max_speed = std::numeric_limits<double>::infinity();  // absolute cap on |u|
  double max_mach = std::numeric_limits<double>::infinity();   // |u| / c0 of the particle's phase
  // A particle that ends a step beyond a wall is reflected back if it is less
  // than this (in units of dx) beyond it; farther is a failure of the wall.
  double max_wall_penetration = 0.5;
  double max_density_deviation = std::numeric_limits<double>::infinity();  // |rho/rho0 - 1|
};

template <int D>
struct PhysicsConfig {
  std::string formulation = "colagrossi_landrini";  // a registered name (formulations/formulation.hpp)
  KernelKind kernel = KernelKind::WendlandC2;
  double h = 0.0;       // smoothing length
  double dx = 0.0;      // initial particle spacing (for reports)
  Vec<D> gravity{};
  std::vector<Phase> phases;

  double artificial_viscosity_alpha = 0.0;  // Monaghan (1992) Pi_ij
  double artificial_viscosity_beta = 0.0;
  double xsph_epsilon = 0.0;                // the seed paper's XSPH; 0 = off
  double density_diffusion = 0.0;   // delta of delta-SPH (terms/density_diffusion.hpp); 0 = off
  DensityDiffusionModel density_diffusion_model = DensityDiffusionModel::Antuono;
  double interface_epsilon = 0.05;  // Grenier et al. interface repulsion (formulation grenier)

  DensityReinit density_reinit = DensityReinit::None;
  int density_reinit_interval = 0;          // steps; 0 = never

  std::string integrator = "verlet";         // a registered name (integrators/integrator.hpp)
  double cfl = 0.25;                        // acoustic Courant number
  double force_dt_factor = 0.25;            // dt <= f sqrt(h / |a|_max)       (Monaghan 1992)
  double viscous_dt_factor = 0.125;         // dt <= f h^2 / nu_max            (Morris et al. 1997)
  ViscousStressForm viscous_stress = ViscousStressForm::Laplacian;

  double surface_tension = 0.0;              // sigma, force per unit length (2D); 0 = off
  SurfaceTensionModel surface_tension_model = SurfaceTensionModel::Csf;
  double cohesion_smoothing_factor = 2.0;   // H / h of the cohesion model (Nugent & Posch 2000)
  double capillary_dt_factor = 0.25;        // dt <= f sqrt(rho_min h^3 / (2 pi sigma))  (Brackbill 1992)

  MonitorBounds monitor;
  // Until this solver time every fluid velocity is damped by exp(-dt / tau) after each step,
  // tau = start_damping_time / 20: the start's transients decay while the flow hardly moves
  // (a start from rest towards the discrete balance). 0 = off.
  double start_damping_time = 0.0;
  double neighbour_skin = 0.2;              // list radius = support + skin * h
  NeighbourStorage neighbour_storage = NeighbourStorage::indices;  // bitwise the same results

  bool artificial_viscosity() const {
    return artificial_viscosity_alpha != 0.0 || artificial_viscosity_beta != 0.0;
  }
  bool laminar_viscosity() const {
    for (const auto& p : phases)
      if (p.kinematic_viscosity > 0.0) return true;
    return false;
  }
  bool full_viscous_stress() const {
    return laminar_viscosity() && viscous_stress == ViscousStressForm::Full;
  }
  bool xsph() const { return xsph_epsilon != 0.0; }
  bool density_diffusion_on() const { return density_diffusion != 0.0; }
  double support() const { return support_factor(kernel) * h; }
  bool surface_tension_on() const { return surface_tension > 0.0; }
  bool cohesion() const {
    return surface_tension_on() && surface_tension_model == SurfaceTensionModel::Cohesion;
  }
  // The farthest any term reaches: the kernel support, or the cohesion's longer one.
  double interaction_support() const {
    return cohesion() ? cohesion_smoothing_factor * support() : support();
  }
  double max_kinematic_viscosity() const {
    double nu = 0.0;
    for (const auto& p : phases) nu = std::max(nu, p.kinematic_viscosity);
    return nu;
  }
};

}  // namespace sph
