#include "plots.h"

#include <sys/wait.h>

#include <cstdlib>
#include <iostream>

#include "eva/common/shell_quote.h"

namespace eva::cli {

void AddPlotModeOption(CLI::App* app, std::string* mode) {
  app->add_option("--plot-mode", *mode,
                  "Plane of the top views: xy, xz, yz, or auto (the two axes of largest extent)")
      ->check(CLI::IsMember({"auto", "xy", "xz", "yz"}))
      ->capture_default_str();
}

bool RunPlotScript(const std::string& script, const std::vector<std::string>& args) {
  const char* dir = std::getenv("EVA_SCRIPTS_DIR");
  // Debian's interpreter (python3-matplotlib), else whatever python3 is first.
  const std::string python =
      std::system("test -x /usr/bin/python3") == 0 ? "/usr/bin/python3" : "python3";
  std::vector<std::string> words = {
      python, std::string(dir != nullptr ? dir : EVA_SCRIPTS_DIR) + "/" + script};
  words.insert(words.end(), args.begin(), args.end());
  const std::string command = ShellCommand(words);
  const int status = std::system(command.c_str());
  if (status != 0) {
    std::cerr << "eva: warning: plotting failed (" << script
              << "); the results are written, the plots are not\n";
    return false;
  }
  return true;
}

}  // namespace eva::cli
