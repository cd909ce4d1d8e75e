#include "plot_script.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>

extern char** environ;

namespace shearcell {

int run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  std::vector<std::string> argv_s = {"/usr/bin/python3",
                                     std::string(SHEARCELL_TOOLS_DIR) + "/plots/" + script};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  if (!std::getenv("HDF5_PLUGIN_PATH")) setenv("HDF5_PLUGIN_PATH", SHEARCELL_PLUGIN_DIR, 0);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace shearcell
