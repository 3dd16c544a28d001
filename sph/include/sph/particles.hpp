#pragma once
#include <cstdint>
#include <vector>

namespace sph {

// Fluid particles, structure of arrays. The solver keeps them sorted by cell
// (and by id within a cell) so that neighbours sit close in memory and every
// sum runs in an order that does not depend on how the particles were given.
struct FluidParticles {
  std::vector<double> x, y;        // position, inertial frame
  std::vector<double> vx, vy;      // velocity (state)
  std::vector<double> rho;         // density (state)
  std::vector<double> vxs, vys;    // velocity at which the interaction sums are evaluated
  std::vector<double> rhos;        // density at which they are evaluated
  std::vector<double> p, c;        // pressure and sound speed from rhos
  std::vector<double> irho, prho;  // 1/rhos and p/rhos, so the pair loop needs no division
  std::vector<double> ax, ay;      // acceleration from the last evaluation
  std::vector<double> drho;        // density rate from the last evaluation
  // 1 inside the liquid, 0 at the free surface (sph/free_surface.hpp): a
  // factor of the density-diffusion pairs and the Shepard filter's choice.
  // All 1 (and never re-ordered: the same in any order) where nothing
  // detects the surface.
  std::vector<double> bulk;
  std::vector<std::uint32_t> id;   // persistent identity
  double mass = 0.0;               // all fluid particles carry rho0 dx^2

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
};

// Dummy wall particles: fixed in the tank frame, moved rigidly with it.
struct WallParticles {
  std::vector<double> X, Y;        // tank-frame position (constant)
  std::vector<double> x, y;        // inertial position now
  std::vector<double> vx, vy;      // prescribed rigid-body velocity
  std::vector<double> awx, awy;    // prescribed rigid-body acceleration
  std::vector<double> NX, NY;      // tank-frame unit normal of the nearest face (into the fluid)
  std::vector<double> nx, ny;      // the same normal in the inertial frame now
  std::vector<double> reach;       // how far behind this particle (along n) fluid may lie and still interact, m
  std::vector<double> p, rho, c;   // extrapolated pressure, inverse-Tait density, sound speed
  std::vector<double> irho, prho;  // 1/rho and p/rho
  std::vector<std::uint16_t> body; // which solid (tank wall, baffle ...) the particle belongs to
  std::vector<std::uint32_t> id;
  double mass = 0.0;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
};

}  // namespace sph
