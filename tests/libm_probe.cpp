// Which code path glibc's libm takes on this processor, seen by its bits: exp, log, sin,
// cos, pow and atan2 over 200,000 inputs, their results' bits hashed (FNV-1a). Run with and
// without GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,... (tests/check_same_bits.sh): when
// the two hashes differ, the tunable switched the libm's path, so a run that gives the
// reference hashes under both does not depend on it. The engine itself never calls the
// libm on a path that reaches the state (core/model/elementary.cpp).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

int main() {
  std::uint64_t h = 1469598103934665603ull;
  const auto add = [&h](double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int k = 0; k < 8; ++k) h = (h ^ ((bits >> (8 * k)) & 0xFF)) * 1099511628211ull;
  };
  for (int i = 1; i <= 200000; ++i) {
    const double x = 0.000731 * i - 40.0, y = 1.0 + 1e-5 * i;
    add(std::exp(x / 4));
    add(std::log(y));
    add(std::sin(x));
    add(std::cos(x));
    add(std::pow(y, x / 7));
    add(std::atan2(x, y));
  }
  std::printf("%016llx\n", static_cast<unsigned long long>(h));
  return 0;
}
