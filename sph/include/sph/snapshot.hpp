#pragma once
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <vector>

// Reading back a particle snapshot that sph::io wrote (io.hpp: write_vtp, the
// ASCII .vtp for ParaView, or write_particles_csv): the one reader of both,
// for pictures (slosh draw --snapshot, the HTML report). It reads the arrays
// our writer puts there, not VTK files in general.
namespace sph::io {

class SnapshotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Snapshot {
  std::vector<double> x, y, p;
  std::vector<int> kind;  // 0 fluid, 1 wall, 2 baffle
  double t = std::numeric_limits<double>::quiet_NaN();  // TimeValue, when the file has it
};

// By extension: .csv is the particle CSV, anything else the .vtp. Every
// problem (unreadable, an array missing or unclosed, a value that is not a
// finite number, arrays of different lengths, a kind other than 0, 1 or 2) is
// one line naming the file.
Snapshot read_snapshot(const std::filesystem::path& file);

}  // namespace sph::io
