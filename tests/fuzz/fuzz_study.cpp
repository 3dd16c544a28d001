// Study files (studies/paper/*.yaml): the file, then every case's scene.
#include "harness.hpp"
#include "studies/study_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = slosh_fuzz::write_input("study.yaml", {reinterpret_cast<const char*>(data), size});
  slosh_fuzz::under_contract([&] {
    const studies::Study st = studies::load_study(file);
    for (const auto& c : st.case_names) (void)studies::load_study_case(st, c, {});
  });
  return 0;
}
