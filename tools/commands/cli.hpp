#pragma once
// The `shearcell` command line (SPEC.md §5), callable in-process so tests can check exit
// statuses and outputs without spawning the binary.
#include <string>
#include <vector>

namespace shearcell {

// Exit status: 0 success, 1 a failed check, 2 bad input or usage, 3 instability.
int cli_main(const std::vector<std::string>& args);

}  // namespace shearcell
