#pragma once
#include <cstddef>
#include <vector>
#include "sph/motion.hpp"
#include "sph/particles.hpp"
#include "sph/problem.hpp"

namespace sph {

// The plate no-penetration condition (Physics::plate_no_penetration,
// docs/solver.md): a fluid particle that has crossed the surface of a baffle
// plate (Problem::solids with `plate` set, indices `plates`) keeps no
// velocity into that plate, relative to the plate; its tangential velocity,
// position, density and mass are untouched. Applied to the velocity at the
// end of each step, so the next drift cannot carry it deeper. Returns how
// many particles it corrected this step.
std::size_t keep_out_of_plates(const Problem& prob, const std::vector<std::size_t>& plates, const RigidFrame& fr,
                               FluidParticles& f);

}  // namespace sph
