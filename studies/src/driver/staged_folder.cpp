// A run's output folder written as one unit (staged_folder.hpp), and the
// checks that an output folder can be written at all.
#include "staged_folder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

#include "studies/run.hpp"

namespace studies {

namespace fs = std::filesystem;

void prepare_output_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("output folder {}: cannot create ({})", dir.string(), ec.message()));
  const fs::path probe = dir / ".slosh-write-test";
  {
    std::ofstream f(probe);
    if (!f) throw std::runtime_error(fmt::format("output folder {}: not writable", dir.string()));
  }
  fs::remove(probe, ec);
}

namespace {

// out as an absolute path without a trailing separator ("a/b/" -> "/cwd/a/b").
fs::path absolute_folder(const fs::path& out) {
  fs::path abs = fs::absolute(out).lexically_normal();
  if (abs.filename().empty()) abs = abs.parent_path();
  return abs;
}

}  // namespace

fs::path staging_folder(const fs::path& out) {
  const fs::path abs = absolute_folder(out);
  return abs.parent_path() / ("." + abs.filename().string() + ".partial");
}

namespace {

// What a run writes into its folder (and `slosh report DIR` beside it); any
// of them may also be left as "<name>.part" by a run of an older version.
bool is_run_output(std::string name) {
  if (name.size() > 5 && name.ends_with(".part")) name.resize(name.size() - 5);
  for (const char* n : {"summary.json", "probes.csv", "gauges.csv", "loads.csv", "snapshots", "report"})
    if (name == n) return true;
  return false;
}


}  // namespace

StagedFolder::StagedFolder(const fs::path& out, const char* marker) {
  const fs::path abs = absolute_folder(out);
  if (abs == abs.root_path())
    throw std::runtime_error(fmt::format("output folder {}: a run needs a folder of its own", out.string()));
  final_ = out;
  stage_ = staging_folder(out);
  std::error_code ec;
  const fs::file_status st = fs::status(final_, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      throw std::runtime_error(fmt::format("output folder {}: exists and is not a folder", out.string()));
    // The folder is replaced whole: refuse one that holds anything but a
    // run's outputs, and one made read-only, rather than lose what is there.
    if (::access(final_.c_str(), W_OK) != 0)
      throw std::runtime_error(fmt::format("output folder {}: not writable", out.string()));
    if (!fs::exists(final_ / marker, ec))
      for (const auto& e : fs::directory_iterator(final_, ec))
        if (!is_run_output(e.path().filename().string()))
          throw std::runtime_error(fmt::format(
              "output folder {}: holds '{}', which is not a run's output (a rerun replaces the whole folder; "
              "give an empty or new folder)",
              out.string(), e.path().filename().string()));
  }
  fs::create_directories(abs.parent_path(), ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("output folder {}: cannot create {} ({})", out.string(), abs.parent_path().string(), ec.message()));
  fs::remove_all(stage_, ec);  // what a killed run left
  if (ec) throw std::runtime_error(fmt::format("output folder {}: cannot remove {} ({})", out.string(), stage_.string(), ec.message()));
  if (!fs::create_directory(stage_, ec) || ec)
    throw std::runtime_error(fmt::format("output folder {}: cannot create {} beside it to write into ({})",
                                         out.string(), stage_.string(), ec ? ec.message() : "it exists"));
}

StagedFolder::~StagedFolder() {
  std::error_code ec;
  if (!published_) fs::remove_all(stage_, ec);
}

void StagedFolder::publish() {
  std::error_code ec;
  if (!fs::exists(final_, ec)) {
    fs::rename(stage_, final_, ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("output folder {}: cannot rename {} into place ({})", final_.string(), stage_.string(), ec.message()));
  } else if (::renameat2(AT_FDCWD, stage_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0) {
    throw std::runtime_error(fmt::format("output folder {}: cannot exchange it with {} ({})", final_.string(),
                                         stage_.string(), std::strerror(errno)));
  }
  published_ = true;
  fs::remove_all(stage_, ec);  // the previous run's outputs, if any; a kill here leaves them hidden
}

}  // namespace studies
