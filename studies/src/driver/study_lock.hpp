// The lock that keeps one slosh study per output folder (private to
// studies/src).
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

namespace studies {

// One slosh study per output folder at a time: two would pick the same
// pending case and write into each other's files. flock is released by the
// kernel when the process dies, so a killed study never blocks its restart.
class StudyLock {
 public:
  explicit StudyLock(const std::filesystem::path& dir) {
    const std::filesystem::path p = dir / ".slosh-study.lock";
    fd_ = ::open(p.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw std::runtime_error(fmt::format("output folder {}: cannot create {} ({})", dir.string(), p.filename().string(),
                                           std::strerror(errno)));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error(
          fmt::format("output folder {}: another slosh study is running there (it holds {})", dir.string(), p.string()));
    }
  }
  ~StudyLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  StudyLock(const StudyLock&) = delete;
  StudyLock& operator=(const StudyLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace studies
