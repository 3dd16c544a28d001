// Particle snapshots read back for pictures (slosh draw --snapshot, the HTML
// report): the .vtp, or the particle CSV when the first byte is odd.
#include "harness.hpp"
#include "sph/snapshot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool csv = size > 0 && (data[0] & 1);
  const auto file = slosh_fuzz::write_input(csv ? "snap.csv" : "snap.vtp", {reinterpret_cast<const char*>(data), size});
  slosh_fuzz::under_contract([&] { (void)sph::io::read_snapshot(file); });
  return 0;
}
