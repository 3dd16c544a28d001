// What a case folder of a study holds: a finished run of the scene the case
// resolves to now or not (case_state), which processes are still writing
// there, and the histories a run wrote (read_history).
#include "studies/study_runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <fmt/format.h>
#include "sph/csv.hpp"

namespace studies {

namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const fs::path& p, std::string& why) {
  std::ifstream f(p);
  if (!f) {
    why = "no summary.json";
    return nullptr;
  }
  try {
    return nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception&) {
    why = "summary.json does not parse (truncated?)";
    return nullptr;
  }
}

}  // namespace

CaseState case_state(const fs::path& dir, const std::string& hash) {
  CaseState st;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    st.reason = "no case folder";
    return st;
  }
  std::string why;
  const nlohmann::json s = read_json(dir / "summary.json", why);
  if (s.is_null()) {
    st.reason = why;
    return st;
  }
  if (!s.is_object() || !s.contains("scene_hash") || !s["scene_hash"].is_string()) {
    st.reason = "summary.json has no scene_hash";
    return st;
  }
  const std::string have = s["scene_hash"].get<std::string>();
  if (have != hash) {
    st.reason = fmt::format("scene changed (hash {} in summary.json, {} now)", have, hash);
    return st;
  }
  const std::string status = s.contains("status") && s["status"].is_string() ? s["status"].get<std::string>() : "";
  if (status != "completed" && status != "unstable") {
    st.reason = fmt::format("status '{}' is not a finished run", status);
    return st;
  }
  for (const char* f : {"probes.csv", "gauges.csv", "loads.csv"})
    if (!fs::is_regular_file(dir / f, ec)) {
      st.reason = fmt::format("{} missing", f);
      return st;
    }
  st.done = true;
  st.status = status;
  st.wall_seconds = s.value("wall_seconds", 0.0);
  st.reason = fmt::format("finished ({})", status);
  return st;
}

std::vector<int> processes_writing(const fs::path& dir) {
  std::vector<int> pids;
  std::error_code ec;
  // A run writes into its staging folder until it ends (run.hpp).
  std::vector<std::string> roots;
  for (const fs::path& d : {dir, staging_folder(dir)})
    if (fs::exists(d, ec)) roots.push_back(fs::weakly_canonical(d, ec).string() + "/");
  if (roots.empty()) return pids;
  const int self = static_cast<int>(::getpid());
  for (const auto& e : fs::directory_iterator("/proc", fs::directory_options::skip_permission_denied, ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const int pid = std::atoi(name.c_str());
    if (pid == self) continue;
    std::error_code ec2;
    for (const auto& fd : fs::directory_iterator(e.path() / "fd", fs::directory_options::skip_permission_denied, ec2)) {
      std::error_code ec3;
      const fs::path target = fs::read_symlink(fd.path(), ec3);
      const bool inside = !ec3 && std::any_of(roots.begin(), roots.end(), [&](const std::string& r) {
        return target.string().rfind(r, 0) == 0;
      });
      if (inside) {
        pids.push_back(pid);
        break;
      }
    }
  }
  return pids;
}

History read_history(const fs::path& csv) {
  const sph::io::CsvTable table = sph::io::CsvTable::read(csv);
  if (table.header().empty()) throw std::runtime_error(fmt::format("{}: empty", csv.string()));
  if (table.header()[0] != "t")
    table.fail(table.header_line(), fmt::format("first column is '{}', expected t", table.header()[0]));
  History h;
  h.names.assign(table.header().begin() + 1, table.header().end());
  h.t = table.numbers(0);
  for (std::size_t k = 1; k < table.width(); ++k) h.values.push_back(table.numbers(k));
  return h;
}

}  // namespace studies
