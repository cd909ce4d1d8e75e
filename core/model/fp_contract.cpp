#include "fp_contract.hpp"

namespace shearcell {

#if defined(__x86_64__)
__attribute__((target("fma"))) double product_plus(double a, double b, double c) {
  return a * b + c;
}
bool can_fuse() {
  return __builtin_cpu_supports("fma");
}
#else
double product_plus(double a, double b, double c) {
  return a * b + c;
}
bool can_fuse() {
#if defined(__aarch64__)
  return true;
#else
  return false;
#endif
}
#endif

}  // namespace shearcell
