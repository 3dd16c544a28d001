#pragma once
#include <memory>
#include <string>
#include <vector>
#include "geometry/scene.hpp"
#include "sph/problem.hpp"

namespace geometry {

// Discretise a scene into the solver's Problem: fluid lattice with hydrostatic
// initial density, dummy wall layers around the tank, probes on the surfaces
// they sit on, load groups for the four tank walls, and the motion. Each
// baffle becomes body i + 1 (named after it): dummy particles filling its
// plates with the normal of the nearest exposed face, one SolidBox per plate,
// and a load group (`<name>_fx`, `<name>_fy`) over its exposed faces; fluid
// lattice points inside or within dx/2 of a plate are left out. The layout is
// checked first (check_layout).
sph::Problem build_problem(const Scene& scene);

// What a run of the scene costs: the built problem's particles (fluid and
// dummies) times its planned steps (time.end / planned_dt). The farm's
// costliest-first order (studies/cluster.hpp) sorts by it.
double planned_particle_steps(const Scene& scene);

// The scene's prescribed motion, as build_problem gives it to the solver
// (an irregular scene's realisation is its ensemble member's).
std::shared_ptr<const sph::Motion> make_motion(const Scene& scene);

// Kind of each body of a built problem: "wall" for the tank, "baffle" otherwise.
std::vector<std::string> body_kinds(const sph::Problem& problem);

}  // namespace geometry
