// --plot: the matplotlib scripts under scripts/ (Debian's python3-matplotlib),
// run on the files a command wrote. The folder is the source tree's scripts/
// unless EVA_SCRIPTS_DIR names another.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace eva::cli {

// --plot-mode xy|xz|yz|auto (evo's names): the plane of the top views; auto
// (default) the two axes along which the data extends most.
void AddPlotModeOption(CLI::App* app, std::string* mode);

// Runs `python3 SCRIPTS/script args...`; returns false (after a warning on
// stderr) when it fails, so that a missing matplotlib does not hide results
// that were written.
bool RunPlotScript(const std::string& script, const std::vector<std::string>& args);

}  // namespace eva::cli
