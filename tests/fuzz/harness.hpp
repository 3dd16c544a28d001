#pragma once
// What every fuzz target shares (docs/fuzzing.md). A reader of outside data
// has one contract: any input either parses into a valid object or yields the
// reader's one-line error. So each input is written to a file in a private
// folder, the reader is called, and
//   - a std::runtime_error (the readers' error types derive from it) with a
//     non-empty one-line message is a refusal: fine;
//   - anything else is a defect and aborts, so that libFuzzer saves the input:
//     a crash, a sanitizer report, a hang or an allocation over the limit
//     (libFuzzer's -timeout and -malloc_limit_mb), an exception of another
//     type (a yaml-cpp or JSON exception leaking out, std::logic_error), or a
//     message that is empty or spans several lines.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <yaml-cpp/exceptions.h>

namespace slosh_fuzz {

// This process's scratch folder (tmpfs when there is one), made once.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    auto d = base / ("slosh_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// The input as a file at scratch()/name (a relative name may hold folders).
inline std::filesystem::path write_input(const std::string& name, std::string_view bytes) {
  const auto p = scratch() / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p;
}

[[noreturn]] inline void defect(const char* what, const char* message) {
  std::fprintf(stderr, "fuzz: contract broken: %s: %s\n", what, message);
  std::abort();
}

// Calls read() under the contract above.
template <class Read>
void under_contract(Read&& read) {
  try {
    read();
  } catch (const YAML::Exception& e) {
    defect("a yaml-cpp exception escaped the reader", e.what());
  } catch (const std::runtime_error& e) {
    const std::string_view m = e.what();
    if (m.empty()) defect("an empty error message", "");
    if (m.find('\n') != std::string_view::npos) defect("an error message of several lines", e.what());
  } catch (const std::exception& e) {
    defect("an exception that is not a reader's error", e.what());
  } catch (...) {
    defect("a non-standard exception", "");
  }
}

}  // namespace slosh_fuzz
