// Reference series (CSV: t and a value, header optional).
#include "harness.hpp"
#include "studies/reference.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = slosh_fuzz::write_input("reference.csv", {reinterpret_cast<const char*>(data), size});
  slosh_fuzz::under_contract([&] { (void)studies::read_reference_series(file); });
  return 0;
}
