#pragma once
#include <stdexcept>

namespace geometry {

// An input file that cannot be used; what() is one line naming the file or
// the key. SceneError and the study files' errors derive from it, so a caller
// that only reports a bad input catches this one.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace geometry
