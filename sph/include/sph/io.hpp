#pragma once
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>
#include "sph/particles.hpp"

// Output writers. Every file is written under a temporary name ("<name>.part")
// and renamed into place only when complete, so an interrupted run never leaves
// a file that looks complete but is not.
namespace sph::io {

// Writes all of `text` to an open file descriptor, retrying short writes and
// EINTR: 0 when it is all written, otherwise the errno of the failed write
// (the caller names the file in its own message).
int write_all(int fd, std::string_view text);


// Write a whole text file atomically (temporary file + rename).
void write_text_atomic(const std::filesystem::path& path, const std::string& content);

// A CSV time series streamed to "<path>.part" as rows arrive; commit() flushes
// and renames it to path. Destroyed without commit() it stays ".part".
// Values are written with 17 significant digits (round-trip exact) so that
// bitwise comparisons of two runs can be made on the files.
class SeriesWriter {
 public:
  SeriesWriter(std::filesystem::path path, std::vector<std::string> columns);  // columns after "t"
  void row(double t, const std::vector<double>& values);
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, part_;
  std::ofstream out_;
  std::size_t ncols_;
  bool committed_ = false;
};

// Kind label of each wall body ("wall" for tank walls, "baffle" otherwise),
// indexed by WallParticles::body.
using BodyKinds = std::vector<std::string>;

// VTK XML PolyData (.vtp, ASCII) of all particles with point data
// velocity (3 comps), rho, p, kind (0 fluid, 1 wall, 2 baffle), body.
void write_vtp(const std::filesystem::path& path, const FluidParticles& fluid,
               const WallParticles& walls, const BodyKinds& kinds, double t);
// CSV of the same particles: header x,y,vx,vy,rho,p,kind with kind as text.
void write_particles_csv(const std::filesystem::path& path, const FluidParticles& fluid,
                         const WallParticles& walls, const BodyKinds& kinds);

// ParaView collection (.pvd) listing snapshot files with their times; rewritten
// atomically after each add so it is always a valid file.
class PvdWriter {
 public:
  explicit PvdWriter(std::filesystem::path path);
  void add(double t, const std::string& relative_file);

 private:
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace sph::io
