// The names of fidelities and statuses, as the journal and the outputs write them.
#include "optimize/evaluator.hpp"

#include <fmt/format.h>

namespace optimize {

const char* to_string(Fidelity f) { return f == Fidelity::search ? "search" : "fine"; }

const char* to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::unstable: return "unstable";
    case Status::failed: return "failed";
    case Status::invalid: return "invalid";
  }
  return "?";
}

Status parse_status(const std::string& text) {
  for (Status s : {Status::ok, Status::unstable, Status::failed, Status::invalid})
    if (text == to_string(s)) return s;
  throw std::invalid_argument(fmt::format("unknown evaluation status '{}'", text));
}

}  // namespace optimize
