#pragma once
#include <stdexcept>

namespace shearcell {

// Bad input from the user (config, CSV, command line, run directory): one message that
// names the file, key and rule; exit status 2; nothing written.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace shearcell
