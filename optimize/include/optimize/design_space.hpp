#pragma once
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>
#include <yaml-cpp/yaml.h>
#include "geometry/baffle.hpp"
#include "geometry/scene.hpp"

// Design spaces: for each baffle family a named, bounded parameter vector and
// its mapping to a geometry layout (docs/optimize.md). The optimizer searches
// the free parameters; everything else a family uses is fixed (given in the
// study or at the geometry defaults of docs/geometry.md).
//
// Units: vertical dimensions (heights, a shelf's or a free plate's level, a
// vertical free plate's length) are fractions of the filling depth D by
// default, so one study reads the same at another filling; with `heights:
// metres` (or `tank`, fractions of the tank height) they are steel in the
// tank, the same plate at every filling, which a study whose conditions vary
// the filling requires (docs/envelope.md). Horizontal dimensions (x, spacing,
// centre, widths, horizontal lengths) and thicknesses are metres.
namespace optimize {

// A bad study or design-space entry; what() is one line naming the field.
class StudyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a layout is checked against: the tank, the fluid depth that scales
// heights, the dx that decides what the resolution can represent, probes.
struct Context {
  double L = 1.2, H = 0.6, D = 0.18;
  double dx = 0.006, h_factor = 1.23;
  std::vector<geometry::ProbeDef> probes;
  // Plates thinner than this many particle spacings are run as stand-ins that
  // thick (ScenePlan), so every plate as run can be represented and the
  // thinnest-plate constraint is only the buildable one. 0: no stand-ins.
  int min_layers = 0;
};
Context context_of(const geometry::Scene& scene);

struct ParamDef {
  std::string name;
  bool depth_fraction = false;  // a vertical dimension, given as a fraction of D
  std::string meaning;
};

// The families of the issue, in a fixed order: vertical, T, horizontal,
// double_T, vertical_horizontal, double_vertical_horizontal,
// triple_vertical, plates.
const std::vector<std::string>& family_names();

// Every parameter a family instance uses. `plates` gives the orientation
// ("vertical" or "horizontal") of each plate of the plate-list family.
std::vector<ParamDef> family_params(const std::string& family, const std::vector<std::string>& plates = {});

// One free parameter: its bounds and the first start point, in its own units.
struct Param {
  std::string name;
  double lo = 0.0, hi = 1.0, start = 0.5;
};

enum class VerticalUnit { depth, metres, tank };
const char* to_string(VerticalUnit u);

struct DesignSpace {
  std::string family;
  VerticalUnit heights = VerticalUnit::depth;  // what a vertical dimension's number means
  std::vector<Param> free;                // the search vector, in this order
  std::map<std::string, double> fixed;    // parameters held at a given value
  std::string wall = "both";              // shelves of horizontal / vertical_horizontal families
  std::vector<std::string> plates;        // plate-list family: orientation of each plate
  std::vector<ParamDef> defs;             // family_params(family, plates)

  std::size_t size() const { return free.size(); }
  // Physical values from the normalised vector u in [0, 1]^n and back.
  std::vector<double> to_params(const std::vector<double>& u) const;
  std::vector<double> to_unit(const std::vector<double>& x) const;
};

// Build and check a design space (names belong to the family, bounds ordered,
// start inside, lengths positive). `where` prefixes messages ("design[1]").
DesignSpace make_space(const std::string& family, std::vector<Param> free, std::map<std::string, double> fixed,
                       const std::string& wall, const std::vector<std::string>& plates, const std::string& where);

// A layout: every dimension in metres (rounded to the micrometre, so a design
// has one text and one key), the scene's baffles, and the plates of each
// baffle as the geometry layer lays them out (geometry::lay_out).
struct Layout {
  std::string family;
  std::vector<std::pair<std::string, double>> params;  // the free parameters, own units
  std::vector<std::pair<std::string, double>> dims;    // every dimension used, metres
  std::vector<geometry::BaffleSpec> baffles;           // the scene's baffles
  // The baffles as a study file or the journal wrote them (a compared case,
  // a journalled design read back): the journal keeps that text. Not a
  // list: the text is written from `baffles`.
  YAML::Node written;
  std::vector<std::vector<geometry::Plate>> bodies;    // plates per baffle
  // Pairs (baffle, plate) joined by construction (a T's vertical and top plate):
  // exempt from the clearance between plates.
  std::vector<std::pair<std::pair<std::size_t, std::size_t>, std::pair<std::size_t, std::size_t>>> joined;
  std::string text() const;  // family and dims: the design's identity
};

Layout layout(const DesignSpace& space, const std::vector<double>& x, const Context& ctx);

// The tank without baffles (the reference every objective part is divided by).
Layout bare_layout();

// A layout given directly as a scene baffles list (the paper's designs), with
// its plates taken from the scene that holds it. Throws geometry::SceneError
// for a list that cannot be read.
Layout given_layout(const std::string& family, const YAML::Node& baffles, const geometry::Scene& parsed);

// Constraints, each c <= 0 when satisfied, in units that make them comparable:
// material by its budget, lengths by D. Every constraint that applies is
// present for every design of a space (a fixed vector for NLopt); one with
// nothing to measure (no pair of plates) is -1.
struct ConstraintSpec {
  double material_area = 0.0;     // m^2/m; 0 = no limit
  double material_length = 0.0;   // m; 0 = no limit
  double wall_clearance = 0.0;    // m between a plate and a side wall it is not attached to
  double roof_clearance = 0.0;    // m between the highest plate and the roof
  double bottom_clearance = 0.0;  // m under a plate that does not stand on the bottom
  double plate_clearance = 0.0;   // m between plates not joined by construction
  double probe_clearance = 0.0;   // m between a probe and any plate
  double min_thickness = 0.0;     // m: the thinnest plate that can be built
  double min_length = 0.0;        // m: the shortest plate that can be built
  double tolerance = 1e-6;        // a constraint value up to this counts as satisfied
};

struct ConstraintValue {
  std::string name;
  double value = 0.0;
  std::string detail;   // what sets the value, for the journal and messages
};

std::vector<ConstraintValue> constraints(const Layout& layout, const ConstraintSpec& spec, const Context& ctx);

// The most violated constraint above tolerance, or nullptr.
const ConstraintValue* worst_violation(const std::vector<ConstraintValue>& cs, double tolerance);

// Material of a layout (geometry::material over its plates).
struct MaterialUse {
  double area = 0.0, length = 0.0;
};
MaterialUse material_of(const Layout& layout);

}  // namespace optimize
