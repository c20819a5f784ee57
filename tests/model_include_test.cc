// load_model's includes and asset files: each taken relative to the file that holds it
// (MuJoCo 2.2 takes them relative to the top file), and the shipped models compiled to
// the same mjModel as MuJoCo compiles them itself.
#include <gtest/gtest.h>
#include <mujoco/mjxmacro.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "plugins/base/field_error.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/render/png_file.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using testing::model_path;

// a private temporary directory of MJCF files (CliTest's)
class ModelInclude : public testing::CliTest {
 protected:
  // a binary STL tetrahedron of 0.1 m edges (4 vertices, 4 faces)
  std::string write_stl(const std::string& relative) {
    const fs::path p = dir_ / relative;
    fs::create_directories(p.parent_path());
    const float v[4][3] = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}, {0, 0, 0.1f}};
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    std::ofstream f(p, std::ios::binary);
    const std::array<char, 80> header{};
    f.write(header.data(), header.size());
    const std::uint32_t n = 4;
    f.write(reinterpret_cast<const char*>(&n), sizeof n);
    for (const auto& face : faces) {
      const float normal[3] = {0, 0, 0};
      f.write(reinterpret_cast<const char*>(normal), sizeof normal);
      for (int i : face) f.write(reinterpret_cast<const char*>(v[i]), sizeof v[i]);
      const std::uint16_t attributes = 0;
      f.write(reinterpret_cast<const char*>(&attributes), sizeof attributes);
    }
    return p.string();
  }

  // a 2 x 2 red PNG
  std::string write_red_png(const std::string& relative) {
    const fs::path p = dir_ / relative;
    fs::create_directories(p.parent_path());
    const unsigned char rgb[12] = {255, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0};
    write_png(p.string(), 2, 2, rgb);
    return p.string();
  }

  // the one-line message load_model throws for `path`
  static std::string load_error(const std::string& path) {
    try {
      load_model(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " loaded";
    return "";
  }
};

const char* const kMaterials = R"(<mujoco>
  <asset>
    <material name="steel" rgba="0.6 0.6 0.65 1"/>
  </asset>
</mujoco>
)";

const char* const kRobot = R"(<mujoco model="robot">
  <include file="./common/materials.xml"/>
  <worldbody>
    <body name="link1">
      <joint name="q1" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 1" size="0.04" material="steel"/>
    </body>
  </worldbody>
</mujoco>
)";

const char* const kScenario = R"(<mujoco model="scenario">
  <include file="../dirA/robot.xml"/>
  <custom>
    <numeric name="run.duration" data="5"/>
  </custom>
</mujoco>
)";

TEST_F(ModelInclude, ScenarioElsewhereIncludesModelWithRelativeIncludes) {
  write("dirA/common/materials.xml", kMaterials);
  const std::string robot = write("dirA/robot.xml", kRobot);
  const std::string scenario = write("dirB/scenario.xml", kScenario);
  // MuJoCo alone looks for dirB/common/materials.xml
  std::array<char, 1024> error{};
  EXPECT_EQ(mj_loadXML(scenario.c_str(), nullptr, error.data(), int(error.size())), nullptr);

  for (const std::string& path : {robot, scenario}) {
    const ModelPtr m = load_model(path);
    EXPECT_EQ(m->nq, 1) << path;
    EXPECT_EQ(m->nmat, 1) << path;
    EXPECT_EQ(m->geom_matid[0], mj_name2id(m.get(), mjOBJ_MATERIAL, "steel")) << path;
  }
  const ModelPtr m = load_model(scenario);
  const int duration = mj_name2id(m.get(), mjOBJ_NUMERIC, "run.duration");
  ASSERT_GE(duration, 0);
  EXPECT_EQ(m->numeric_data[m->numeric_adr[duration]], 5);
}

TEST_F(ModelInclude, NestedIncludesTwoLevelsDeep) {
  // robot.xml -> parts/arm.xml -> ./hand/hand.xml (relative to parts/), in a body
  write("dirA/parts/hand/hand.xml", R"(<mujoco>
  <body name="hand" pos="0 0 1"><geom size="0.05" mass="0.5"/></body>
</mujoco>)");
  write("dirA/parts/arm.xml", R"(<mujoco>
  <body name="arm">
    <joint name="q1" type="hinge" axis="0 1 0"/>
    <geom type="capsule" fromto="0 0 0 0 0 1" size="0.04"/>
    <include file="./hand/hand.xml"/>
  </body>
</mujoco>)");
  write("dirA/robot.xml", R"(<mujoco>
  <worldbody><include file="parts/arm.xml"/></worldbody>
</mujoco>)");
  const std::string scenario = write("dirB/scenario.xml", kScenario);
  const ModelPtr m = load_model(scenario);
  const int hand = mj_name2id(m.get(), mjOBJ_BODY, "hand");
  ASSERT_GE(hand, 0);
  EXPECT_EQ(m->body_parentid[hand], mj_name2id(m.get(), mjOBJ_BODY, "arm"));
  EXPECT_DOUBLE_EQ(m->body_mass[hand], 0.5);
  EXPECT_DOUBLE_EQ(m->body_pos[3 * hand + 2], 1.0);
}

TEST_F(ModelInclude, MissingIncludeNamesBothFiles) {
  write("dirA/robot.xml", R"(<mujoco>
  <include file="./common/vis.xml"/>
</mujoco>)");
  const std::string scenario = write("dirB/scenario.xml", kScenario);
  const std::string robot = (dir_ / "dirA/robot.xml").string();
  EXPECT_EQ(load_error(scenario), "cannot load " + scenario + ": include ./common/vis.xml (from " +
                                      robot + "): no such file");
}

TEST_F(ModelInclude, IncludeCycleIsAnError) {
  const std::string a = write("a.xml", R"(<mujoco><include file="sub/b.xml"/></mujoco>)");
  const std::string b = write("sub/b.xml", R"(<mujoco><include file="../a.xml"/></mujoco>)");
  EXPECT_EQ(load_error(a), "cannot load " + a + ": include ../a.xml (from " + b +
                               "): include cycle " + a + " -> " + b + " -> " + a);
  const std::string self = write("self.xml", R"(<mujoco><include file="self.xml"/></mujoco>)");
  EXPECT_NE(load_error(self).find("include cycle " + self + " -> " + self), std::string::npos);
}

TEST_F(ModelInclude, AbsoluteIncludePathIsTakenAsItIs) {
  write("dirA/common/materials.xml", kMaterials);
  const std::string robot = write("dirA/robot.xml", kRobot);
  // MuJoCo 2.2 would open dirC/ + the absolute path
  const std::string scenario =
      write("dirC/scenario.xml", "<mujoco><include file=\"" + robot + "\"/></mujoco>");
  const ModelPtr m = load_model(scenario);
  EXPECT_EQ(m->nmat, 1);
  EXPECT_EQ(m->nq, 1);
}

// tinyxml2 names the line of the element left open
TEST_F(ModelInclude, MalformedFilesNameFileAndLine) {
  const std::string broken = write("dirA/common/materials.xml", R"(<mujoco>
  <asset>
    <material name="steel">
  </asset>
</mujoco>)");
  write("dirA/robot.xml", kRobot);
  const std::string scenario = write("dirB/scenario.xml", kScenario);
  const std::string e = load_error(scenario);
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_NE(
      e.find("include ./common/materials.xml (from " + (dir_ / "dirA/robot.xml").string() +
             "): " + broken + " line 3: XML_ERROR_MISMATCHED_ELEMENT, XMLElement name=material"),
      std::string::npos)
      << e;
  const std::string top = write("top.xml", "<mujoco>\n<worldbody>\n</mujoco>\n");
  EXPECT_NE(load_error(top).find("cannot load " + top + ": " + top + " line 2: "),
            std::string::npos)
      << load_error(top);
}

TEST_F(ModelInclude, IncludedRootMustBeMujoco) {
  write("part.xml", "<robot name='r'/>");
  const std::string top = write("top.xml", R"(<mujoco><include file="part.xml"/></mujoco>)");
  EXPECT_NE(load_error(top).find("the root element is <robot>, not <mujoco>"), std::string::npos);
}

TEST_F(ModelInclude, MissingTopFileKeepsItsMessage) {
  const std::string missing = (dir_ / "missing.xml").string();
  EXPECT_EQ(load_error(missing), "cannot load " + missing + ": no such file");
}

// MuJoCo's own message for `path`, folded as load_model folds it
std::string mujoco_error(const std::string& path) {
  std::array<char, 1024> error{};
  EXPECT_EQ(mj_loadXML(path.c_str(), nullptr, error.data(), int(error.size())), nullptr);
  std::string s = error.data();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) c = c == '\n' ? ';' : c;
  return s.rfind("Error: ", 0) == 0 ? s.substr(7) : s;
}

const char* const kRepeatedBody = R"(<mujoco>
  <worldbody>
    <body name="a">
      <geom size=".1"/>
    </body>
    <body name="a">
      <geom size=".1"/>
    </body>
  </worldbody>
</mujoco>
)";

TEST_F(ModelInclude, CompileErrorsNameTheLineTheyComeFrom) {
  // a file without includes: MuJoCo's message as it is (the second body, line 6)
  const std::string robot = write("dirA/robot.xml", kRepeatedBody);
  ASSERT_NE(mujoco_error(robot).find("line = 6"), std::string::npos);
  EXPECT_EQ(load_error(robot), "cannot load " + robot + ": " + mujoco_error(robot));
  // included: the line of the included file (MuJoCo 2.2 itself says line = 0)
  const std::string scenario = write("dirB/scenario.xml", kScenario);
  EXPECT_NE(load_error(scenario).find("line = 6 of " + robot), std::string::npos)
      << load_error(scenario);
  // a schema error in the top file keeps its line
  const std::string top =
      write("top.xml", "<mujoco>\n  <worldbody>\n    <foo/>\n  </worldbody>\n</mujoco>\n");
  EXPECT_EQ(load_error(top), "cannot load " + top + ": " + mujoco_error(top));
}

TEST_F(ModelInclude, MujocoTakesAbsoluteAssetPathsAsTheyAre) {
  // unlike includes, MuJoCo 2.2 opens an absolute asset path without its top directory
  const std::string stl = write_stl("elsewhere/tet.stl");
  const std::string png = write_red_png("elsewhere/red.png");
  const std::string top = write("dirA/robot.xml", "<mujoco><asset><mesh file=\"" + stl +
                                                      "\"/><texture name=\"red\" type=\"2d\" "
                                                      "file=\"" +
                                                      png + "\"/></asset></mujoco>");
  std::array<char, 1024> error{};
  ModelPtr m(mj_loadXML(top.c_str(), nullptr, error.data(), int(error.size())));
  ASSERT_TRUE(m) << error.data();
  EXPECT_EQ(m->nmesh, 1);
  EXPECT_EQ(m->ntex, 1);
  EXPECT_EQ(load_model(top)->nmeshvert, 4);
}

TEST_F(ModelInclude, AssetFilesKeepTheirMeaningWhenIncluded) {
  // meshdir/texturedir of robot.xml, relative to it; the assets in an included file
  write_stl("dirA/meshes/tet.stl");
  write_red_png("dirA/textures/red.png");
  write_red_png("dirA/meshes/ground.png");
  write("dirA/common/assets.xml", R"(<mujoco>
  <asset>
    <mesh file="tet.stl"/>
    <texture name="red" type="2d" file="red.png"/>
    <hfield name="ground" file="ground.png" size="1 1 0.1 0.1"/>
  </asset>
</mujoco>)");
  write("dirA/robot.xml", R"(<mujoco>
  <compiler meshdir="meshes" texturedir="textures/"/>
  <include file="common/assets.xml"/>
  <worldbody>
    <body><joint type="hinge"/><geom type="mesh" mesh="tet"/></body>
  </worldbody>
</mujoco>)");
  const std::string scenario = write("dirB/scenario.xml", kScenario);
  const ModelPtr m = load_model(scenario);
  EXPECT_EQ(m->nmesh, 1);
  EXPECT_EQ(m->nmeshvert, 4);
  EXPECT_EQ(m->ntex, 1);
  EXPECT_EQ(m->tex_width[0], 2);
  EXPECT_EQ(m->tex_rgb[0], 255);  // red
  EXPECT_EQ(m->tex_rgb[1], 0);
  EXPECT_EQ(m->nhfield, 1);
  EXPECT_EQ(m->hfield_nrow[0], 2);
}

TEST_F(ModelInclude, AssetFilesWithoutCompilerDirsAreRelativeToTheirFile) {
  write_stl("dirA/common/tet.stl");
  const std::string stl = write_stl("elsewhere/other.stl");
  write("dirA/common/assets.xml",
        "<mujoco><asset><mesh file=\"tet.stl\"/><mesh file=\"" + stl + "\"/></asset></mujoco>");
  write("dirA/robot.xml", R"(<mujoco>
  <include file="common/assets.xml"/>
  <worldbody><body><geom type="mesh" mesh="tet"/><geom type="mesh" mesh="other"/></body></worldbody>
</mujoco>)");
  const ModelPtr m = load_model(write("dirB/scenario.xml", kScenario));
  EXPECT_EQ(m->nmesh, 2);
  EXPECT_EQ(m->nmeshvert, 8);
  // a missing asset still fails, naming the path MuJoCo tried
  fs::remove(dir_ / "dirA/common/tet.stl");
  const std::string e = load_error((dir_ / "dirB/scenario.xml").string());
  EXPECT_NE(e.find((dir_ / "dirA/common/tet.stl").string()), std::string::npos) << e;
}

TEST_F(ModelInclude, StrippathKeepsOnlyFileNames) {
  write_stl("dirA/meshes/tet.stl");
  write("dirA/robot.xml", R"(<mujoco>
  <compiler meshdir="meshes" strippath="true"/>
  <asset><mesh file="made/on/another/machine/tet.stl"/></asset>
  <worldbody><body><geom type="mesh" mesh="tet"/></body></worldbody>
</mujoco>)");
  EXPECT_EQ(load_model(write("dirB/scenario.xml", kScenario))->nmeshvert, 4);
}

// two models alike: sizes, options, visual and statistic, every array byte for byte
void expect_same_model(const mjModel* a, const mjModel* b, const std::string& label) {
#define X(name) ASSERT_EQ(a->name, b->name) << label << ": " #name;
  MJMODEL_INTS
#undef X
#define X(type, name) EXPECT_EQ(a->opt.name, b->opt.name) << label << ": opt." #name;
  MJOPTION_SCALARS
#undef X
#define X(name, n) \
  for (int i = 0; i < n; ++i) EXPECT_EQ(a->opt.name[i], b->opt.name[i]) << label << ": " #name;
  MJOPTION_VECTORS
#undef X
  EXPECT_EQ(std::memcmp(&a->vis, &b->vis, sizeof(mjVisual)), 0) << label << ": vis";
  EXPECT_EQ(std::memcmp(&a->stat, &b->stat, sizeof(mjStatistic)), 0) << label << ": stat";
  MJMODEL_POINTERS_PREAMBLE(a)
#define X(type, name, nr, nc)                                                            \
  EXPECT_EQ(std::memcmp(a->name, b->name, sizeof(type) * size_t(a->nr) * size_t(nc)), 0) \
      << label << ": " #name;
  MJMODEL_POINTERS
#undef X
}

TEST(ShippedModels, CompileToTheSameModelAsMujocoCompilesThem) {
  std::vector<fs::path> files;
  for (const char* folder : {"", "scenarios"}) {
    for (const auto& f : fs::directory_iterator(model_path(folder))) {
      if (f.path().extension() == ".xml") files.push_back(f.path());
    }
  }
  ASSERT_GE(files.size(), 18u);  // 4 robots, 14 scenarios
  for (const fs::path& file : files) {
    std::array<char, 1024> error{};
    const ModelPtr direct(mj_loadXML(file.c_str(), nullptr, error.data(), int(error.size())));
    ASSERT_TRUE(direct) << file << ": " << error.data();
    const ModelPtr loaded = load_model(file.string());
    expect_same_model(direct.get(), loaded.get(), file.string());
  }
}

// MuJoCo's error handler throws: the exception unwinds through MuJoCo's C frames (here
// mj_stackAlloc, which calls mju_error), and the library goes on with a fresh mjData
TEST(MujocoErrors, AnErrorRaisedInsideMuJoCoIsAnException) {
  ModelPtr m = load_model(model_path("gymnast-grm1.xml"));
  DataPtr d = make_data(m.get());
  try {
    mj_stackAlloc(d.get(), 1 << 30);
    FAIL() << "MuJoCo allocated 8 GiB on its stack";
  } catch (const MujocoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("mujoco error: ", 0), 0u) << e.what();
  }
  DataPtr fresh = make_data(m.get());
  mj_step(m.get(), fresh.get());
  EXPECT_GT(fresh->time, 0);
}

// a model file that is not there is a FileError with ENOENT (FileNotFoundError in Python)
TEST(MujocoErrors, AMissingModelIsAFileErrorOfItsOwn) {
  try {
    load_model("no/such/model.xml");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_EQ(e.error_code(), ENOENT);
    EXPECT_STREQ(e.what(), "cannot load no/such/model.xml: no such file");
  }
}

}  // namespace
}  // namespace gymsim
