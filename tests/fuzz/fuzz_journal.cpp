// The optimizer's journal (JSONL): the file, then each record's layout, as a
// resumed study reads them.
#include "harness.hpp"
#include "optimize/journal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = slosh_fuzz::write_input("journal.jsonl", {reinterpret_cast<const char*>(data), size});
  slosh_fuzz::under_contract([&] {
    const optimize::Journal journal(file, false);
    for (const auto& r : journal.entries())
      if (r.kind != "reference") (void)optimize::layout_of(r);
  });
  return 0;
}
