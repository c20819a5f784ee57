// ddfc.design_model: the DDFC design made on one model (the nominal GRM-I) and run on another
// (the scenario's model with its model.* values), and the chains it refuses.
#include <gtest/gtest.h>

#include "plugins/scenario/scenario_run.h"
#include "tests/support/cli_support.h"
#include "tests/support/pins.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;

const std::string kCase1 = model_path("scenarios/ddfc-grm1-case1.xml");
const std::string kNominal = "ddfc.design_model=../gymnast-grm1.xml";
const std::string kTorso = "model.link2.mass=35.07";  // the torso 5 % heavier (33.4 kg)

nlohmann::json design_of(const Scenario& sc) {
  Controller c = make_controller(sc);
  RunResult r;
  c.summary()->end(r);
  return r.controller;
}

// the design comes from the file named, as loaded: the nominal design on any plant
TEST(DdfcDesignModel, TheDesignIsTheDesignModelsOwn) {
  const nlohmann::json nominal = design_of(load_scenario(kCase1));
  const nlohmann::json on_plant = design_of(load_scenario(kCase1, {kTorso}));
  const nlohmann::json carried = design_of(load_scenario(kCase1, {kTorso, kNominal}));
  EXPECT_EQ(nominal["design_model"], "plant");
  EXPECT_EQ(carried["design_model"], model_path("gymnast-grm1.xml"));
  EXPECT_EQ(carried["orbit"], nominal["orbit"]);
  EXPECT_EQ(carried["K"], nominal["K"]);
  EXPECT_NE(on_plant["K"], nominal["K"]);
  EXPECT_NE(on_plant["orbit"], nominal["orbit"]);
  EXPECT_FALSE(nominal.contains("on_plant"));
  // on the plant's own orbit at the design's qd1 (the two shootings agree to 2.4e-13, measured;
  // 1e-9 leaves rounding room, 1e3 below the shooting's 1e-6 return)
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(carried["on_plant"]["orbit"]["x0"][i].get<double>(),
                on_plant["orbit"]["x0"][i].get<double>(), 1e-9);
  }
}

// What the nominal law does to the linearized plant at its symmetric orbit of qd1 = 7.483
// (docs/ddfc.md): the torso 5 % heavier keeps a stable loop, the legs 5 % heavier do not.
TEST(DdfcDesignModel, TheNominalLawOnAPlantIsAssessedAtThePlantsOrbit) {
  const nlohmann::json torso = design_of(load_scenario(kCase1, {kTorso, kNominal}))["on_plant"];
  const nlohmann::json legs =
      design_of(load_scenario(kCase1, {"model.link3.mass=21.735", kNominal}))["on_plant"];
  std::printf(
      "nominal law: torso +5 %% radius %.6f, legs +5 %% radius %.6f, legs' orbit (%.6f, %.6f)\n",
      torso["spectral_radius"].get<double>(), legs["spectral_radius"].get<double>(),
      legs["orbit"]["x0"][4].get<double>(), legs["orbit"]["x0"][5].get<double>());
  // The property: the torso's loop is Schur, the legs' is not, on an orbit far from the
  // nominal (-0.278, 4.383). The numbers are pins (tests/support/pins.h).
  namespace pins = testing::pins;
  EXPECT_TRUE(torso["schur"].get<bool>());
  EXPECT_NEAR(torso["spectral_radius"].get<double>(), pins::kTorsoRadius, pins::kAssessmentTol);
  EXPECT_FALSE(legs["schur"].get<bool>());
  EXPECT_NEAR(legs["spectral_radius"].get<double>(), pins::kLegsRadius, pins::kAssessmentTol);
  EXPECT_NEAR(legs["orbit"]["x0"][4].get<double>(), pins::kLegsOrbitQd2, pins::kAssessmentTol);
  EXPECT_NEAR(legs["orbit"]["x0"][5].get<double>(), pins::kLegsOrbitQd3, pins::kAssessmentTol);
}

// Table 2 case I's start, the torso 5 % heavier than the design's: converges
TEST(DdfcDesignModel, TorsoFivePercentHeavierConvergesOnTheNominalDesign) {
  const Scenario sc = load_scenario(kCase1, {kTorso, kNominal, "run.duration=300"});
  const RunResult r = run_scenario(sc);
  std::printf(
      "torso +5 %%, nominal design: step_norm %.3g, below 1e-6 from %.1f s, fixed point qd = "
      "(%.4f, %.4f, %.4f), max |u| %.0f N m\n",
      r.step_norm, r.t_converged, r.fixed_point[3], r.fixed_point[4], r.fixed_point[5],
      r.max_abs_u);
  EXPECT_EQ(r.status, RunStatus::ok) << r.message;
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.step_norm, 1e-6);
  EXPECT_EQ(r.controller["design_model"], model_path("gymnast-grm1.xml"));
  testing::expect_figure("design_model.torso", {r.t_converged});  // the README's 68.7 s
}

class DdfcDesignModelCli : public testing::CliTest {};

TEST_F(DdfcDesignModelCli, ChainsThatDoNotMatchAreRefused) {
  const std::string run = "run " + kCase1 + " --duration 1 --out " + (dir_ / "o").string();
  const std::filesystem::path out = dir_ / "o";
  expect_one_line_error(run + " --set ddfc.design_model=../acrobot.xml",
                        "parameter ddfc.design_model: " + model_path("acrobot.xml") +
                            " is a chain of 2 links in the chain convention, the plant " + kCase1 +
                            " one of 3 in the gymnast convention",
                        out, 1);
  expect_one_line_error(run + " --set ddfc.design_model=../chain4.xml",
                        "is a chain of 4 links in the chain convention", out, 1);
  expect_one_line_error(run + " --set ddfc.design_model=nope.xml",
                        "parameter ddfc.design_model: cannot load " +
                            model_path("scenarios/nope.xml") + ": no such file",
                        out, 1);
}

}  // namespace
}  // namespace gymsim
