// model.<body>.mass, .com and .inertia: a model with them set is the model whose XML says those
// numbers (mass matrix, bias forces and MuJoCo's derived constants), they replace and never
// accumulate, a sweep over them gives the runs --set gives, and bad values are one-line errors.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>
#include <random>

#include "plugins/batch/sweep.h"
#include "plugins/scenario/scenario_run.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using testing::model_path;
using testing::slurp;

// `xml` with the attribute `attr` of the <inertial> of body `body` set to `value`
std::string edit(std::string xml, const std::string& body, const std::string& attr,
                 const std::string& value) {
  const size_t b = xml.find("<body name=\"" + body + "\"");
  const size_t i = xml.find("<inertial", b);
  const size_t a = xml.find(attr + "=\"", i) + attr.size() + 2;
  EXPECT_TRUE(b != std::string::npos && i != std::string::npos && a < xml.find("/>", i)) << body;
  xml.replace(a, xml.find('"', a) - a, value);
  return xml;
}

void expect_near(const mjtNum* a, const mjtNum* b, int n, double tol, const std::string& what) {
  double scale = 0;
  for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(b[i]));
  for (int i = 0; i < n; ++i) EXPECT_LE(std::abs(a[i] - b[i]), tol * scale) << what << " " << i;
}

// the same mass matrix and bias forces at random states, and the same derived constants
void expect_same_dynamics(const mjModel* a, const mjModel* b) {
  ASSERT_EQ(a->nv, b->nv);
  const int nv = a->nv;
  expect_near(a->body_mass, b->body_mass, a->nbody, 0, "body_mass");
  expect_near(a->body_subtreemass, b->body_subtreemass, a->nbody, 1e-12, "body_subtreemass");
  expect_near(a->dof_M0, b->dof_M0, nv, 1e-12, "dof_M0");
  expect_near(a->dof_invweight0, b->dof_invweight0, nv, 1e-12, "dof_invweight0");
  expect_near(a->body_invweight0, b->body_invweight0, 2 * a->nbody, 1e-12, "body_invweight0");
  expect_near(a->actuator_acc0, b->actuator_acc0, a->nu, 1e-12, "actuator_acc0");
  for (int i = 0; i < a->nbody; ++i) EXPECT_EQ(a->body_sameframe[i], b->body_sameframe[i]) << i;
  for (int i = 0; i < a->ngeom; ++i) EXPECT_EQ(a->geom_sameframe[i], b->geom_sameframe[i]) << i;
  for (int i = 0; i < a->nsite; ++i) EXPECT_EQ(a->site_sameframe[i], b->site_sameframe[i]) << i;
  EXPECT_NEAR(a->stat.meanmass, b->stat.meanmass, 1e-12 * b->stat.meanmass);
  EXPECT_NEAR(a->stat.meaninertia, b->stat.meaninertia, 1e-12 * b->stat.meaninertia);
  EXPECT_NEAR(a->stat.meansize, b->stat.meansize, 1e-12 * b->stat.meansize);
  EXPECT_NEAR(a->stat.extent, b->stat.extent, 1e-12 * b->stat.extent);
  DataPtr da = make_data(a), db = make_data(b);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-10, 10);
  std::vector<mjtNum> Ma(nv * nv), Mb(nv * nv);
  for (int k = 0; k < 100; ++k) {
    for (int i = 0; i < nv; ++i) {
      da->qpos[i] = db->qpos[i] = angle(rng);
      da->qvel[i] = db->qvel[i] = rate(rng);
    }
    mj_forward(a, da.get());
    mj_forward(b, db.get());
    mj_fullM(a, Ma.data(), da->qM);
    mj_fullM(b, Mb.data(), db->qM);
    expect_near(Ma.data(), Mb.data(), nv * nv, 1e-12, fmt::format("M at state {}", k));
    expect_near(da->qfrc_bias, db->qfrc_bias, nv, 1e-12, fmt::format("bias at state {}", k));
    expect_near(da->geom_xpos, db->geom_xpos, 3 * a->ngeom, 1e-12, "geom_xpos");
    expect_near(da->site_xpos, db->site_xpos, 3 * a->nsite, 1e-12, "site_xpos");
  }
}

struct Edit {
  std::string body, attr, value;
};

// the robot file with `overrides` against its text with `edits`
void expect_overrides_are_edits(const std::string& robot, const std::vector<std::string>& overrides,
                                const std::vector<Edit>& edits) {
  Scenario s = load_robot(robot);
  apply_overrides(s, overrides);
  std::string xml = slurp(robot);
  for (const Edit& e : edits) xml = edit(xml, e.body, e.attr, e.value);
  const ModelPtr edited = load_model_from_string(xml, "edited");
  SCOPED_TRACE(fmt::format("{}", fmt::join(overrides, " ")));
  expect_same_dynamics(s.model.get(), edited.get());
  const ChainInfo chain = inspect_chain(edited.get());
  EXPECT_DOUBLE_EQ(s.chain.total_mass, chain.total_mass);
  EXPECT_DOUBLE_EQ(s.chain.reach, chain.reach);
}

TEST(ModelParameters, MassComAndInertiaAreTheEditedModel) {
  const std::string grm1 = model_path("gymnast-grm1.xml");
  expect_overrides_are_edits(grm1, {"model.link2.mass=40"}, {{"link2", "mass", "40"}});
  expect_overrides_are_edits(grm1, {"model.link2.com=0.01,0.02,-0.3"},
                             {{"link2", "pos", "0.01 0.02 -0.3"}});
  expect_overrides_are_edits(grm1, {"model.link2.inertia=1.5,1.9,2.1"},
                             {{"link2", "diaginertia", "1.5 1.9 2.1"}});
  expect_overrides_are_edits(
      grm1, {"model.link1.mass=7", "model.link3.com.2=-0.4", "model.link3.inertia.1=1.7"},
      {{"link1", "mass", "7"},
       {"link3", "pos", "0 0 -0.4"},
       {"link3", "diaginertia", "1.56 1.7 1.56"}});
}

// a centre of mass moved off the body's origin, a geom and a site that sat at the old centre of
// mass, and a statistic the file gave itself: as the compiler has them
TEST(ModelParameters, FramesAndGivenStatisticsFollowAsTheCompilerHasThem) {
  const testing::TempDir dir;
  const std::string robot = (dir / "two.xml").string();
  std::ofstream(robot) << R"(<mujoco><option timestep="0.001" integrator="RK4"/>
  <statistic extent="7"/>
  <default><geom contype="0" conaffinity="0"/><joint axis="0 -1 0"/></default>
  <worldbody><body name="a"><joint name="q1"/>
    <inertial pos="0 0 0" mass="2" diaginertia="0.1 0.1 0.1"/><geom type="sphere" size="0.05"/>
    <body name="b" pos="0 0 -1"><joint name="q2"/>
      <inertial pos="0 0 -0.5" mass="1" diaginertia="0.1 0.1 0.1"/>
      <geom type="sphere" pos="0 0 -0.5" size="0.05"/><site pos="0 0 -0.5"/>
    </body></body></worldbody>
  <actuator><motor joint="q2"/></actuator></mujoco>)";
  expect_overrides_are_edits(robot, {"model.a.com=0,0,-0.2", "model.b.com.2=-0.45"},
                             {{"a", "pos", "0 0 -0.2"}, {"b", "pos", "0 0 -0.45"}});
  Scenario s = load_robot(robot);
  EXPECT_EQ(s.model->body_sameframe[1], 1);
  EXPECT_EQ(s.model->geom_sameframe[1], 2);
  apply_overrides(s, {"model.a.com=0,0,-0.2", "model.b.com.2=-0.45"});
  EXPECT_EQ(s.model->body_sameframe[1], 0);
  EXPECT_EQ(s.model->geom_sameframe[1], 0);
  EXPECT_EQ(s.model->stat.extent, 7);
}

// a later value replaces an earlier one on the model as loaded; a copy changes on its own
TEST(ModelParameters, ValuesReplaceAndNeverAccumulate) {
  const Scenario loaded = load_scenario(model_path("scenarios/free-grm1-case1.xml"));
  Scenario s = loaded.copy();
  apply_overrides(s, {"model.link2.mass=40", "model.link2.com.2=-0.3"});
  EXPECT_EQ(s.model->body_mass[2], 40);
  EXPECT_DOUBLE_EQ(s.chain.total_mass, 6.06 + 40 + 20.7);
  apply_overrides(s, {"model.link2.mass=33.4", "model.link2.com.2=-0.245"});
  expect_same_dynamics(s.model.get(), loaded.model.get());
  EXPECT_DOUBLE_EQ(s.chain.total_mass, loaded.chain.total_mass);
  Scenario other = s.copy();
  apply_overrides(other, {"model.link3.mass=25"});
  EXPECT_EQ(other.model->body_mass[3], 25);
  EXPECT_EQ(s.model->body_mass[3], 20.7);
  EXPECT_EQ(other.model->body_mass[2], 33.4);
}

TEST(ModelParameters, ScenarioEntriesAndSettings) {
  const testing::TempDir dir;
  const std::string file = (dir / "s.xml").string();
  std::ofstream(file) << "<mujoco><include file=\"" << model_path("gymnast-grm1.xml") << "\"/>"
                      << R"(<custom><numeric name="model.link2.mass" data="40"/>
    <text name="model.link3.inertia" data="1.5,1.6,1.7"/>
    <numeric name="model.link2.com.2" data="-0.3"/></custom></mujoco>)";
  const Scenario entries = load_scenario(file);
  const Scenario sets = load_scenario(
      model_path("gymnast-grm1.xml"),
      {"model.link2.mass=40", "model.link3.inertia=1.5,1.6,1.7", "model.link2.com.2=-0.3"});
  expect_same_dynamics(entries.model.get(), sets.model.get());
  const nlohmann::json settings = entries.params.effective();
  EXPECT_EQ(settings["model.link2.mass"], 40);
  EXPECT_EQ(settings["model.link2.com"], nlohmann::json({0, 0, -0.3}));
  EXPECT_EQ(settings["model.link3.inertia"], nlohmann::json({1.5, 1.6, 1.7}));
  EXPECT_FALSE(settings.contains("model.link1.mass"));                // only the values set
  EXPECT_DOUBLE_EQ(entries.params.number("model.link1.mass"), 6.06);  // the model's own
}

// each row of a sweep over a model parameter is the run of the scenario with that value set,
// whatever the base sets for it
TEST(ModelParameters, SweepRowsAreTheRunsWithThoseValues) {
  const std::string path = model_path("scenarios/ddfc-grm1-case1.xml");
  SweepOptions grid;
  grid.axes = {parse_axis("model.link2.mass=30:40:3")};
  grid.overrides = {"run.duration=12", "model.link2.mass=35"};
  grid.threads = 2;
  SweepOptions sample;
  sample.axes = {parse_axis("model.link2.com.2=-0.26:-0.23"),
                 parse_axis("model.link3.inertia.1=1.4:1.7")};
  sample.overrides = {"run.duration=12"};
  sample.samples = 3;
  sample.threads = 2;
  for (const SweepOptions& o : {grid, sample}) {
    const std::vector<SweepRow> rows = run_sweep(path, o);
    ASSERT_EQ(rows.size(), static_cast<size_t>(o.size()));
    for (const SweepRow& row : rows) {
      std::vector<std::string> sets = {"run.duration=12"};  // the law acts from 2-10 s
      for (size_t a = 0; a < o.axes.size(); ++a)
        sets.push_back(fmt::format("{}={}", o.axes[a].name, row.values[a]));
      const RunResult r = run_scenario(load_scenario(path, sets));
      SCOPED_TRACE(fmt::format("{}", fmt::join(sets, " ")));
      ASSERT_TRUE(row.status) << row.message;
      EXPECT_EQ(*row.status, r.status);
      EXPECT_GT(row.max_abs_u, 0);
      EXPECT_EQ(row.max_abs_u, r.max_abs_u);
      EXPECT_EQ(row.time_to_converge, r.t_converged);
    }
    // the model matters: the points differ
    EXPECT_NE(rows.front().max_abs_u, rows.back().max_abs_u);
  }
}

class ModelParametersCli : public testing::CliTest {};

// a sweep's CSV against `gymsim run --set` of the same values
TEST_F(ModelParametersCli, SweepRowsAreTheRunsOfSet) {
  const std::string ddfc = model_path("scenarios/ddfc-grm1-case1.xml");
  const testing::Result sweep = gymsim("sweep " + ddfc + " --vary model.link2.mass=31:36:2 " +
                                       "--duration 12 -o " + (dir_ / "s.csv").string());
  ASSERT_EQ(sweep.code, 0) << sweep.err;
  std::istringstream csv(slurp(dir_ / "s.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "index,model.link2.mass,status,converged,time_to_converge,max_abs_u,singular,message");
  for (const char* mass : {"31", "36"}) {
    std::getline(csv, line);
    const fs::path out = dir_ / ("r" + std::string(mass));
    const testing::Result run = gymsim("run " + ddfc + " --set model.link2.mass=" + mass +
                                       " --duration 12 --out " + out.string());
    ASSERT_EQ(run.code, 0) << run.err;
    const nlohmann::json summary = nlohmann::json::parse(slurp(out / "summary.json"));
    EXPECT_EQ(summary["settings"]["model.link2.mass"], std::stod(mass));
    const std::vector<std::string> cells = [&] {
      std::vector<std::string> c;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
      return c;
    }();
    ASSERT_GE(cells.size(), 6u) << line;
    EXPECT_EQ(cells[1], mass);
    EXPECT_GT(summary["max_abs_u"].get<double>(), 0);  // the law acted
    EXPECT_EQ(std::stod(cells[5]), summary["max_abs_u"].get<double>()) << line;
  }
}

TEST_F(ModelParametersCli, BadValuesAreOneLineErrors) {
  const std::string run = "run " + model_path("scenarios/free-grm1-case1.xml") +
                          " --duration 1 --out " + (dir_ / "o").string() + " --set ";
  const fs::path out = dir_ / "o";
  const std::string bodies = "(bodies: link1, link2, link3)";
  expect_one_line_error(run + "model.link9.mass=3",
                        "parameter model.link9.mass: no body named 'link9' " + bodies, out);
  expect_one_line_error(run + "model.link9.com.0=3",
                        "parameter model.link9.com: no body named 'link9' " + bodies, out);
  expect_one_line_error(run + "model.world.inertia=1,1,1",
                        "parameter model.world.inertia: 'world' is the world body", out);
  expect_one_line_error(run + "model.link2.mass=0",
                        "parameter model.link2.mass = 0 must be positive", out);
  expect_one_line_error(run + "model.link2.mass=-33.4",
                        "parameter model.link2.mass = -33.4 must be positive", out);
  expect_one_line_error(run + "model.link2.inertia.1=-0.5",
                        "parameter model.link2.inertia.1 = -0.5 must be positive", out);
  expect_one_line_error(run + "model.link2.inertia=0,1,1",
                        "parameter model.link2.inertia.0 = 0 must be positive", out);
  expect_one_line_error(
      run + "model.link2.inertia=1,1,3",
      "parameter model.link2.inertia = (1, 1, 3) breaks the triangle inequality of "
      "principal moments: I1 + I2 = 2 < I3 = 3",
      out);
  expect_one_line_error(run + "model.link2.inertia=1.8,5,1.8", "I1 + I3 = 3.6 < I2 = 5", out);
  expect_one_line_error(run + "model.link2.mass=nan",
                        "parameter model.link2.mass: not a finite number", out);
  expect_one_line_error(run + "model.link2.com.0=inf",
                        "parameter model.link2.com.0: not a finite number", out);
  expect_one_line_error(run + "model.link2.com=1,2", "parameter model.link2.com needs 3 value(s)",
                        out);
  expect_one_line_error(run + "model.link2.com.3=1",
                        "model.link2.com: component 3 is out of range (size 3)", out);
  expect_one_line_error(run + "model.link2.mass.0=1", "parameter model.link2.mass is not a vector",
                        out);
  expect_one_line_error("sweep " + model_path("scenarios/free-grm1-case1.xml") +
                            " --vary model.link2.mass=-1:1:3 --duration 1 -o " +
                            (dir_ / "s.csv").string(),
                        "sweep point 0 (model.link2.mass=-1): parameter model.link2.mass = -1 "
                        "must be positive",
                        dir_ / "s.csv");
  expect_one_line_error("sweep " + model_path("scenarios/free-grm1-case1.xml") +
                            " --vary model.leg.mass=1:2 --samples 2 --duration 1 -o " +
                            (dir_ / "s.csv").string(),
                        "parameter model.leg.mass: no body named 'leg' " + bodies, dir_ / "s.csv");
  // in a scenario's own entries
  const fs::path file =
      write("bad.xml", "<mujoco><include file=\"" + model_path("gymnast-grm1.xml") +
                           "\"/><custom><numeric name=\"model.torso.mass\" "
                           "data=\"30\"/></custom></mujoco>");
  expect_one_line_error(
      "run " + file.string() + " --duration 1 --out " + out.string(),
      "parameter model.torso.mass (in " + file.string() + "): no body named 'torso'", out);
}

}  // namespace
}  // namespace gymsim
