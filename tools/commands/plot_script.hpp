#pragma once
// Run a plot script of tools/plots/ with /usr/bin/python3 (Debian's numpy, matplotlib, h5py),
// without a shell; HDF5_PLUGIN_PATH is set to the build's zstd plugin for h5py.
#include <string>
#include <vector>

namespace shearcell {

// Exit status of the script (-1 when it could not be started or died by a signal).
int run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace shearcell
