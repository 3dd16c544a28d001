// The Tait equation of state (sph/eos.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include "sph/eos.hpp"

TEST_CASE("eos: Tait pressure and its inverse agree", "[eos]") {
  sph::Physics p;
  sph::TaitEOS eos(p);
  CHECK(eos.pressure(p.rho0) == 0.0);
  for (double P : {-500.0, 0.0, 1176.0, 5e4}) CHECK(eos.pressure(eos.density(P)) == Approx(P).margin(1e-6));
  // gamma = 7 fast path against the generic pow()
  sph::Physics q = p;
  q.gamma = 7.0000000001;
  sph::TaitEOS generic(q);
  CHECK(eos.pressure(1010.0) == Approx(generic.pressure(1010.0)).epsilon(1e-8));
  CHECK(eos.sound_speed(1010.0) == Approx(p.c0 * std::pow(1.01, 3.0)).epsilon(1e-12));
}
