// Optimization and trade-off study files (studies/optimize/*.yaml). The input
// sits where the shipped studies do, beside a link to the paper's studies,
// so that the seeds' relative paths (base.from, compare.study) resolve.
#include <filesystem>
#include "harness.hpp"
#include "optimize/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool linked = [] {
    const auto paper = slosh_fuzz::scratch() / "studies" / "paper";
    std::filesystem::create_directories(paper.parent_path());
    std::error_code ec;
    std::filesystem::create_directory_symlink(std::filesystem::path(SLOSH_SOURCE_DIR) / "studies" / "paper", paper, ec);
    return true;
  }();
  (void)linked;
  const auto file = slosh_fuzz::write_input("studies/optimize/study.yaml", {reinterpret_cast<const char*>(data), size});
  slosh_fuzz::under_contract([&] { (void)optimize::load_optimization_study(file); });
  return 0;
}
