// Test builds only (`shearcell_faults`): SHEARCELL_FAULT=POINT:N pauses the process at the
// N-th passage of the fault point POINT (io/fault_point.hpp), after writing the file named by
// SHEARCELL_FAULT_MARKER (its content: POINT, N and the pid), until it is killed.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "fault_point.hpp"

namespace shearcell {

void fault_point(const char* where) {
  static const char* spec = std::getenv("SHEARCELL_FAULT");
  static long passages = 0;
  if (!spec) return;
  const char* colon = std::strrchr(spec, ':');
  if (!colon || std::strncmp(spec, where, static_cast<std::size_t>(colon - spec)) != 0 ||
      std::strlen(where) != static_cast<std::size_t>(colon - spec))
    return;
  if (++passages != std::atol(colon + 1)) return;
  if (const char* marker = std::getenv("SHEARCELL_FAULT_MARKER")) {
    const std::string tmp = std::string(marker) + ".tmp";
    if (FILE* f = std::fopen(tmp.c_str(), "w")) {
      std::fprintf(f, "%s %ld %d\n", where, passages, static_cast<int>(::getpid()));
      std::fclose(f);
      std::rename(tmp.c_str(), marker);
    }
  }
  for (;;) ::pause();
}

}  // namespace shearcell
