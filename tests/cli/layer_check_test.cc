// scripts/check_layers.py on eva's tree (clean) and on small trees with an
// include that crosses a layer upwards or reaches another layer's internal
// header (each must be reported with its file and line, and exit 1).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"

namespace eva {
namespace {

using test::CommandResult;
using test::RunCommand;
using test::ScratchDir;
using test::SourcePath;

CommandResult CheckLayers(const std::string& root) {
  return RunCommand(
      root, "/usr/bin/python3 '" + SourcePath("scripts/check_layers.py") + "' '" + root + "'");
}

// A tree holding one file, `relative`, with `text`.
std::string TreeWith(const std::string& name, const std::string& relative,
                     const std::string& text) {
  const std::string root = ScratchDir("layers_" + name);
  const std::filesystem::path file = std::filesystem::path(root) / relative;
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return root;
}

TEST(LayerCheckTest, EvasTreeIncludesOnlyDownwards) {
  const CommandResult r = CheckLayers(SourcePath(""));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find(" 0 include(s)"), std::string::npos) << r.err;
}

TEST(LayerCheckTest, AnUpwardIncludeFails) {
  const std::string root = TreeWith("upward", "lib/map/probe.cc",
                                    "#include \"eva/map/esdf.h\"\n#include \"eva/common/error.h\"\n"
                                    "\n#include \"eva/sim/flight.h\"\n");
  const CommandResult r = CheckLayers(root);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("lib/map/probe.cc:4: layer 'map' includes \"eva/sim/flight.h\" of layer "
                       "'sim', which is above it"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

TEST(LayerCheckTest, APublicHeaderIncludingUpwardsFails) {
  const CommandResult r = CheckLayers(TreeWith("header", "lib/log/include/eva/log/probe.h",
                                               "#include \"eva/plan/jerk_bspline.h\"\n"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("lib/log/include/eva/log/probe.h:1: layer 'log' includes"),
            std::string::npos)
      << r.out;
}

TEST(LayerCheckTest, AnotherLayersInternalHeaderFails) {
  CommandResult r =
      CheckLayers(TreeWith("internal", "lib/sim/probe.cc", "#include \"plan/mpcc_objective.h\"\n"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("lib/sim/probe.cc:1: layer 'sim' includes \"plan/mpcc_objective.h\", an "
                       "internal header of layer 'plan'"),
            std::string::npos)
      << r.out;
  r = CheckLayers(TreeWith("cli_internal", "cli/probe.cc", "#include \"log/mcap.h\"\n"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("cli/probe.cc:1: the CLI includes \"log/mcap.h\""), std::string::npos)
      << r.out;
  // So does the Python module.
  r = CheckLayers(
      TreeWith("python_internal", "python/probe.cc", "#include \"map/esdf_cache.h\"\n"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("python/probe.cc:1: the Python module includes \"map/esdf_cache.h\""),
            std::string::npos)
      << r.out;
  // Its own internal headers, and every public header from the CLI, are fine.
  EXPECT_EQ(CheckLayers(TreeWith("own", "lib/plan/probe.cc", "#include \"mpcc_objective.h\"\n"))
                .exit_code,
            0);
  EXPECT_EQ(CheckLayers(TreeWith("cli_public", "cli/probe.cc", "#include \"eva/eval/suite.h\"\n"))
                .exit_code,
            0);
}

TEST(LayerCheckTest, AFolderOfNoLayerFails) {
  const CommandResult r =
      CheckLayers(TreeWith("unknown", "lib/gui/window.cc", "#include \"eva/eval/suite.h\"\n"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("folder of no known layer 'gui'"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace eva
