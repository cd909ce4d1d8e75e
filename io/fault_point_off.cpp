// The shipped binary: the write paths' fault points do nothing.
#include "fault_point.hpp"

namespace shearcell {

void fault_point(const char* /*where*/) {}

}  // namespace shearcell
