// The one exception type the engine throws. Messages always name the file (when
// there is one), the place in it and the problem, so the user can act on them.
#pragma once

#include <stdexcept>
#include <string>

namespace panopose {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace panopose
