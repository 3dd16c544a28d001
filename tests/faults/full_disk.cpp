// A disk that fills up, for the fault tests (tests/test_faults.cpp), loaded
// with LD_PRELOAD into a slosh process:
//   SLOSH_FAULT_DIR    writes to files under this folder count against
//   SLOSH_FAULT_BYTES  the space they may take in all; past it, write() and
//                      writev() fail with ENOSPC, and a write that crosses
//                      the limit is cut short there, as on a real disk.
// A byte budget rather than a small tmpfs: it needs no mount privilege, and
// a sweep over budgets puts the failure at every write the program makes.
// slosh writes its files with write(2) (sph::io) and std::ofstream, which
// calls write/writev through the dynamic linker, so both are caught here.
#include <dlfcn.h>
#include <limits.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

ssize_t (*real_write)(int, const void*, size_t);
ssize_t (*real_writev)(int, const struct iovec*, int);
char fault_dir[PATH_MAX];
std::size_t fault_dir_len;
long long budget = -1;  // bytes the files may take; -1: no fault configured
long long used;

__attribute__((constructor)) void init() {
  real_write = reinterpret_cast<ssize_t (*)(int, const void*, size_t)>(dlsym(RTLD_NEXT, "write"));
  real_writev = reinterpret_cast<ssize_t (*)(int, const iovec*, int)>(dlsym(RTLD_NEXT, "writev"));
  const char* dir = getenv("SLOSH_FAULT_DIR");
  const char* bytes = getenv("SLOSH_FAULT_BYTES");
  if (!dir || !bytes || !realpath(dir, fault_dir)) return;
  fault_dir_len = strlen(fault_dir);
  budget = atoll(bytes);
}

// Whether fd is a file under the fault folder.
bool counts(int fd) {
  if (budget < 0) return false;
  char link[64], target[PATH_MAX];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, target, sizeof target - 1);
  if (n <= 0) return false;
  target[n] = '\0';
  return strncmp(target, fault_dir, fault_dir_len) == 0 && target[fault_dir_len] == '/';
}

// How many of want bytes still fit; 0 sets errno to ENOSPC.
std::size_t room(std::size_t want) {
  const long long left = __atomic_load_n(&budget, __ATOMIC_SEQ_CST) - __atomic_load_n(&used, __ATOMIC_SEQ_CST);
  if (left <= 0) {
    errno = ENOSPC;
    return 0;
  }
  return static_cast<long long>(want) < left ? want : static_cast<std::size_t>(left);
}

}  // namespace

extern "C" {

ssize_t write(int fd, const void* buf, size_t count) {
  if (count == 0 || !counts(fd)) return real_write(fd, buf, count);
  const std::size_t n = room(count);
  if (n == 0) return -1;
  const ssize_t r = real_write(fd, buf, n);
  if (r > 0) __atomic_add_fetch(&used, r, __ATOMIC_SEQ_CST);
  return r;
}

ssize_t writev(int fd, const iovec* iov, int iovcnt) {
  std::size_t total = 0;
  for (int k = 0; k < iovcnt; ++k) total += iov[k].iov_len;
  if (total == 0 || !counts(fd)) return real_writev(fd, iov, iovcnt);
  std::size_t n = room(total);
  if (n == 0) return -1;
  // Whole or cut short: the first n bytes of the vector, in order.
  ssize_t done = 0;
  for (int k = 0; k < iovcnt && n > 0; ++k) {
    const std::size_t part = iov[k].iov_len < n ? iov[k].iov_len : n;
    const ssize_t r = real_write(fd, iov[k].iov_base, part);
    if (r < 0) return done > 0 ? done : -1;
    __atomic_add_fetch(&used, r, __ATOMIC_SEQ_CST);
    done += r;
    n -= static_cast<std::size_t>(r);
    if (static_cast<std::size_t>(r) < part) break;
  }
  return done;
}

}  // extern "C"
