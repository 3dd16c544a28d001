#include <catch2/catch.hpp>

#include "support.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sph/io.hpp"

namespace fs = std::filesystem;

using test_support::dir_entries;
using test_support::slurp;

namespace {

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("slosh-test-io-") {}
};

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (true) {
    const auto next = s.find(sep, pos);
    out.push_back(s.substr(pos, next == std::string::npos ? std::string::npos : next - pos));
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return out;
}

std::uint64_t bits(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

std::size_t count_of(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = s.find(what); pos != std::string::npos; pos = s.find(what, pos + what.size()))
    ++n;
  return n;
}

// The body of a DataArray: the one whose opening tag contains `key` (an
// attribute such as Name="rho"), or, when key is an element such as
// "<Points>", the first DataArray inside it.
std::string data_array_body(const std::string& xml, const std::string& key) {
  auto at = xml.find(key);
  REQUIRE(at != std::string::npos);
  if (key.front() == '<') at = xml.find("<DataArray", at);
  REQUIRE(at != std::string::npos);
  const auto open_end = xml.find('>', at);
  const auto close = xml.find("</DataArray>", open_end);
  REQUIRE(open_end != std::string::npos);
  REQUIRE(close != std::string::npos);
  return xml.substr(open_end + 1, close - open_end - 1);
}

std::vector<std::string> tokens(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// Three fluid particles and two wall particles, one on a tank wall (body 0)
// and one on a baffle (body 1).
struct SmallScene {
  sph::FluidParticles fluid;
  sph::WallParticles walls;
  sph::io::BodyKinds kinds{"wall", "baffle"};
  SmallScene() {
    fluid.x = {0.1, 0.2, 0.3};
    fluid.y = {0.5, 0.6, 0.7};
    fluid.vx = {1.0, -1.0, 0.25};
    fluid.vy = {0.0, 2.0, -0.5};
    fluid.rho = {1000.0, 1001.5, 999.25};
    fluid.p = {10.0, 20.0, -5.0};
    walls.x = {0.0, 1.0};
    walls.y = {0.0, 0.5};
    walls.vx = {0.125, 0.125};
    walls.vy = {0.0, 0.0};
    walls.rho = {1000.0, 1000.5};
    walls.p = {1.0, 2.0};
    walls.body = {0, 1};
  }
};

}  // namespace

TEST_CASE("io: write_text_atomic writes the content and leaves no .part file") {
  TempDir dir;
  const auto p = dir / "out.txt";
  sph::io::write_text_atomic(p, "hello\nworld\n");
  CHECK(slurp(p) == "hello\nworld\n");
  CHECK(dir_entries(dir.path) == std::vector<std::string>{"out.txt"});
  // Overwrites an existing file.
  sph::io::write_text_atomic(p, "");
  CHECK(slurp(p).empty());
  CHECK(dir_entries(dir.path) == std::vector<std::string>{"out.txt"});
}

TEST_CASE("io: write_text_atomic into a missing directory throws naming the path") {
  TempDir dir;
  const auto p = dir / "no-such-dir" / "out.txt";
  try {
    sph::io::write_text_atomic(p, "x");
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    CHECK(msg.find(p.string()) != std::string::npos);
    CHECK(msg.find(std::strerror(ENOENT)) != std::string::npos);
    CHECK(msg.find('\n') == std::string::npos);
  }
  CHECK_FALSE(fs::exists(p));
}

TEST_CASE("io: SeriesWriter keeps only the .part file until commit") {
  TempDir dir;
  const auto p = dir / "series.csv";
  sph::io::SeriesWriter w(p, {"a", "b"});
  CHECK(w.path() == p);
  w.row(0.0, {1.0, 2.0});
  w.row(0.5, {3.0, 4.0});
  CHECK(dir_entries(dir.path) == std::vector<std::string>{"series.csv.part"});
  w.commit();
  CHECK(dir_entries(dir.path) == std::vector<std::string>{"series.csv"});
  const auto lines = lines_of(slurp(p));
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] == "t,a,b");
  CHECK(lines[1] == "0,1,2");
  CHECK(lines[2] == "0.5,3,4");
  CHECK_NOTHROW(w.commit());  // a second commit does nothing
  CHECK_THROWS_AS(w.row(1.0, {5.0, 6.0}), std::logic_error);
}

TEST_CASE("io: SeriesWriter destroyed without commit leaves only the .part file") {
  TempDir dir;
  {
    sph::io::SeriesWriter w(dir / "s.csv", {"x"});
    w.row(1.0, {2.0});
  }
  CHECK(dir_entries(dir.path) == std::vector<std::string>{"s.csv.part"});
}

TEST_CASE("io: SeriesWriter values round-trip exactly") {
  std::vector<double> values = {0.1,
                                1.0 / 3.0,
                                -2.0 / 3.0,
                                std::numbers::pi,
                                -0.0,
                                0.0,
                                1e-300,
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::max(),
                                -std::numeric_limits<double>::max(),
                                std::nextafter(1.0, 2.0),
                                std::nextafter(1.0, 0.0),
                                123456789.123456789,
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity()};
  std::mt19937_64 gen(12345);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) values.push_back(uni(gen) * std::pow(10.0, (i % 41) - 20));
  for (int i = 0; i < 200; ++i) {
    // Arbitrary finite bit patterns.
    std::uint64_t u = gen();
    double v;
    std::memcpy(&v, &u, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }

  TempDir dir;
  const auto p = dir / "exact.csv";
  const std::size_t ncols = 4;
  std::vector<std::string> cols;
  for (std::size_t c = 0; c < ncols; ++c) cols.push_back("c" + std::to_string(c));
  sph::io::SeriesWriter w(p, cols);
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i + ncols + 1 <= values.size(); i += ncols + 1) {
    std::vector<double> row(values.begin() + static_cast<std::ptrdiff_t>(i),
                            values.begin() + static_cast<std::ptrdiff_t>(i + ncols + 1));
    rows.push_back(row);
    w.row(row[0], std::vector<double>(row.begin() + 1, row.end()));
  }
  w.commit();

  const auto lines = lines_of(slurp(p));
  REQUIRE(lines.size() == rows.size() + 1);
  CHECK(lines[0] == "t,c0,c1,c2,c3");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto fields = split(lines[r + 1], ',');
    REQUIRE(fields.size() == ncols + 1);
    for (std::size_t c = 0; c < fields.size(); ++c) {
      char* end = nullptr;
      const double back = std::strtod(fields[c].c_str(), &end);
      INFO("row " << r << " col " << c << " text '" << fields[c] << "'");
      CHECK(*end == '\0');
      CHECK(bits(back) == bits(rows[r][c]));
    }
  }
}

TEST_CASE("io: SeriesWriter rejects a row with the wrong number of values") {
  TempDir dir;
  sph::io::SeriesWriter w(dir / "s.csv", {"a", "b", "c"});
  CHECK_THROWS(w.row(0.0, {1.0, 2.0}));
  CHECK_THROWS(w.row(0.0, {1.0, 2.0, 3.0, 4.0}));
  CHECK_THROWS(w.row(0.0, {}));
  CHECK_NOTHROW(w.row(0.0, {1.0, 2.0, 3.0}));
  w.commit();
  // The rejected rows left nothing behind.
  CHECK(lines_of(slurp(dir / "s.csv")).size() == 2);
}

TEST_CASE("io: SeriesWriter with no columns writes just t") {
  TempDir dir;
  sph::io::SeriesWriter w(dir / "t.csv", {});
  w.row(0.25, {});
  w.commit();
  CHECK(slurp(dir / "t.csv") == "t\n0.25\n");
}

TEST_CASE("io: SeriesWriter that cannot open its file throws naming the path") {
  TempDir dir;
  const auto p = dir / "missing" / "s.csv";
  try {
    sph::io::SeriesWriter w(p, {"a"});
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    CHECK(msg.find(p.string()) != std::string::npos);
    CHECK(msg.find('\n') == std::string::npos);
  }
}

TEST_CASE("io: write_vtp writes PolyData with all particles and arrays") {
  TempDir dir;
  SmallScene s;
  const auto p = dir / "snap.vtp";
  sph::io::write_vtp(p, s.fluid, s.walls, s.kinds, 1.5);
  CHECK(dir_entries(dir.path) == std::vector<std::string>{"snap.vtp"});
  const std::string xml = slurp(p);

  CHECK(xml.rfind("<?xml version=\"1.0\"?>", 0) == 0);
  CHECK(xml.find("<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">") !=
        std::string::npos);
  CHECK(xml.find("NumberOfPoints=\"5\"") != std::string::npos);
  CHECK(xml.find("NumberOfVerts=\"5\"") != std::string::npos);
  for (const char* tag : {"VTKFile", "PolyData", "FieldData", "Piece", "PointData", "Points",
                          "Verts"}) {
    INFO(tag);
    CHECK(count_of(xml, std::string("<") + tag + ">") + count_of(xml, std::string("<") + tag + " ") ==
          1);
    CHECK(count_of(xml, std::string("</") + tag + ">") == 1);
  }
  CHECK(count_of(xml, "<DataArray ") == count_of(xml, "</DataArray>"));
  CHECK(count_of(xml, "<DataArray ") == 9);

  // Field data: the time.
  CHECK(tokens(data_array_body(xml, "Name=\"TimeValue\"")) == std::vector<std::string>{"1.5"});

  // Points: fluid first, then walls, z = 0.
  const auto pts = tokens(data_array_body(xml, "<Points>"));
  REQUIRE(pts.size() == 15);
  CHECK(std::strtod(pts[0].c_str(), nullptr) == 0.1);
  CHECK(std::strtod(pts[1].c_str(), nullptr) == 0.5);
  CHECK(pts[2] == "0");
  CHECK(std::strtod(pts[9].c_str(), nullptr) == 0.0);
  CHECK(std::strtod(pts[12].c_str(), nullptr) == 1.0);
  CHECK(std::strtod(pts[13].c_str(), nullptr) == 0.5);
  for (std::size_t i = 2; i < pts.size(); i += 3) CHECK(pts[i] == "0");

  const auto vel = tokens(data_array_body(xml, "Name=\"velocity\""));
  REQUIRE(vel.size() == 15);
  CHECK(std::strtod(vel[3].c_str(), nullptr) == -1.0);
  CHECK(std::strtod(vel[4].c_str(), nullptr) == 2.0);
  CHECK(std::strtod(vel[12].c_str(), nullptr) == 0.125);
  CHECK(xml.find("Name=\"velocity\" NumberOfComponents=\"3\"") != std::string::npos);

  const auto rho = tokens(data_array_body(xml, "Name=\"rho\""));
  REQUIRE(rho.size() == 5);
  CHECK(std::strtod(rho[2].c_str(), nullptr) == 999.25);
  CHECK(std::strtod(rho[4].c_str(), nullptr) == 1000.5);
  const auto pr = tokens(data_array_body(xml, "Name=\"p\""));
  REQUIRE(pr.size() == 5);
  CHECK(std::strtod(pr[2].c_str(), nullptr) == -5.0);
  CHECK(std::strtod(pr[4].c_str(), nullptr) == 2.0);

  CHECK(tokens(data_array_body(xml, "Name=\"kind\"")) ==
        std::vector<std::string>{"0", "0", "0", "1", "2"});
  CHECK(xml.find("type=\"Int32\" Name=\"kind\"") != std::string::npos);
  CHECK(tokens(data_array_body(xml, "Name=\"body\"")) ==
        std::vector<std::string>{"-1", "-1", "-1", "0", "1"});
  CHECK(xml.find("type=\"Int32\" Name=\"body\"") != std::string::npos);

  CHECK(tokens(data_array_body(xml, "Name=\"connectivity\"")) ==
        std::vector<std::string>{"0", "1", "2", "3", "4"});
  CHECK(tokens(data_array_body(xml, "Name=\"offsets\"")) ==
        std::vector<std::string>{"1", "2", "3", "4", "5"});
}

TEST_CASE("io: write_vtp values round-trip exactly") {
  TempDir dir;
  SmallScene s;
  s.fluid.rho[1] = 1.0 / 3.0;
  s.fluid.x[2] = std::nextafter(0.3, 1.0);
  sph::io::write_vtp(dir / "a.vtp", s.fluid, s.walls, s.kinds, 0.1);
  const std::string xml = slurp(dir / "a.vtp");
  const auto rho = tokens(data_array_body(xml, "Name=\"rho\""));
  CHECK(bits(std::strtod(rho[1].c_str(), nullptr)) == bits(1.0 / 3.0));
  const auto pts = tokens(data_array_body(xml, "<Points>"));
  CHECK(bits(std::strtod(pts[6].c_str(), nullptr)) == bits(std::nextafter(0.3, 1.0)));
}

TEST_CASE("io: write_vtp with no wall particles and with no particles at all") {
  TempDir dir;
  SmallScene s;
  sph::WallParticles none;
  sph::io::write_vtp(dir / "fluid.vtp", s.fluid, none, {}, 0.0);
  const std::string xml = slurp(dir / "fluid.vtp");
  CHECK(xml.find("NumberOfPoints=\"3\"") != std::string::npos);
  CHECK(tokens(data_array_body(xml, "Name=\"kind\"")).size() == 3);

  sph::FluidParticles nofluid;
  sph::io::write_vtp(dir / "empty.vtp", nofluid, none, {}, 0.0);
  const std::string empty = slurp(dir / "empty.vtp");
  CHECK(empty.find("NumberOfPoints=\"0\"") != std::string::npos);
  CHECK(tokens(data_array_body(empty, "<Points>")).empty());
}

TEST_CASE("io: write_vtp rejects inconsistent input and writes nothing") {
  TempDir dir;
  SmallScene s;
  SECTION("array of the wrong size") {
    s.fluid.p.pop_back();
    CHECK_THROWS(sph::io::write_vtp(dir / "bad.vtp", s.fluid, s.walls, s.kinds, 0.0));
  }
  SECTION("body index beyond the kinds") {
    s.walls.body[1] = 7;
    CHECK_THROWS(sph::io::write_vtp(dir / "bad.vtp", s.fluid, s.walls, s.kinds, 0.0));
  }
  SECTION("unknown kind label") {
    s.kinds[1] = "lid";
    CHECK_THROWS(sph::io::write_vtp(dir / "bad.vtp", s.fluid, s.walls, s.kinds, 0.0));
  }
  CHECK(dir_entries(dir.path).empty());
}

TEST_CASE("io: write_particles_csv writes fluid then walls with kind labels") {
  TempDir dir;
  SmallScene s;
  const auto p = dir / "particles.csv";
  sph::io::write_particles_csv(p, s.fluid, s.walls, s.kinds);
  CHECK(dir_entries(dir.path) == std::vector<std::string>{"particles.csv"});
  const auto lines = lines_of(slurp(p));
  REQUIRE(lines.size() == 6);
  CHECK(lines[0] == "x,y,vx,vy,rho,p,kind");
  CHECK(lines[1] == "0.10000000000000001,0.5,1,0,1000,10,fluid");
  CHECK(split(lines[3], ',').back() == "fluid");
  CHECK(lines[4] == "0,0,0.125,0,1000,1,wall");
  CHECK(lines[5] == "1,0.5,0.125,0,1000.5,2,baffle");
}

TEST_CASE("io: PvdWriter lists every entry and stays a valid file") {
  TempDir dir;
  const auto p = dir / "run.pvd";
  sph::io::PvdWriter pvd(p);
  const std::vector<std::pair<double, std::string>> entries = {
      {0.0, "vtk/snap_000000.vtp"}, {0.05, "vtk/snap_000001.vtp"}, {0.1, "vtk/a&b.vtp"}};
  for (std::size_t i = 0; i < entries.size(); ++i) {
    pvd.add(entries[i].first, entries[i].second);
    CHECK(dir_entries(dir.path) == std::vector<std::string>{"run.pvd"});
    const std::string xml = slurp(p);
    CHECK(xml.rfind("<?xml version=\"1.0\"?>", 0) == 0);
    CHECK(xml.find("<VTKFile type=\"Collection\"") != std::string::npos);
    CHECK(count_of(xml, "<Collection>") == 1);
    CHECK(count_of(xml, "</Collection>") == 1);
    CHECK(count_of(xml, "</VTKFile>") == 1);
    CHECK(count_of(xml, "<DataSet ") == i + 1);
  }
  const std::string xml = slurp(p);
  CHECK(xml.find("timestep=\"0\" group=\"\" part=\"0\" file=\"vtk/snap_000000.vtp\"/>") !=
        std::string::npos);
  CHECK(xml.find("timestep=\"0.05\" group=\"\" part=\"0\" file=\"vtk/snap_000001.vtp\"/>") !=
        std::string::npos);
  CHECK(xml.find("file=\"vtk/a&amp;b.vtp\"") != std::string::npos);
  // Entries appear in the order they were added.
  CHECK(xml.find("snap_000000") < xml.find("snap_000001"));
  CHECK(xml.find("snap_000001") < xml.find("a&amp;b"));
}

TEST_CASE("io: PvdWriter into a missing directory throws naming the path") {
  TempDir dir;
  const auto p = dir / "nowhere" / "run.pvd";
  sph::io::PvdWriter pvd(p);
  try {
    pvd.add(0.0, "a.vtp");
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(p.string()) != std::string::npos);
  }
}
