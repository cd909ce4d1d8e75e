#pragma once
#include <stdexcept>
#include <string>

namespace shearcell {

// A scene that cannot be built as asked (too many disks, bad particle list, ...):
// bad input, reported to the user with exit status 2.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace shearcell
