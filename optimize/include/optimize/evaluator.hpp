#pragma once
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>
#include "optimize/design_space.hpp"
#include "optimize/objective.hpp"

// What the optimizer asks of an objective: the loop is generic, so tests use
// an analytic evaluator and production the SPH one (sph_evaluator.hpp).
namespace optimize {

// Search: the coarse dx the optimizer explores at. Fine: the re-runs of the
// best designs (multi-fidelity, docs/optimize.md).
enum class Fidelity { search, fine };
const char* to_string(Fidelity f);

// A design the evaluator cannot run (the scene refuses its layout). Thrown by
// resolve(), before any solver time is spent.
class InvalidDesign : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What became of an evaluation. invalid: refused before any run (a
// constraint, or a scene the geometry layer refuses); unstable: the run
// stopped; failed: it threw or measured a non-finite quantity.
enum class Status { ok, unstable, failed, invalid };
const char* to_string(Status status);
// Throws std::invalid_argument for text that names no status.
Status parse_status(const std::string& text);

struct Outcome {
  Status status = Status::ok;
  std::string reason;               // one line when not ok
  Parts parts;                      // measured quantities, "EXCITATION/QUANTITY"
  // An ensemble (docs/ensembles.md): each member's own parts, in replica
  // order; parts is then their mean. Empty for a single run.
  std::vector<Parts> member_parts;
  double seconds = 0.0;             // solver wall time
  std::vector<std::string> scene_hashes;
  std::vector<std::string> notes;   // e.g. a quantity with no impact peak, measured by its maximum
  std::optional<long> guarded;      // particles the solid guard moved (docs/solver.md), all excitations; when known
};

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // The identity of what evaluate() computes for this layout at this
  // fidelity: equal keys give equal outcomes, so one run serves every layout
  // with its key (the SPH evaluator returns the resolved scenes' hash). Cheap,
  // no solver time. Throws InvalidDesign.
  virtual std::string resolve(const Layout& layout, Fidelity f) = 0;
  // The expensive part. An unstable or failed run is an Outcome with that
  // status, not an exception.
  virtual Outcome evaluate(const Layout& layout, Fidelity f) = 0;
  // Cost of one evaluation at f relative to one at search fidelity, for the
  // time-left estimate.
  virtual double relative_cost(Fidelity f) const { return f == Fidelity::search ? 1.0 : 1.0; }
};

}  // namespace optimize
