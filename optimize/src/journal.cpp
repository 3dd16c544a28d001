#include "optimize/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include "geometry/baffle.hpp"

namespace optimize {

namespace fs = std::filesystem;

Journal::Journal(fs::path file, bool sync) : file_(std::move(file)), sync_(sync) {
  std::error_code ec;
  if (!fs::exists(file_, ec)) return;
  std::ifstream in(file_, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("journal {}: cannot read", file_.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::size_t pos = 0, line_no = 0, good_end = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    ++line_no;
    if (nl == std::string::npos) {
      // A kill mid-write leaves the start of a line and no newline.
      dropped_ = true;
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (line.empty()) {
      good_end = pos;
      continue;
    }
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(fmt::format("journal {}:{}: not a JSON object ({}); the journal is damaged",
                                           file_.string(), line_no, e.what()));
    }
    if (!j.is_object() || !j.contains("key"))
      throw std::runtime_error(fmt::format("journal {}:{}: not a journal entry (no 'key')", file_.string(), line_no));
    entries_.push_back(std::move(j));
    index_.emplace(entries_.back()["key"].get<std::string>(), entries_.size() - 1);
    good_end = pos;
  }
  loaded_ = entries_.size();
  if (dropped_) fs::resize_file(file_, good_end);
}

const nlohmann::json* Journal::find(const std::string& key) const {
  const auto it = index_.find(key);
  return it == index_.end() ? nullptr : &entries_[it->second];
}

const nlohmann::json& Journal::append(nlohmann::json entry) {
  entry["n"] = entries_.size() + 1;
  const std::string line = entry.dump() + "\n";
  const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("journal {}: cannot open ({})", file_.string(), std::strerror(errno)));
  // One write of the whole line: a reader, or a kill, sees all of it or a
  // prefix without its newline, never a line mixed with another.
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t w = ::write(fd, line.data() + done, line.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw std::runtime_error(fmt::format("journal {}: write failed ({})", file_.string(), std::strerror(err)));
    }
    done += static_cast<std::size_t>(w);
  }
  if (sync_) ::fdatasync(fd);
  ::close(fd);
  entries_.push_back(nlohmann::json::parse(line));
  index_.emplace(entries_.back()["key"].get<std::string>(), entries_.size() - 1);
  return entries_.back();
}

std::string baffles_text(const Layout& layout) {
  YAML::Emitter e;
  e << YAML::Flow << (layout.written.IsSequence() ? layout.written : geometry::baffles_yaml(layout.baffles));
  return e.c_str();
}

Layout layout_of(const nlohmann::json& record) {
  Layout l;
  l.family = record["family"];
  for (const auto& [k, v] : record["params"].items()) l.params.emplace_back(k, v.get<double>());
  for (const auto& [k, v] : record["dims"].items()) l.dims.emplace_back(k, v.get<double>());
  l.written = YAML::Load(record["baffles"].get<std::string>());
  l.baffles = geometry::read_baffles(l.written);
  return l;
}

}  // namespace optimize
