// Stick-figure videos (render --style stick): the canvas's anti-aliased coverage, the joint dots
// where the projection puts the joints, frames and trails on the frame clock with the motion of
// gymsim run, and bad settings as one-line errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "plugins/mujoco/chain.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/render/motion_sampler.h"
#include "plugins/render/recorder.h"
#include "plugins/render/stick_canvas.h"
#include "plugins/render/stick_figure.h"
#include "plugins/scenario/scenario_run.h"
#include "tests/support/cli_support.h"
#include "tests/support/png_reader.h"
#include "tests/support/test_support.h"
#include "tests/support/video_reader.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using testing::model_path;
using testing::Result;
using testing::vec;

const Eigen::Vector3f kBlack(0, 0, 0), kWhite(1, 1, 1);

// the ink of black shapes on white: the summed coverage (1 - grey) over the picture
double ink(const StickCanvas& c) {
  double sum = 0;
  for (unsigned char v : c.rgb()) sum += 1 - v / 255.0;
  return sum / 3;
}

double coverage(const StickCanvas& c, int x, int y) { return 1 - c.pixel(x, y)[0]; }

TEST(StickCanvas, ADiscCoversItsAreaAndIsSolidInsideAndClearOutside) {
  StickCanvas c(100, 80);
  c.clear(kWhite);
  for (double r : {10.0, 3.3, 1.2}) {
    SCOPED_TRACE(r);
    c.clear(kWhite);
    c.disc({50.3, 40.7}, r, kBlack);
    // the ramp's ink: the area, plus pi / 12 of a pixel for a round outline
    EXPECT_NEAR(ink(c), M_PI * r * r + M_PI / 12, 0.005 * M_PI * r * r + 0.03);
  }
  c.clear(kWhite);
  c.disc({50.3, 40.7}, 10, kBlack);
  EXPECT_EQ(coverage(c, 50, 40), 1);  // the centre's pixel
  EXPECT_EQ(coverage(c, 50, 52), 0);  // beyond the edge
  EXPECT_EQ(coverage(c, 38, 40), 0);
  // on the edge: about half covered, by the half-plane estimate 0.5 - signed distance; 0.01 is
  // that estimate's own error for a 10 px disc (its curvature, ~1/(12 r) = 0.008), the bound a
  // drawing that computed the exact area would need (this one measures 2e-7 from the estimate)
  EXPECT_NEAR(coverage(c, 60, 40), 0.5 - (std::hypot(60.5 - 50.3, 40.5 - 40.7) - 10), 0.01);
  // a dot smaller than a pixel: a pixel wide, as faint as its area is smaller
  c.clear(kWhite);
  c.disc({20.5, 20.5}, 0.3, kBlack);
  EXPECT_NEAR(ink(c), 0.36 * (M_PI / 4 + M_PI / 12), 0.03);
}

TEST(StickCanvas, ALineCoversItsAreaWithRoundCapsAndExactEdges) {
  StickCanvas c(120, 100);
  // horizontal, its axis at y = 50.25, 4 wide: the edges at 48.25 and 52.25
  c.clear(kWhite);
  c.line({20.5, 50.25}, {80.5, 50.25}, 4, kBlack);
  EXPECT_NEAR(ink(c), 60 * 4 + M_PI * 4, 1.0);
  EXPECT_NEAR(coverage(c, 50, 48), 0.75, 0.5 / 255);  // [48, 49] above 48.25
  EXPECT_NEAR(coverage(c, 50, 52), 0.25, 0.5 / 255);  // [52, 53] below 52.25
  EXPECT_EQ(coverage(c, 50, 50), 1);
  EXPECT_EQ(coverage(c, 50, 47), 0);
  EXPECT_EQ(coverage(c, 50, 53), 0);
  // the round cap: covered within the width's radius beyond the end, not beyond
  EXPECT_EQ(coverage(c, 81, 50), 1);
  EXPECT_EQ(coverage(c, 84, 50), 0);
  // any direction: the same ink
  for (double angle : {0.3, M_PI / 4, 1.2, 2.5}) {
    SCOPED_TRACE(angle);
    c.clear(kWhite);
    const Eigen::Vector2d mid(60.2, 49.9), along(std::cos(angle), std::sin(angle));
    c.line(mid - 30 * along, mid + 30 * along, 3, kBlack);
    EXPECT_NEAR(ink(c), 60 * 3 + M_PI * 2.25, 0.01 * (60 * 3 + M_PI * 2.25));
  }
  // half a pixel wide: a pixel wide at half the opacity, the same ink
  c.clear(kWhite);
  c.line({10, 10.5}, {70, 10.5}, 0.5, kBlack);
  EXPECT_NEAR(ink(c), 60 * 0.5 + M_PI / 4 * 0.5, 0.5);
  EXPECT_NEAR(coverage(c, 40, 10), 0.5, 1.0 / 255);
  // opacity blends over what is there; a colour keeps its channels
  c.clear(kWhite);
  c.disc({60, 50}, 8, Eigen::Vector3f(1, 0, 0), 0.5f);
  const Eigen::Vector3f p = c.pixel(60, 50);
  EXPECT_NEAR(p[0], 1, 1e-6);
  EXPECT_NEAR(p[1], 0.5, 1.0 / 255);
  EXPECT_NEAR(p[2], 0.5, 1.0 / 255);
  EXPECT_THROW(StickCanvas(0, 10), std::invalid_argument);
}

TEST(StickCanvas, ABoxCoversTheAreaItSharesWithEachPixel) {
  StickCanvas c(40, 30);
  c.clear(kWhite);
  c.box({10.25, 5.5}, {20.75, 8}, kBlack);
  EXPECT_NEAR(ink(c), 10.5 * 2.5, 0.05);
  EXPECT_NEAR(coverage(c, 10, 5), 0.75 * 0.5, 0.5 / 255);
  EXPECT_EQ(coverage(c, 15, 6), 1);
  EXPECT_EQ(coverage(c, 15, 8), 0);
  // text: the font's pixels as boxes, unknown characters blank
  c.clear(kWhite);
  c.text("1", {2, 20}, 2, kBlack);
  EXPECT_NEAR(ink(c), 4 * 10, 0.05);  // '1' has ten font pixels
  c.clear(kWhite);
  c.text("?", {2, 20}, 2, kBlack);
  EXPECT_EQ(ink(c), 0);
}

// The gymnast's joints by hand (q = 0 hangs down; the pictures look along +y, the axis -y at the
// viewer, so q turns counter-clockwise on screen): the pivot, joints 2, 3 and the legs' end.
std::vector<Eigen::Vector2d> gymnast_points(const Eigen::VectorXd& q) {
  const double l[3] = {0.593, 0.602, 0.879};
  std::vector<Eigen::Vector2d> p{Eigen::Vector2d::Zero()};
  double angle = 0;
  for (int i = 0; i < 3; ++i) {
    angle += q[i];
    p.push_back(p.back() + l[i] * Eigen::Vector2d(std::sin(angle), -std::cos(angle)));
  }
  return p;
}

TEST(StickFigure, TheJointDotsLieAtTheProjectedJoints) {
  const ModelPtr m = load_model(model_path("gymnast-grm1.xml"));
  const ChainInfo chain = inspect_chain(m.get());
  const int width = 640, height = 480;
  StickTrail none;
  none.instants = 0;
  RenderSettings picture;
  picture.width = width;
  picture.height = height;
  StickFigure figure(m.get(), chain, picture, none);
  const Eigen::VectorXd q = vec({0.7, -0.9, 0.5});
  const std::vector<Eigen::Vector2d> world = gymnast_points(q);
  // the renderer's framing: the circle of 1.2 reach fills the shorter side, the bar at the centre
  const double scale = height / (2 * 1.2 * chain.reach);
  const std::vector<Eigen::Vector2d> drawn = figure.points(q);
  ASSERT_EQ(drawn.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d expected = Eigen::Vector2d(width / 2.0, height / 2.0) + scale * world[i];
    EXPECT_NEAR((drawn[i] - expected).norm(), 0, 1e-9) << "point " << i;  // 2.8e-14 px measured
  }

  figure.draw(0, q);
  const StickCanvas& c = figure.canvas();
  for (size_t i = 1; i <= 2; ++i) {  // joints 2 and 3 (joint 1 is under the bar)
    SCOPED_TRACE(i);
    const Eigen::Vector2d expected = Eigen::Vector2d(width / 2.0, height / 2.0) + scale * world[i];
    // the dark pixels near it (the joint's dot; links are coloured, the picture white): their
    // coverage-weighted centre is the joint
    double sum = 0;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (int y = static_cast<int>(expected.y()) - 12; y <= expected.y() + 12; ++y) {
      for (int x = static_cast<int>(expected.x()) - 12; x <= expected.x() + 12; ++x) {
        const Eigen::Vector3f p = c.pixel(x, y);
        if (p.maxCoeff() < 0.3f) {
          sum += 1;
          centre += Eigen::Vector2d(x + 0.5, y + 0.5);
        }
      }
    }
    ASSERT_GT(sum, 50);  // a dot of radius 0.009 * 480 = 4.3 pixels
    centre /= sum;
    EXPECT_NEAR((centre - expected).norm(), 0, 0.35);
    EXPECT_LT(c.pixel(static_cast<int>(expected.x()), static_cast<int>(expected.y())).maxCoeff(),
              0.2f);
  }
  // the legs' line reaches the tip, not beyond
  const Eigen::Vector2d tip = Eigen::Vector2d(width / 2.0, height / 2.0) + scale * world[3];
  const Eigen::Vector2d leg = (world[3] - world[2]).normalized();
  const Eigen::Vector2d before = tip - 1.5 * leg, after = tip + 6 * leg;
  EXPECT_LT(c.pixel(static_cast<int>(before.x()), static_cast<int>(before.y())).minCoeff(), 0.5f);
  EXPECT_EQ(c.pixel(static_cast<int>(after.x()), static_cast<int>(after.y())), kWhite);
}

TEST(StickFigure, TheTrailIsOnTheFrameClock) {
  StickTrail trail;  // 8 instants, 3 frames apart, 60 fps
  const double t = 100.0 / 60;
  const std::vector<double> times = trail.times(t);
  ASSERT_EQ(times.size(), 8u);
  for (int j = 0; j < 8; ++j) EXPECT_EQ(times[j], static_cast<double>(100 - 3 * (8 - j)) / 60);
  const std::vector<double> frames = frame_times(0, 2, 60);
  for (double e : times) EXPECT_TRUE(std::binary_search(frames.begin(), frames.end(), e)) << e;
  EXPECT_EQ(trail.times(5.0 / 60).size(), 1u);  // only t >= 0
  EXPECT_EQ(trail.times(5.0 / 60)[0], 2.0 / 60);
  // off the clock: t - j stride / fps
  EXPECT_EQ(trail.times(0.4001).back(), 0.4001 - 3.0 / 60);
}

// The picture the recorder must have drawn at frame k, made here from the states at k / fps and
// the trail's frames, which the loop gives exactly (tests/render_test.cc, FrameLoop).
std::vector<unsigned char> expected_picture(const Scenario& scenario, const RecordSettings& s,
                                            long k) {
  const double t = static_cast<double>(k) / s.fps;
  std::vector<double> times = s.stick_trail().times(t);
  times.push_back(t);
  StickFigure figure(scenario.model.get(), scenario.chain, s.render, s.stick_trail());
  Controller controller = make_controller(scenario);
  simulate_at(scenario, controller, s.duration, times, [&](size_t i, const MotionState& state) {
    EXPECT_EQ(state.t, times[i]);
    figure.remember(state.t, state.qpos);
    if (i + 1 == times.size()) figure.draw(state.t, state.qpos);
  });
  return figure.canvas().rgb();
}

// rows from the top (a PNG as read back) to bottom first
std::vector<unsigned char> bottom_first(const testing::RgbImage& png) {
  std::vector<unsigned char> out(png.rgb.size());
  const size_t row = static_cast<size_t>(3) * png.width;
  for (int y = 0; y < png.height; ++y)
    std::copy_n(&png.rgb[row * y], row, &out[row * (png.height - 1 - y)]);
  return out;
}

// The stick style runs the loop of gymsim run: the end state bit for bit, every frame at k / fps
// with its trail's frames, the trail of the first frame reaching before `from`.
void expect_stick_frames_exact_and_run_unperturbed(const std::string& file, double duration,
                                                   double from, int fps, long snapshot_frame) {
  SCOPED_TRACE(file);
  const testing::TempDir dir;
  const Scenario scenario = load_scenario(model_path(file));
  RecordSettings s;
  s.style = "stick";
  s.duration = duration;
  s.from = from;
  s.fps = fps;
  s.render.width = 320;
  s.render.height = 240;
  s.video = (dir / "stick.mp4").string();
  s.snapshot = (dir / "stick.png").string();
  s.snapshot_time = static_cast<double>(snapshot_frame) / fps;
  Controller controller = make_controller(scenario);
  const RecordResult r = record(scenario, controller, s);
  EXPECT_EQ(r.frames, static_cast<long>(frame_times(from, duration, fps).size()));

  RunSpec spec = scenario.run_spec();
  spec.settings.duration = duration;
  spec.settings.log_dt = duration;
  Controller c2 = make_controller(scenario);
  const RunResult run = run_controller(spec, c2, {});
  EXPECT_EQ(r.status, run.status);
  EXPECT_EQ(r.sections, run.sections);
  EXPECT_EQ(r.t_end, run.t_end);
  EXPECT_EQ(r.final_state, run.final_state);  // bit for bit

  // the snapshot is the frame: drawn from the states at exactly k / fps and its trail's frames
  const testing::RgbImage png = testing::read_png(s.snapshot);
  ASSERT_EQ(png.width, 320);
  EXPECT_TRUE(bottom_first(png) == expected_picture(scenario, s, snapshot_frame));
  // and the video's frame there shows it (lossy: close, and closer than its neighbours)
  const testing::VideoInfo video = testing::read_video(s.video, true);
  const long first = static_cast<long>(std::ceil(from * fps - 1e-9));
  auto distance = [&](long k) {
    const std::vector<unsigned char>& frame = video.rgb.at(static_cast<size_t>(k - first));
    double sum = 0;
    for (size_t i = 0; i < frame.size(); ++i) sum += std::abs(frame[i] - png.rgb[i]);
    return sum / static_cast<double>(frame.size());
  };
  const double at = distance(snapshot_frame);
  EXPECT_LT(at, 1.5);
  EXPECT_LT(at, distance(snapshot_frame + 2));
  if (snapshot_frame - 2 >= first) {
    EXPECT_LT(at, distance(snapshot_frame - 2));
  }
}

TEST(StickFrameLoop, FreeMotionFramesAreExactAndTheRunUnperturbed) {
  // 1/24 s is no multiple of the 1 ms step; the first frame's trail lies before --from
  expect_stick_frames_exact_and_run_unperturbed("scenarios/free-grm1-case1.xml", 1.5, 0.5, 24, 12);
}

TEST(StickFrameLoop, DdfcFramesAreExactAndTheRunUnperturbed) {
  // GRM-II under DDFC: pulses at the crossings before 15 s
  expect_stick_frames_exact_and_run_unperturbed("scenarios/ddfc-grm2.xml", 15, 13, 30, 420);
}

using StickVideo = testing::CliTest;

const std::string kFree = "scenarios/free-grm1-case1.xml";

TEST_F(StickVideo, AnyEvenSizeReadsBackAsH264WithItsFrames) {
  // taller than the model's off-screen buffer (1920x1080): the stick style is not bound by it
  const fs::path video = dir_ / "stick.mp4", snap = dir_ / "big.png";
  Result r = gymsim("render " + model_path(kFree) + " --style stick -o " + video.string() +
                    " --duration 1 --fps 30 --size 200x1200 --stick-instants 4 --stick-every 0.1");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["style"], "stick");
  EXPECT_EQ(j["frames"], 30);
  EXPECT_EQ(j["stick_instants"], 4);
  EXPECT_NEAR(j["stick_every"].get<double>(), 0.1, 1e-15);
  const testing::VideoInfo info = testing::read_video(video.string());
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.width, 200);
  EXPECT_EQ(info.height, 1200);
  EXPECT_EQ(info.frames, 30);
  // a snapshot alone, wider than the buffer; stick_every 0.05 s rounded to a whole frame at 24 fps
  r = gymsim("render " + model_path(kFree) + " --style stick --snapshot " + snap.string() +
             " --snapshot-time 0.5 --size 2400x600 --fps 24");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["stick_every"].get<double>(), 1.0 / 24, 1e-15);
  const testing::RgbImage png = testing::read_png(snap.string());
  EXPECT_EQ(png.width, 2400);
  EXPECT_EQ(png.height, 600);

  // a snapshot off the frame clock has its trail too: more ink than the pose alone
  auto ink_at = [&](const std::string& instants) {
    const Result s =
        gymsim("render " + model_path(kFree) + " --style stick --snapshot " + snap.string() +
               " --snapshot-time 1.2345 --size 480x360 " + "--stick-instants " + instants);
    EXPECT_EQ(s.code, 0) << s.err;
    long n = 0;
    for (unsigned char v : testing::read_png(snap.string()).rgb) n += v < 235;
    return n;
  };
  EXPECT_GT(ink_at("8"), 2 * ink_at("0"));
}

TEST_F(StickVideo, BadStyleOrStickSettingsAreOneLineErrors) {
  const fs::path video = dir_ / "v.mp4";
  const std::string render = "render " + model_path(kFree) + " --duration 0.5 -o " + video.string();
  expect_one_line_error(render + " --style cartoon", "--style 'cartoon': must be video or stick",
                        video, 1);
  expect_one_line_error(render + " --style stick --stick-instants 65", "--stick-instants", video,
                        1);
  expect_one_line_error(render + " --style stick --stick-instants=-1", "--stick-instants", video,
                        1);
  expect_one_line_error(render + " --style stick --stick-every 0", "--stick-every", video, 1);
  expect_one_line_error(render + " --style stick --stick-every nan", "--stick-every", video);
  expect_one_line_error(render + " --style stick --size 8x8", "--size", video, 1);
  expect_one_line_error(render + " --style stick --size 8000x720", "16..7680", video, 1);
  expect_one_line_error(render + " --style stick --size 321x240", "even", video, 1);
  // the 3-D style keeps the off-screen buffer's bound
  expect_one_line_error(render + " --size 2400x600", "off-screen buffer", video, 1);
}

}  // namespace
}  // namespace gymsim
