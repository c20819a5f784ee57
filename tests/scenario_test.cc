// Scenario parameters: custom entries, keyframe, overrides and their checks.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "plugins/scenario/scenario.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;

TEST(Scenario, ReadsKeyframeAndCustomEntries) {
  const Scenario s = load_scenario(model_path("scenarios/free-grm1-case1.xml"));
  EXPECT_EQ(s.name, "free-grm1-case1");
  EXPECT_EQ(s.params.text("controller"), "none");
  EXPECT_DOUBLE_EQ(s.params.number("run.duration"), 20);
  EXPECT_DOUBLE_EQ(s.initial_qpos()[0], -M_PI);
  EXPECT_DOUBLE_EQ(s.initial_qvel()[2], 4.383);
  EXPECT_EQ(s.chain.n, 3);
  const Section sec = s.section();
  EXPECT_EQ(sec.joint, 0);
  EXPECT_DOUBLE_EQ(sec.level, -M_PI);  // the handstand of a gymnast-convention robot
  EXPECT_EQ(sec.direction, 1);
}

TEST(Scenario, OverridesReplaceValuesAndComponents) {
  const Scenario s = load_scenario(model_path("scenarios/free-grm1-case1.xml"),
                                   {"initial.qvel.1=0.5", "run.duration=3", "section.level=0"});
  EXPECT_DOUBLE_EQ(s.initial_qvel()[1], 0.5);
  EXPECT_DOUBLE_EQ(s.initial_qvel()[0], 7.483);
  EXPECT_DOUBLE_EQ(s.params.number("run.duration"), 3);
  EXPECT_DOUBLE_EQ(s.section().level, 0);
}

TEST(Scenario, BadOverridesThrow) {
  const std::string path = model_path("scenarios/free-grm1-case1.xml");
  EXPECT_THROW(load_scenario(path, {"nope=1"}), std::invalid_argument);
  EXPECT_THROW(load_scenario(path, {"initial.qvel=1,2"}), std::invalid_argument);
  EXPECT_THROW(load_scenario(path, {"initial.qvel.3=1"}), std::invalid_argument);
  EXPECT_THROW(load_scenario(path, {"run.duration=inf"}), std::invalid_argument);
  EXPECT_THROW(load_scenario(path, {"section.joint=3"}), std::invalid_argument);
  EXPECT_THROW(load_scenario(path, {"controller=magic"}), std::invalid_argument);
  EXPECT_THROW(load_scenario(path, {"=1"}), std::invalid_argument);
}

TEST(Scenario, ARobotWithoutKeyframeStartsAtItsReferencePose) {
  const Scenario s = load_scenario(model_path("acrobot.xml"));
  EXPECT_EQ(s.initial_qpos().size(), 2);
  EXPECT_EQ(s.initial_qpos().norm(), 0.0);
  EXPECT_EQ(s.initial_qvel().norm(), 0.0);
  EXPECT_EQ(s.chain.convention, Convention::chain);
}

// docs/parameters.md's table is the library's own (gymsim parameters --markdown), so the
// reference cannot fall behind the code nor say what the code does not do
TEST(Scenario, ParameterTableIsDocsParametersMd) {
  std::ifstream f(std::string(GYMSIM_MODELS_DIR) + "/../docs/parameters.md");
  ASSERT_TRUE(f) << "docs/parameters.md is missing";
  std::stringstream text;
  text << f.rdbuf();
  const std::string begin = "<!-- generated: gymsim parameters --markdown -->\n";
  const std::string end = "<!-- end generated -->";
  const size_t a = text.str().find(begin), b = text.str().find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(text.str().substr(a + begin.size(), b - a - begin.size()), parameter_table_markdown())
      << "run gymsim parameters --markdown and put its table into docs/parameters.md";
  for (const ParameterSpec& spec : parameter_table().specs)
    EXPECT_NE(text.str().find("| `" + spec.name + "` |"), std::string::npos) << spec.name;
}

}  // namespace
}  // namespace gymsim
