// Measured motion tables (CSV: t, roll_deg, sway, heave).
#include "geometry/motion_table.hpp"
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = slosh_fuzz::write_input("motion.csv", {reinterpret_cast<const char*>(data), size});
  slosh_fuzz::under_contract([&] { (void)geometry::load_motion_table(file); });
  return 0;
}
