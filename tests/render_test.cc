// Pictures: the MP4 read back with libavformat, frames that show the swinging
// robot, PNG stills and stick diagrams, the figure script, frame-exact states,
// and bad input as one-line errors that leave no file behind.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "plugins/render/insets.h"
#include "plugins/render/motion_sampler.h"
#include "plugins/render/recorder.h"
#include "plugins/scenario/scenario_run.h"
#include "plugins/sim/closed_loop.h"
#include "tests/support/cli_support.h"
#include "tests/support/png_reader.h"
#include "tests/support/test_support.h"
#include "tests/support/video_reader.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using testing::model_path;

using testing::read_png;
using testing::read_video;
using testing::Result;
using testing::RgbImage;
using testing::slurp;
using testing::VideoInfo;

// Pixels of the links: saturated colours (the links are orange, blue and green;
// the background is white, the overlay, bar and joints grey). Their count and
// centroid in a picture of rows from the top.
struct Robot {
  long pixels = 0;
  double x = 0, y = 0;
};

Robot robot_pixels(const std::vector<unsigned char>& rgb, int width, int height) {
  Robot r;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const unsigned char* p = &rgb[3 * (static_cast<size_t>(y) * width + x)];
      const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
      if (hi - lo > 60) {
        ++r.pixels;
        r.x += x;
        r.y += y;
      }
    }
  }
  if (r.pixels) {
    r.x /= static_cast<double>(r.pixels);
    r.y /= static_cast<double>(r.pixels);
  }
  return r;
}

// pixels that are not (near) white
long non_background(const std::vector<unsigned char>& rgb) {
  long n = 0;
  for (size_t i = 0; i + 2 < rgb.size(); i += 3)
    if (rgb[i] < 235 || rgb[i + 1] < 235 || rgb[i + 2] < 235) ++n;
  return n;
}

using Render = testing::CliTest;

const std::string kFree = "scenarios/free-grm1-case1.xml";

TEST_F(Render, VideoReadsBackAsH264WithTheRequestedSizeAndFrames) {
  const fs::path video = dir_ / "swing.mp4";
  // on a plain white wall and without the trail, the links are all the colour there is
  const Result r = gymsim("render " + model_path(kFree) + " -o " + video.string() +
                          " --duration 2 --fps 30 --size 320x240 --scene plain --trail 0");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 60);
  EXPECT_EQ(j["encoder"], "libx264");

  const VideoInfo info = read_video(video.string(), true);
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.pix_fmt, "yuv420p");
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 240);
  EXPECT_NEAR(static_cast<double>(info.frames), 60, 1);
  EXPECT_NEAR(info.fps, 30, 1e-9);
  EXPECT_NEAR(info.duration, 2.0, 1.0 / 30 + 1e-9);  // 60 frames of 1/30 s
  ASSERT_EQ(info.rgb.size(), static_cast<size_t>(info.frames));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_NE(e.path().extension(), ".partial") << e.path();

  // every frame shows the links; their centroid moves as the robot swings
  // (7.5 rad/s: a third of a revolution in 10 frames)
  std::vector<Robot> robots;
  for (const auto& rgb : info.rgb) {
    const Robot robot = robot_pixels(rgb, info.width, info.height);
    // three links, ~100 px long and ~4 px wide at this size (less the joints
    // and the edges that chroma subsampling desaturates): a blank frame has none
    EXPECT_GT(robot.pixels, 120);
    EXPECT_GT(non_background(rgb), 1000);
    robots.push_back(robot);
  }
  for (size_t i = 10; i < robots.size(); i += 10) {
    const double moved = std::hypot(robots[i].x - robots[i - 10].x, robots[i].y - robots[i - 10].y);
    EXPECT_GT(moved, 10) << "frames " << i - 10 << " and " << i;
  }
}

TEST_F(Render, SnapshotAndStickWritePngsOfTheRequestedSize) {
  const fs::path snap = dir_ / "snap.png", stick = dir_ / "stick.png";
  Result r = gymsim("render " + model_path(kFree) + " --snapshot " + snap.string() +
                    " --snapshot-time 0.35 --size 640x360");
  ASSERT_EQ(r.code, 0) << r.err;
  const RgbImage a = read_png(snap.string());
  EXPECT_EQ(a.width, 640);
  EXPECT_EQ(a.height, 360);
  const Robot one = robot_pixels(a.rgb, a.width, a.height);
  EXPECT_GT(one.pixels, 500);

  r = gymsim("stick " + model_path(kFree) + " -o " + stick.string() +
             " --duration 3 --size 480x480 --instants 12");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["period"].get<double>(), 0.70003, 1e-4);  // T of case I
  EXPECT_EQ(j["instants"], 12);
  const RgbImage b = read_png(stick.string());
  EXPECT_EQ(b.width, 480);
  EXPECT_EQ(b.height, 480);
  // twelve poses around the bar: many more link pixels than one pose (6661 measured for the
  // twelve since the frame takes in the feet, 8 % further out), spread evenly around the pivot
  // (the centroid near the picture's centre)
  const Robot many = robot_pixels(b.rgb, b.width, b.height);
  EXPECT_GT(many.pixels, 5 * 1000);
  EXPECT_NEAR(many.x, 240, 40);
  EXPECT_NEAR(many.y, 240, 40);
}

TEST_F(Render, PlotWritesEveryFigureItPromises) {
  const fs::path run = dir_ / "run";
  Result r = gymsim("run " + model_path(kFree) + " --duration 3 --out " + run.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = gymsim("plot " + run.string() + " --from 0.5 --to 2.5");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  std::vector<std::string> names;
  for (const auto& f : j["figures"]) names.push_back(fs::path(f.get<std::string>()).filename());
  EXPECT_EQ(names,
            (std::vector<std::string>{"phase.png", "inputs.png", "period.png", "poincare.png"}));
  EXPECT_TRUE(j["skipped"].empty()) << j.dump();
  for (const auto& f : j["figures"]) {
    const RgbImage png = read_png(f.get<std::string>());
    EXPECT_GT(png.width, 300);
    EXPECT_GT(non_background(png.rgb), 1000) << f;
  }

  // a composite-control run also gets states and torques against time
  nlohmann::json summary = nlohmann::json::parse(slurp(run / "summary.json"));
  summary["controller"] = "composite";
  std::ofstream(run / "summary.json") << summary.dump();
  r = gymsim("plot " + run.string() + " --out " + (dir_ / "figs").string());
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["figures"].size(), 5u);
  EXPECT_TRUE(fs::exists(dir_ / "figs" / "composite.png"));

  expect_one_line_error("plot " + (dir_ / "missing").string(), "no such run directory",
                        dir_ / "missing" / "figures");
  expect_one_line_error("plot " + run.string() + " --from 2 --to 1", "before", dir_ / "none");
}

TEST_F(Render, BadInputIsAOneLineErrorAndLeavesNoFile) {
  const std::string render = "render " + model_path(kFree) + " --duration 0.5 ";
  const fs::path video = dir_ / "v.mp4";
  const std::string out = " -o " + video.string();
  std::ofstream(dir_ / "plain-file") << "x";
  const fs::path under_file = dir_ / "plain-file" / "v.mp4";  // not a directory, even for root

  expect_one_line_error(render + "-o " + under_file.string(), "cannot write", under_file);
  expect_one_line_error(render + "-o /proc/gymsim/v.mp4", "cannot write", "/proc/gymsim/v.mp4");
  expect_one_line_error(render + out + " --size 0x240", "positive", video);
  expect_one_line_error(render + out + " --size=-320x240", "positive", video);
  expect_one_line_error(render + out + " --size 320", "WxH", video);
  expect_one_line_error(render + out + " --size 321x240", "even", video);
  expect_one_line_error(render + out + " --size 3840x2160", "off-screen buffer", video);
  expect_one_line_error(render + out + " --fps 0", "fps", video);
  expect_one_line_error(render + out + " --fps=-30", "fps", video);
  expect_one_line_error(render + out + " --from 1", "--from", video);
  expect_one_line_error(render + out + " --duration=-1", "duration", video);
  expect_one_line_error(render + "-o " + (dir_ / "v.avi7").string(), "container", dir_ / "v.avi7");
  expect_one_line_error(render + "--snapshot " + under_file.string(), "cannot write", under_file);
  expect_one_line_error(render, "are both empty", video);

  const fs::path stick = dir_ / "s.png";
  const std::string stick_cmd = "stick " + model_path(kFree);
  expect_one_line_error(stick_cmd + " -o " + under_file.string(), "cannot write", under_file);
  expect_one_line_error(stick_cmd + " -o " + stick.string() + " --size 0x0", "positive", stick);
  // a run too short for a revolution fails after the work, in one line alone (the settings
  // line goes to a terminal only)
  expect_one_line_error(stick_cmd + " -o " + stick.string() + " --duration 0.5",
                        "no full revolution", stick);
}

// The end of the frame loop against run_closed_loop with every step logged.
struct LastSample final : RunObserver {
  Eigen::VectorXd qpos, qvel;
  double t = 0;
  void sample(double time, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
              const Eigen::VectorXd&, const Eigen::VectorXd&, long) override {
    t = time, qpos = q, qvel = qd;
  }
};

// Frame k is the state at exactly k / fps, and the frame times do not perturb
// the trajectory: the loop ends bit for bit where run_closed_loop ends, holds
// and section crossings included; with the insets' observer too.
void expect_frames_exact_and_run_unperturbed(const std::string& scenario_file, double duration,
                                             int fps, size_t frames) {
  SCOPED_TRACE(scenario_file);
  const Scenario scenario = load_scenario(model_path(scenario_file));
  std::vector<double> times = frame_times(0, duration, fps);
  ASSERT_EQ(times.size(), frames);
  times.push_back(duration);  // and the end, to compare with run_closed_loop
  std::vector<MotionState> states;
  Controller controller = make_controller(scenario);
  // the insets' data watch the same loop: each frame sees the crossings up to its time
  InsetData insets(scenario.chain.n - 1, controller);
  const RunResult m = simulate_at(scenario, controller, duration, times,
                                  [&](size_t i, const MotionState& s) {
                                    EXPECT_EQ(s.t, times[i]);
                                    if (i < frames) {
                                      EXPECT_EQ(s.t, static_cast<double>(i) / fps);
                                    }
                                    EXPECT_EQ(insets.crossings(), s.sections) << "t = " << s.t;
                                    states.push_back(s);
                                  },
                                  {}, {}, {&insets});
  ASSERT_EQ(states.size(), times.size());

  LastSample last;
  RunSpec spec{scenario.model.get(),
               scenario.section(),
               scenario.initial_qpos(),
               scenario.initial_qvel(),
               {},
               {}};
  spec.settings.duration = duration;
  spec.settings.log_dt = 0;
  Controller c2 = make_controller(scenario);
  const RunResult run = run_controller(spec, c2, {&last});
  EXPECT_EQ(m.status, run.status);
  EXPECT_EQ(m.sections, run.sections);
  EXPECT_EQ(m.revolutions, run.revolutions);
  EXPECT_EQ(m.t_end, last.t);
  EXPECT_EQ(states.back().qpos, last.qpos);  // bit for bit: the same steps
  EXPECT_EQ(states.back().qvel, last.qvel);
}

TEST(FrameLoop, FreeMotionFramesAreExactAndTheRunUnperturbed) {
  expect_frames_exact_and_run_unperturbed(kFree, 1.5, 24, 36);  // 1/24 s: no multiple of 1 ms
}

TEST(FrameLoop, DdfcFramesAreExactAndTheRunUnperturbed) {
  // GRM-II under DDFC: the law acts at 14 crossings before 15 s, 5 ms pulses each
  expect_frames_exact_and_run_unperturbed("scenarios/ddfc-grm2.xml", 15, 30, 450);
}

// A frame inside a step against a Simulator that steps onto each frame time:
// two RK4 step grids agree to their truncation error (~1e-12 over 1.5 s here).
TEST(FrameLoop, FrameStatesAgreeWithSteppingOntoTheFrameTimes) {
  const Scenario scenario = load_scenario(model_path(kFree));
  const std::vector<double> times = frame_times(0, 1.5, 24);
  std::vector<MotionState> states;
  Controller controller = make_controller(scenario);
  simulate_at(scenario, controller, 1.5, times,
              [&](size_t, const MotionState& s) { states.push_back(s); });
  ASSERT_EQ(states.size(), times.size());
  Section s = scenario.section();
  s.enabled = false;
  Simulator direct(scenario.model.get(), s);
  direct.set_state(0, scenario.initial_qpos(), scenario.initial_qvel());
  for (size_t i = 1; i < times.size(); ++i) {
    while (direct.time() < times[i]) direct.step(times[i]);
    ASSERT_EQ(direct.time(), times[i]);
    // the loop reduces q1 at each crossing; the direct run does not
    const double q1 = states[i].qpos[0] + 2 * M_PI * static_cast<double>(states[i].revolutions);
    EXPECT_NEAR(q1, direct.qpos()[0], 1e-9) << "t = " << times[i];
    EXPECT_NEAR((states[i].qpos.tail(2) - direct.qpos().tail(2)).norm(), 0, 1e-9);
    EXPECT_NEAR((states[i].qvel - direct.qvel()).norm(), 0, 1e-8);
  }
}

// issue 25: a model without a light is lit about as the shipped ones with their key light
// (measured at 1280x720: mean 0.652 against 0.656; MuJoCo's headlight alone gave 0.382)
TEST_F(Render, AModelWithoutALightIsLitAsTheShippedOnes) {
  std::string xml = slurp(model_path("acrobot.xml"));
  const std::string light = R"(<light name="key" pos="0 -4 4" dir="0 1 -1" directional="true"/>)";
  ASSERT_NE(xml.find(light), std::string::npos);
  xml.erase(xml.find(light), light.size());
  const fs::path dark = dir_ / "nolight.xml";
  std::ofstream(dark) << xml;
  const fs::path with = dir_ / "with.png", without = dir_ / "without.png";
  const std::string size = " --duration 0.05 --size 320x180 --snapshot ";
  ASSERT_EQ(gymsim("render " + model_path("acrobot.xml") + size + with.string()).code, 0);
  ASSERT_EQ(gymsim("render " + dark.string() + size + without.string()).code, 0);
  const auto mean = [](const RgbImage& png) {
    double sum = 0;
    for (unsigned char c : png.rgb) sum += c;
    return sum / static_cast<double>(png.rgb.size()) / 255;
  };
  const double lit = mean(read_png(with.string())), unlit = mean(read_png(without.string()));
  EXPECT_NEAR(unlit, lit, 0.05) << "with its light " << lit << ", without " << unlit;
}

// issue 25: the picture frames the chain's geoms, not only its reach: GRM-I in the handstand
// keeps its feet inside the frame (before, the legs ran off the top edge)
TEST_F(Render, TheHandstandKeepsTheFeetInTheFrame) {
  const fs::path snap = dir_ / "handstand.png";
  const Result r =
      gymsim("render " + model_path("gymnast-grm1.xml") + " --duration 0.05 --snapshot " +
             snap.string() + " --set initial.qpos=-3.141592653589793,0,0 initial.qvel=0,0,0");
  ASSERT_EQ(r.code, 0) << r.err;
  const RgbImage png = read_png(snap.string());
  const auto pixel = [&](int x, int y) {
    const unsigned char* q = &png.rgb[3 * (static_cast<size_t>(y) * png.width + x)];
    return std::array<int, 3>{q[0], q[1], q[2]};
  };
  // the top rows above the chain are backdrop, as they are beside it
  for (int y : {0, 2, 4}) EXPECT_EQ(pixel(png.width / 2, y), pixel(png.width / 2 - 200, y)) << y;
}

// The gym scene: a backdrop above and the ground below the swing, where the plain scene is
// white; the comparison puts two runs side by side, each as it runs alone
TEST_F(Render, TheGymSceneHasGroundAndBackdropAndTheComparisonTwoPanes) {
  const fs::path gym = dir_ / "gym.png", plain = dir_ / "plain.png", two = dir_ / "two.png";
  const std::string base = "render " + model_path(kFree) + " --duration 1 --size 320x240";
  ASSERT_EQ(gymsim(base + " --snapshot " + gym.string()).code, 0);
  ASSERT_EQ(gymsim(base + " --snapshot " + plain.string() + " --scene plain").code, 0);
  const Result c = gymsim(base + " --snapshot " + two.string() + " --snapshot-time 0.5" +
                          " --compare-set controller=none --compare-set initial.qvel.1=1");
  ASSERT_EQ(c.code, 0) << c.err;
  const RgbImage g = read_png(gym.string()), p = read_png(plain.string()),
                 t = read_png(two.string());
  const auto pixel = [](const RgbImage& png, int x, int y) {
    const unsigned char* q = &png.rgb[3 * (static_cast<size_t>(y) * png.width + x)];
    return std::array<int, 3>{q[0], q[1], q[2]};
  };
  // top left and bottom left corners: no chain there
  EXPECT_EQ(pixel(p, 2, 2), (std::array<int, 3>{255, 255, 255}));
  EXPECT_EQ(pixel(p, 2, 237), (std::array<int, 3>{255, 255, 255}));
  EXPECT_NE(pixel(g, 2, 2), pixel(g, 2, 237));  // backdrop above, ground below
  EXPECT_LT(pixel(g, 2, 237)[0], 200);
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_EQ(j["compare"]["controller"], "none");
  EXPECT_EQ(j["size"], nlohmann::json::array({320, 240}));
  EXPECT_NE(j["compare"]["final_state"], j["final_state"]);  // another start on the right
  EXPECT_EQ(t.width, 320);
  EXPECT_EQ(gymsim(base + " --snapshot " + gym.string() + " --scene park").err,
            "gymsim: --scene 'park': expected gym or plain\n");
}

// The trail is the toes at the frames of the last `trail` seconds: each point the far end of
// the last link at that frame's state, the state of the run at exactly k / fps
TEST(FrameLoop, TheTrailIsTheToesAtPastFrames) {
  const Scenario scenario = load_scenario(model_path(kFree));
  Controller controller = make_controller(scenario);
  RecordSettings s;
  const testing::TempDir dir;
  s.video = (dir / "trail.mp4").string();
  s.duration = 1;
  s.fps = 30;
  s.trail = 0.5;
  s.render.width = 320;
  s.render.height = 240;
  const RecordResult r = record(scenario, controller, s);
  const std::vector<double> times = frame_times(0, 1, 30);
  ASSERT_EQ(r.trail.size(), 16u);  // t = 14/30 .. 29/30: within 0.5 s of the last frame
  Controller again = make_controller(scenario);
  std::vector<MotionState> states;
  simulate_at(scenario, again, 1, times,
              [&](size_t, const MotionState& m) { states.push_back(m); });
  ModelPtr m = copy_model(scenario.model.get());
  DataPtr d = make_data(m.get());
  const Eigen::Vector3d toes = toes_in_last_body(m.get());
  for (size_t i = 0; i < r.trail.size(); ++i) {
    const size_t k = times.size() - r.trail.size() + i;
    EXPECT_EQ(r.trail[i].t, static_cast<double>(k) / 30);
    Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq) = states[k].qpos;
    mj_kinematics(m.get(), d.get());
    EXPECT_EQ(r.trail[i].position, toes_position(m.get(), d.get(), toes)) << "frame " << k;
  }
  // the toes of GRM-I: the end of the leg capsule, 0.879 m from the last joint
  mj_kinematics(m.get(), d.get());
  const Eigen::Vector3d joint(d->xanchor[6], d->xanchor[7], d->xanchor[8]);
  EXPECT_NEAR((toes_position(m.get(), d.get(), toes) - joint).norm(), 0.879 + 0.04148, 1e-12);
}

// Side by side: each pane's run ends bit for bit where it ends alone (the frame times perturb
// neither), and with --speed the frames are every K-th of the k / fps clock
TEST(FrameLoop, SideBySideRunsAreEachTheirOwnRunAndSpeedKeepsTheClock) {
  const Scenario left = load_scenario(model_path("scenarios/ddfc-grm2.xml"), {"run.duration=8"});
  const Scenario right =
      load_scenario(model_path("scenarios/ddfc-grm2.xml"), {"run.duration=8", "controller=none"});
  Controller cl = make_controller(left), cr = make_controller(right);
  RecordSettings s;
  const testing::TempDir dir;
  s.video = (dir / "side-by-side.mp4").string();
  s.duration = 8;
  s.fps = 24;
  s.speed = 2;
  s.render.width = 320;
  s.render.height = 180;
  std::vector<RunResult> others;
  const RecordResult r =
      record_side_by_side({{&left, &cl, "DDFC"}, {&right, &cr, "free"}}, s, {}, {}, &others);
  EXPECT_EQ(r.frames, 96);  // 8 s at 24 fps, every second frame
  ASSERT_EQ(others.size(), 1u);
  Controller al = make_controller(left), ar = make_controller(right);
  const RunResult alone_left = run_scenario(left, al), alone_right = run_scenario(right, ar);
  EXPECT_EQ(r.final_state, alone_left.final_state);
  EXPECT_EQ(r.sections, alone_left.sections);
  EXPECT_EQ(others[0].final_state, alone_right.final_state);
  EXPECT_EQ(others[0].sections, alone_right.sections);
  EXPECT_NE(r.final_state, others[0].final_state);
  const std::vector<double> t = frame_times(0, 8, 24, 2);
  ASSERT_EQ(t.size(), 96u);
  for (size_t k = 0; k < t.size(); ++k) EXPECT_EQ(t[k], static_cast<double>(2 * k) / 24);
}

}  // namespace
}  // namespace gymsim
