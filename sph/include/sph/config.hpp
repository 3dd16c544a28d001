#pragma once
#include <string>

namespace sph {

// Physics constants of the weakly compressible model (spec section 1). The
// defaults are the paper's values; every one is a scene parameter.
struct Physics {
  double rho0 = 1000.0;       // reference density, kg/m^3
  double c0 = 25.0;           // artificial speed of sound, m/s (~10x the largest flow speed)
  double gamma = 7.0;         // Tait exponent
  double alpha = 0.03;        // Monaghan artificial viscosity coefficient
  double g = 9.8;             // gravity magnitude, acting along -y of the inertial frame
  double h_factor = 1.23;     // smoothing length h = h_factor * dx
  int shepard_every = 20;     // Shepard density re-initialisation period in steps (0 = never)
  bool shepard_walls = true;
  // false: in the fluid-dummy pressure term a fluid particle's negative
  // pressure counts as zero, so a wall never pulls fluid in (docs/solver.md).
  bool wall_tension = true;
  // Density diffusion (delta-SPH, Molteni & Colagrossi 2009, with Fourtakas et
  // al. 2019's hydrostatic correction): drho_i/dt += delta h c0 sum_j V_j psi_ij.
  // Not in the paper: 0 (off) reproduces its model; ~0.1 damps the acoustic
  // noise of impacts (docs/solver.md).
  double delta = 0.0;  // include dummy particles in the Shepard sums (see solver.cpp)
  // A fluid particle that has crossed a baffle plate's surface keeps no
  // velocity into the plate (sph/no_penetration.hpp). Not in the paper: off
  // reproduces its model (docs/solver.md).
  bool plate_no_penetration = false;
  // Wall pressure extrapolated below this value is raised to it. Zero stops the
  // tensile wall pull that makes fluid stick to walls and roofs (docs/solver.md).
  bool clamp_wall_pressure = true;
  double wall_pressure_min = 0.0;  // Pa, used when clamp_wall_pressure

  double B() const { return rho0 * c0 * c0 / gamma; }
};

// Time control. dt > 0 is a fixed step that must respect the CFL limit;
// dt == 0 selects the adaptive step.
struct TimeControl {
  double end = 10.0;    // simulated time, s
  double dt = 5.0e-5;   // fixed step, s (0 = adaptive)
  double cfl = 0.2;     // dt <= cfl * h / c   (paper eq. 17)
  double force_cfl = 0.25;  // adaptive: dt <= force_cfl * sqrt(h / |a|max)
  // adaptive: dt <= viscous_cfl * h^2 / nu, with nu = alpha h c / 8 the kinematic
  // viscosity Monaghan's term is equivalent to in 2D
  double viscous_cfl = 0.125;
};

}  // namespace sph
