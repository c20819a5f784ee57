// The live plots of a video (plugins/render/insets.h): their data are the run's own (the
// step_norm of sections.csv, crossing for crossing, up to each frame's time), the torque
// envelope keeps a pulse shorter than a bin, the corners stay off the chain, and --plots and
// --overlay take only what they document, as one-line errors otherwise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "plugins/base/field_error.h"
#include "plugins/base/text.h"
#include "plugins/render/insets.h"
#include "plugins/render/motion_sampler.h"
#include "plugins/scenario/scenario_run.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_support.h"
#include "tests/support/video_reader.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using testing::model_path;
using testing::Result;

const std::string kDdfc = "scenarios/ddfc-grm2.xml";
const std::string kComposite = "scenarios/composite-acrobot.xml";

// (k, t, step_norm) of each row of a sections.csv (NaN for an empty step_norm)
struct CsvSection {
  long k;
  double t, step_norm;
};

std::vector<CsvSection> read_sections(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line, ',');
  const auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const size_t k = column("k"), t = column("t"), norm = column("step_norm");
  EXPECT_LT(norm, header.size());
  std::vector<CsvSection> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line, ',');
    rows.push_back({std::stol(cells[k]), std::strtod(cells[t].c_str(), nullptr),
                    cells[norm].empty() ? NAN : std::strtod(cells[norm].c_str(), nullptr)});
  }
  return rows;
}

using InsetVideo = testing::CliTest;

// The step_norm inset of a DDFC video against `gymsim run` of the same scenario: at every
// frame, exactly the crossings up to its time, with sections.csv's values bit for bit (and
// their log10, as floats, in the figure).
TEST_F(InsetVideo, StepNormInsetIsTheRunsSectionsCsvUpToEachFrame) {
  const double duration = 20;
  const Result r =
      gymsim("run " + model_path(kDdfc) + " --duration 20 --out " + (dir_ / "run").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<CsvSection> csv = read_sections(dir_ / "run" / "sections.csv");
  ASSERT_GT(csv.size(), 20u);

  const Scenario scenario = load_scenario(model_path(kDdfc), {"run.duration=20"});
  Controller controller = make_controller(scenario);
  RenderSettings render;
  Insets insets(scenario, controller, "auto", render, 10);
  ASSERT_EQ(insets.plots(), (std::vector<Plot>{{Plot::Kind::step_norm}, {Plot::Kind::torques}}));
  const std::vector<double> times = frame_times(0, duration, 10);
  size_t frames = 0;
  const auto frame = [&](size_t, const MotionState& s) {
    ++frames;
    Overlay overlay;
    insets.add_to(s, overlay);
    ASSERT_EQ(overlay.figures.size(), 2u);
    size_t shown = 0;  // the rows up to the frame's time
    while (shown < csv.size() && csv[shown].t <= s.t) ++shown;
    ASSERT_EQ(static_cast<size_t>(s.sections), shown) << "t = " << s.t;
    const std::vector<InsetData::Point> points = insets.data().step_norm(s.sections, 1000);
    ASSERT_EQ(points.size(), shown ? shown - 1 : 0) << "t = " << s.t;  // k = 1 has none
    const mjvFigure& f = insets.figure(0);
    ASSERT_EQ(f.linepnt[0], static_cast<int>(points.size()));
    for (size_t i = 0; i < points.size(); ++i) {
      const CsvSection& row = csv[i + 1];
      EXPECT_EQ(points[i].x, static_cast<double>(row.k));
      EXPECT_EQ(points[i].y, row.step_norm);  // the value sections.csv prints, exactly
      EXPECT_EQ(f.linedata[0][2 * i], static_cast<float>(row.k));
      EXPECT_EQ(f.linedata[0][2 * i + 1], static_cast<float>(std::log10(row.step_norm)));
    }
  };
  const RunResult run =
      simulate_at(scenario, controller, duration, times, frame, {}, {}, {insets.observer()});
  EXPECT_EQ(frames, times.size());
  EXPECT_EQ(static_cast<size_t>(run.sections), csv.size());
  EXPECT_EQ(insets.data().crossings(), run.sections);
}

// The torques inset: a 2 ms pulse inside a 100 ms bin shows at its full height.
TEST(InsetData, TorqueEnvelopeKeepsAShortPulse) {
  const Controller none;
  InsetData data(2, none);
  MotionStep step;
  for (int i = 0; i < 1000; ++i) {
    step.t0 = i * 1e-3;
    step.t1 = step.t0 + 1e-3;
    step.u = (i == 500 || i == 501) ? testing::vec({100, -50}) : testing::vec({0, 0});
    data.step(step);
  }
  const std::vector<InsetData::Point> u2 = data.torques(0, 1.0, 1.0, 10);
  const std::vector<InsetData::Point> u3 = data.torques(1, 1.0, 1.0, 10);
  ASSERT_EQ(u2.size(), 20u);  // the largest and smallest value per bin
  for (size_t i = 0; i < u2.size(); ++i) {
    const bool pulse = i / 2 == 5;  // [0.5, 0.6)
    EXPECT_NEAR(u2[i].x, 0.05 + 0.1 * static_cast<double>(i / 2), 1e-12);
    EXPECT_EQ(u2[i].y, pulse && i % 2 == 0 ? 100 : 0) << i;
    EXPECT_EQ(u3[i].y, pulse && i % 2 == 1 ? -50 : 0) << i;
  }
  // a window reaching before the run: no bins before the one of its first step
  const std::vector<InsetData::Point> early = data.torques(0, 0.5, 1.0, 10);
  ASSERT_GE(early.size(), 10u);
  EXPECT_GT(early.front().x, -0.1);
  EXPECT_TRUE(data.torques(2, 1.0, 1.0, 10).empty());
}

// The composite law's own distance, sampled at every step, decreasing to the target.
TEST(InsetData, CompositeDistanceIsTheLawsOwn) {
  const Scenario scenario = load_scenario(model_path(kComposite), {"run.duration=20"});
  Controller controller = make_controller(scenario);
  Insets insets(scenario, controller, "auto", RenderSettings{}, 10);
  ASSERT_EQ(insets.plots(), (std::vector<Plot>{{Plot::Kind::torques}, {Plot::Kind::signal, 0}}));
  ASSERT_EQ(controller.signals().at(0).spec.name, "distance");
  simulate_at(scenario, controller, 20, {20.0}, [](size_t, const MotionState&) {}, {}, {},
              {insets.observer()});
  const std::vector<InsetData::Point> d = insets.data().signal(0, 20, 100);
  ASSERT_EQ(d.size(), 200u);
  EXPECT_GT(d.front().y, 0.1);  // from (0.4, 2.0) ...
  EXPECT_LT(d.back().y, 1e-2);  // ... upright (converged by 17.3 s)
}

TEST(InsetLayout, CornersStayOffTheChainAndInsideThePicture) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{
           {640, 480}, {1280, 720}, {1920, 1080}, {320, 240}, {480, 480}, {720, 1280}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const double margin = RenderSettings{}.margin;
    const InsetLayout l = inset_layout(w, h, margin);
    const double reach = 0.5 * std::min(w, h) / margin;  // the chain's, in pixels
    std::vector<mjrRect> boxes(l.plots.begin(), l.plots.end());
    boxes.push_back(l.text);
    // a square picture has the least room in its corners
    const int least = std::min(w, h) / (std::max(w, h) * 3 >= std::min(w, h) * 4 ? 5 : 8);
    for (const mjrRect& b : boxes) {
      EXPECT_GE(b.width, least);
      EXPECT_GE(b.height, least);
      EXPECT_GE(b.left, 0);
      EXPECT_GE(b.bottom, 0);
      EXPECT_LE(b.left + b.width, w);
      EXPECT_LE(b.bottom + b.height, h);
      // the box's nearest point to the centre is beyond the reach
      const double x = std::clamp(0.5 * w, 1.0 * b.left, 1.0 * b.left + b.width);
      const double y = std::clamp(0.5 * h, 1.0 * b.bottom, 1.0 * b.bottom + b.height);
      EXPECT_GT(std::hypot(x - 0.5 * w, y - 0.5 * h), reach);
    }
    for (size_t i = 0; i < boxes.size(); ++i) {
      for (size_t j = i + 1; j < boxes.size(); ++j) {
        const mjrRect &a = boxes[i], &b = boxes[j];
        EXPECT_TRUE(a.left + a.width <= b.left || b.left + b.width <= a.left ||
                    a.bottom + a.height <= b.bottom || b.bottom + b.height <= a.bottom)
            << i << " overlaps " << j;
      }
    }
  }
}

TEST(InsetPlots, ParseTheDocumentedNamesAndNothingElse) {
  const Plot step_norm{Plot::Kind::step_norm}, torques{Plot::Kind::torques};
  const Plot distance{Plot::Kind::signal, 0};  // composite control's first signal
  check_plots("step_norm, torques");
  check_plots("distance");
  check_plots(" none ");
  check_plots("auto");
  for (const std::string bad : {"", "steps", "torques,", "torques,torques", "none,torques"}) {
    try {
      check_plots(bad);
      ADD_FAILURE() << "'" << bad << "' parsed";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), "plots") << bad;
    }
  }
  // what applies to the controller
  const Scenario free = load_scenario(model_path("scenarios/free-grm1-case1.xml"));
  Controller none = make_controller(free);
  EXPECT_EQ(plots_for("auto", free, none), std::vector<Plot>{step_norm});
  EXPECT_EQ(plots_for("torques", free, none), std::vector<Plot>{torques});
  EXPECT_THROW(plots_for("distance", free, none), FieldError);
  const Scenario acrobot = load_scenario(model_path(kComposite));
  Controller composite = make_controller(acrobot);
  EXPECT_EQ(plots_for("auto", acrobot, composite), (std::vector<Plot>{torques, distance}));
  EXPECT_EQ(plots_for("distance, step_norm", acrobot, composite),
            (std::vector<Plot>{distance, step_norm}));
  EXPECT_EQ(plots_for("none", acrobot, composite), std::vector<Plot>{});
  EXPECT_EQ(plots_for("step_norm", acrobot, composite), std::vector<Plot>{step_norm});
}

TEST_F(InsetVideo, PlotsAndOverlayFlagsRefuseBadValuesInOneLine) {
  const std::string render = "render " + model_path(kDdfc) + " --duration 0.5 ";
  const fs::path video = dir_ / "v.mp4";
  const std::string out = " -o " + video.string();
  expect_one_line_error(render + out + " --plots steps", "--plots 'steps': expected", video);
  expect_one_line_error(render + out + " --plots torques,torques", "twice", video);
  expect_one_line_error(render + out + " --plots distance",
                        "--plots 'distance' is not a plot of this run", video);
  expect_one_line_error(render + out + " --overlay maybe", "--overlay 'maybe': expected on or off",
                        video);
}

// A video with every inset its controller has, and without the numbers: still frame k at
// t = k / fps (the frame count and duration the container reports).
TEST_F(InsetVideo, VideoWithInsetsKeepsItsFrameClock) {
  const fs::path video = dir_ / "insets.mp4";
  const Result r = gymsim("render " + model_path(kDdfc) + " -o " + video.string() +
                          " --duration 4 --from 1 --fps 25 --size 640x480 --overlay off "
                          "--plots step_norm,torques");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 75);
  const testing::VideoInfo info = testing::read_video(video.string(), false);
  EXPECT_EQ(info.frames, 75);
  EXPECT_NEAR(info.fps, 25, 1e-9);
  EXPECT_NEAR(info.duration, 3.0, 1.0 / 25 + 1e-9);
}

}  // namespace
}  // namespace gymsim
