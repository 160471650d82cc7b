#include "eva/map/scenario.h"

#include <gtest/gtest.h>

#include <fstream>

#include "eva/common/error.h"
#include "test_util.h"

namespace eva {
namespace {

std::string ErrorOf(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/s.yaml";
  std::ofstream(path) << text;
  try {
    ReadScenario(path);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an error for:\n" << text;
  return "";
}

TEST(ScenarioTest, WrittenYamlReadsBackTheSame) {
  Scenario s;
  s.name = "gate-s3";
  s.map = "gate.pcd";
  s.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-20, -2.5, 0), Eigen::Vector3d(20, 2.5, 3));
  s.resolution_m = 0.1;
  s.start_m = {-19, 0, 1};
  s.goal_m = {19, 0.125, 1};
  s.generator["kind"] = "gate";
  const std::string path = test::ScratchDir("scenario_rt") + "/s.yaml";
  std::ofstream(path) << ScenarioToYaml(s);
  const Scenario r = ReadScenario(path);
  EXPECT_EQ(r.name, s.name);
  EXPECT_EQ(r.map, s.map);
  EXPECT_TRUE(r.bounds->isApprox(*s.bounds));
  EXPECT_EQ(*r.resolution_m, 0.1);
  EXPECT_EQ(r.goal_m, s.goal_m);
  EXPECT_EQ(r.generator.at("kind"), "gate");
  EXPECT_EQ(r.MapPath(), (std::filesystem::path(path).parent_path() / "gate.pcd").string());
}

TEST(ScenarioTest, ErrorsNameTheFieldAndLine) {
  const std::string dir = test::ScratchDir("scenario_bad");
  EXPECT_NE(ErrorOf(dir, "start: [0, 0, 0]\ngoal: [1, 1, 1]\n").find("missing field 'map'"),
            std::string::npos);
  const std::string nan = ErrorOf(dir, "map: m.pcd\nstart: [0, .nan, 0]\ngoal: [1, 1, 1]\n");
  EXPECT_NE(nan.find("'start'"), std::string::npos) << nan;
  EXPECT_NE(nan.find("finite"), std::string::npos) << nan;
  const std::string two = ErrorOf(dir, "map: m.pcd\nstart: [0, 0, 0]\ngoal: [1, 1]\n");
  EXPECT_NE(two.find("'goal' (line 3)"), std::string::npos) << two;
  const std::string word =
      ErrorOf(dir, "map: m.pcd\nstart: [0, 0, 0]\ngoal: [1, 1, 1]\nresolution: fine\n");
  EXPECT_NE(word.find("'resolution' (line 4) must be a number"), std::string::npos) << word;
  EXPECT_NE(ErrorOf(dir, "map: m.pcd\nstart: [0, 0, 0]\ngoal: [1, 1, 1]\nresolution: -0.1\n")
                .find("positive"),
            std::string::npos);
  EXPECT_NE(ErrorOf(dir,
                    "map: m.pcd\nstart: [0, 0, 0]\ngoal: [1, 1, 1]\n"
                    "bounds: {min: [0, 0, 0], max: [1, 0, 1]}\n")
                .find("no volume along y"),
            std::string::npos);
  EXPECT_NE(ErrorOf(dir, "map: [unclosed\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(ErrorOf(dir, "- a\n- b\n").find("mapping"), std::string::npos);
}

}  // namespace
}  // namespace eva

namespace eva {
namespace {

// Found by the fuzzer (tests/fuzz/regressions/yaml): a scalar where the
// bounds mapping belongs made yaml-cpp throw out of the reader.
TEST(ScenarioTest, AScalarWhereAMappingBelongsIsAnError) {
  const std::string dir = test::ScratchDir("scenario_scalar_bounds");
  std::ofstream(dir + "/s.yaml") << "map: forest.pcd\nbounds: res).\nstart: [0, 0, 1]\n"
                                    "goal: [1, 0, 1]\n";
  try {
    ReadScenario(dir + "/s.yaml");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/s.yaml:2: expected a mapping with the field 'min'");
  }
}

}  // namespace
}  // namespace eva
