// Bad input on the command line, table-driven across the subcommands: each case is a command
// line, its exit status (1 bad input, 2 a command line that does not parse), what its one
// stderr line must say, and the output that must not appear. Also the hostile but valid
// genmodel names and sources, and --version.
#include <gtest/gtest.h>
#include <unistd.h>

#include <regex>
#include <string>
#include <vector>

#include "plugins/mujoco/mujoco_handles.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using testing::CliTest;
using testing::model_path;
using testing::Result;
using testing::slurp;

struct Case {
  std::string args;  // {dir}: the test's directory, {models}: the shipped models
  int code;
  std::string says;
  std::string out;  // the file or directory that must not appear ("" none), under {dir}
};

// the section state of the GRM-I orbit, and the common starts of the commands
const std::string kState =
    " --state=-3.141592653589793,0,0,7.483,-0.2782233231022236,4.383192015319024";
const std::string kFree = "{models}/scenarios/free-grm1-case1.xml";
const std::string kDdfc = "{models}/scenarios/ddfc-grm1-case1.xml";
const std::string kRobot = "{models}/gymnast-grm1.xml";
const std::string kRun = " --duration 1 --out {dir}/o";
const std::string kSweep = " --vary initial.qvel.0=7:8:2 --duration 0.5 -o {dir}/s.csv";
const std::string kLinks = "'1,0,1,0.5;1,0,1,0.5'";

class BadInputCli : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    write("empty.xml", "");
    const std::string robot = slurp(model_path("gymnast-grm1.xml"));
    write("truncated.xml", robot.substr(0, robot.size() / 2));
    write("not-mjcf.xml", "m,I,l,a\n1,0,1,0.5\n");
    write("not-mujoco.xml", "<robot name='r'><link name='a'/></robot>");
    fs::create_directories(dir_ / "adir");
    write("includes-dir.xml", "<mujoco><include file='adir'/></mujoco>");
  }

  std::string expand(std::string s) const {
    s = std::regex_replace(s, std::regex(R"(\{dir\})"), dir_.string());
    return std::regex_replace(s, std::regex(R"(\{models\})"), GYMSIM_MODELS_DIR);
  }

  void expect_all(const std::vector<Case>& cases) {
    for (const Case& c : cases) {
      const fs::path out = c.out.empty() ? fs::path() : dir_ / c.out;
      expect_one_line_error(expand(c.args), expand(c.says), out, c.code);
    }
  }
};

TEST_F(BadInputCli, ModelFiles) {
  expect_all({
      {"run {dir}/missing.xml" + kRun, 1, "cannot load {dir}/missing.xml: no such file", "o"},
      {"shoot {dir}/empty.xml --qd1 7", 1, "cannot load {dir}/empty.xml", ""},
      {"linearize {dir}/truncated.xml" + kState, 1, "cannot load {dir}/truncated.xml", ""},
      {"lyapunov {dir}/not-mjcf.xml" + kState + " --duration 1", 1, "cannot load", ""},
      {"run {dir}/not-mujoco.xml" + kRun, 1, "not-mujoco.xml: not a planar chain of hinges", "o"},
      {"sweep {dir}/adir" + kSweep, 1, "cannot load {dir}/adir: is a directory", "s.csv"},
      {"render {dir}/adir -o {dir}/v.mp4", 1, "is a directory", "v.mp4"},
      {"stick {dir}/missing.xml -o {dir}/p.png", 1, "no such file", "p.png"},
      {"run {dir}/includes-dir.xml" + kRun, 1,
       "include adir (from {dir}/includes-dir.xml): is a directory", "o"},
      {"shoot /dev/null --qd1 7", 1, "cannot load /dev/null: not a regular file", ""},
  });
}

// permissions do not bind root: as root (setup and CI), gymsim runs as nobody for this case
TEST_F(BadInputCli, UnreadableModel) {
  if (::geteuid() == 0) run_unprivileged();
  const fs::path p = write("secret.xml", slurp(model_path("gymnast-grm1.xml")));
  fs::permissions(p, fs::perms::none);
  // the unprivileged gymsim runs at all (else the case below would pass for another reason)
  const Result version = gymsim("--version");
  ASSERT_EQ(version.code, 0) << version.err;
  expect_one_line_error("shoot " + p.string() + " --qd1 7", "cannot read: Permission denied", {},
                        1);
}

TEST_F(BadInputCli, Parameters) {
  expect_all({
      {"run " + kFree + " --set no.such=1" + kRun, 1, "parameter no.such is unknown", "o"},
      {"render " + kFree + " --set no.such=1 -o {dir}/v.mp4", 1, "parameter no.such is unknown",
       "v.mp4"},
      {"stick " + kFree + " --set no.such=1 -o {dir}/p.png", 1, "parameter no.such is unknown",
       "p.png"},
      {"sweep " + kFree + " --set no.such=1" + kSweep, 1, "parameter no.such is unknown", "s.csv"},
      // a bad axis is one line, not a progress line and then the error
      {"sweep " + kFree + " --vary nosuch.param=0:1:3 -o {dir}/s.csv", 1,
       "sweep point 0 (nosuch.param=0): parameter nosuch.param is unknown", "s.csv"},
      {"run " + kFree + " --set run.duration=nan" + kRun, 1,
       "parameter run.duration: not a finite number: 'nan'", "o"},
      {"run " + kFree + " --set run.duration=1e308" + kRun, 1,
       "parameter run.duration = 1e+308 is outside [0, 1e+07]", "o"},
      // a whole number beyond an int (it would wrap), or not whole
      {"run " + kFree + " --set section.joint=4294967297" + kRun, 1,
       "parameter section.joint = 4294967297 is outside [0, 2147483647]", "o"},
      {"run " + kFree + " --set section.joint=1e300" + kRun, 1,
       "parameter section.joint = 1e+300 is outside [0, 2147483647]", "o"},
      {"run " + kFree + " --set section.joint=1.5" + kRun, 1,
       "parameter section.joint = 1.5 must be a whole number", "o"},
      {"run {models}/scenarios/composite-acrobot.xml --set composite.center_joint=4294967297" +
           kRun,
       1, "parameter composite.center_joint = 4294967297 is outside [1, 2147483647]", "o"},
      // a start MuJoCo would call diverged (beyond mjMAXVAL)
      {"run " + kFree + " --set initial.qvel=-1e308,0,0" + kRun, 1,
       "parameter initial.qvel.0 = -1e+308 is outside [-1e+10, 1e+10]", "o"},
      {"render " + kFree + " --set initial.qvel.0=inf -o {dir}/v.mp4", 1,
       "parameter initial.qvel.0: not a finite number: 'inf'", "v.mp4"},
      {"stick " + kFree + " --set initial.qpos.0=nan -o {dir}/p.png", 1,
       "parameter initial.qpos.0: not a finite number", "p.png"},
      {"run " + kFree + " --set initial.qpos.7=1" + kRun, 1,
       "initial.qpos: component 7 is out of range (size 3)", "o"},
      {"run {models}/scenarios/composite-acrobot.xml --set composite.theta=1e308" + kRun, 1,
       "parameter composite.theta = 1e+308 is outside", "o"},
      {"run {models}/scenarios/composite-acrobot.xml --set composite.k.1=-inf" + kRun, 1,
       "parameter composite.k.1: not a finite number", "o"},
      {"run " + kFree + " --set initial.qpos=1,2" + kRun, 1,
       "parameter initial.qpos needs 3 value(s), got 2", "o"},
      {"render " + kFree + " --set initial.qvel=1,2,3,4 -o {dir}/v.mp4", 1,
       "parameter initial.qvel needs 3 value(s), got 4", "v.mp4"},
      {"sweep " + kFree + " --set initial.qpos=1" + kSweep, 1,
       "parameter initial.qpos needs 3 value(s), got 1", "s.csv"},
      {"run " + kDdfc + " --set ddfc.orbit_guess=1" + kRun, 1,
       "parameter ddfc.orbit_guess needs 2 value(s), got 1", "o"},
      {"run " + kFree + " --set run.duration" + kRun, 1, "--set expects name=value", "o"},
  });
}

// the DDFC design's parameters are named as the user gave them, as linearize's flags are
TEST_F(BadInputCli, PulseLengthsAndTheDesignOrbit) {
  const std::string pulse = "s must be from one model timestep (0.001 s) to 1 s";
  expect_all({
      {"linearize " + kRobot + kState + " --tau 0", 1, "--tau = 0 " + pulse, ""},
      {"linearize " + kRobot + kState + " --tau 1e-300", 1, "--tau = 1e-300 " + pulse, ""},
      {"linearize " + kRobot + kState + " --tau 1e308", 1, "--tau = 1e+308 " + pulse, ""},
      {"linearize " + kRobot + kState + " --tau nan", 1, "--tau = nan " + pulse, ""},
      {"linearize " + kRobot + kState + " --tau 0.9", 1,
       "--tau = 0.9 s must be shorter than the return time to the section, T = 0.700033 s", ""},
      {"run " + kDdfc + " --set ddfc.tau=0" + kRun, 1, "ddfc.tau = 0 " + pulse, "o"},
      {"run " + kDdfc + " --set ddfc.tau=1e-300" + kRun, 1, "ddfc.tau = 1e-300 " + pulse, "o"},
      {"run " + kDdfc + " --set ddfc.tau=1e308" + kRun, 1, "ddfc.tau = 1e+308 " + pulse, "o"},
      {"run " + kDdfc + " --set ddfc.tau=0.9" + kRun, 1,
       "ddfc.tau = 0.9 s must be shorter than the return time", "o"},
      {"sweep " + kDdfc + " --set ddfc.tau=1e-300" + kSweep, 1, "ddfc.tau = 1e-300 " + pulse,
       "s.csv"},
      {"run " + kDdfc + " --set ddfc.orbit_qd1=0" + kRun, 1,
       "gymsim: parameter ddfc.orbit_qd1 must be a finite, non-zero rate", "o"},
      {"render " + kDdfc + " --set ddfc.orbit_qd1=0 -o {dir}/v.mp4", 1,
       "gymsim: parameter ddfc.orbit_qd1 must be", "v.mp4"},
      {"shoot " + kRobot + " --qd1 0", 1, "gymsim: --qd1 must be a finite, non-zero rate", ""},
  });
}

TEST_F(BadInputCli, NumbersOfOtherOptions) {
  expect_all({
      {"lyapunov " + kRobot + " --state=1,2 --duration 1", 1, "--state needs 6 values", ""},
      {"lyapunov " + kRobot + kState + " --duration 1e308", 1, "--duration", ""},
      {"linearize " + kRobot + " --state=-3.14159,0,0,7.483", 1, "needs 6 values", ""},
      {"shoot " + kRobot + " --qd1 7.483 --guess 1", 1, "--guess needs 2 values", ""},
      {"shoot " + kRobot + " --qd1 7.483 --tol -1", 1, "--tol must be > 0", ""},
      {"render " + kFree + " --size 100 -o {dir}/v.mp4", 1, "--size '100': expected WxH", "v.mp4"},
      {"render " + kFree + " --size 301x201 -o {dir}/v.mp4", 1,
       "--size 301x201: width and height must be even (H.264 yuv420p)", "v.mp4"},
      {"stick " + kFree + " --size 0x100 -o {dir}/p.png", 1,
       "--size 0x100: width and height must be positive", "p.png"},
      {"stick " + kFree + " --size 4000x100 -o {dir}/p.png", 1,
       "--size 4000x100 is larger than the model's off-screen buffer 1920x1080", "p.png"},
      {"stick " + kFree + " --size 99999999999x2 -o {dir}/p.png", 1, "out of range", "p.png"},
      {"sweep " + kFree + kSweep + " --shard 0/4294967297", 1,
       "--shard 0/4294967297: expected I/N, whole numbers with 0 <= I < N", "s.csv"},
      {"sweep " + kFree + kSweep + " --shard 2/2", 1, "--shard 2/2: expected I/N", "s.csv"},
      {"sweep " + kFree + kSweep + " --shard=-1/2", 1, "--shard -1/2: expected I/N", "s.csv"},
      {"sweep " + kFree + kSweep + " --shard 1", 1, "--shard 1: expected I/N", "s.csv"},
      {"sweep " + kFree + " --vary initial.qvel.0=7:8 --samples 2 --seed=-1 -o {dir}/s.csv", 2,
       "--seed: -1 is not a seed: a whole number from 0 to 18446744073709551615", "s.csv"},
      {"sweep " + kFree +
           " --vary initial.qvel.0=7:8 --samples 2 --seed 18446744073709551616 -o {dir}/s.csv",
       2, "is not a seed", "s.csv"},
      {"sweep " + kFree + kSweep + " --threads 10000", 1, "--threads = 10000 must be from 1 to",
       "s.csv"},
      {"sweep " + kFree + kSweep + " --threads=-1", 1, "--threads = -1 must be from 1 to", "s.csv"},
      {"linearize " + kRobot + kState + " --threads=-1", 1, "--threads = -1 must be from 1 to", ""},
      {"linearize " + kRobot + kState + " --threads 10000", 1,
       "--threads = 10000 must be from 1 to", ""},
      {"linearize " + kRobot + kState + " --threads x", 2, "--threads", ""},
      // meaningless values: refused with the valid range
      {"bench --duration 0", 1, "--duration = 0 is outside [1, 3600] [s]", ""},
      {"bench --duration -1", 1, "--duration = -1 is outside [1, 3600] [s]", ""},
      {"linearize " + kRobot + kState + " --input-step 1e-300", 1,
       "--input-step = 1e-300 is outside [1e-08, 100]", ""},
      {"linearize " + kRobot + kState + " --input-step 1e300", 1,
       "--input-step = 1e+300 is outside [1e-08, 100]", ""},
      {"lyapunov " + kRobot + " --state=1e300,0,0,0,0,0 --history {dir}/h.csv", 1,
       "--state component 0 = 1e+300 is outside [-1e+10, 1e+10]", "h.csv"},
      {"lyapunov " + kRobot + " --state=0,0,0,0,nan,0", 1, "--state: not a finite number", ""},
  });
}

// messages that name the parameter at fault, in the user's terms
TEST_F(BadInputCli, MessagesNameWhatToChange) {
  write("binary.xml", std::string("<mujoco>\0\x01\x02</mujoco>", 20));
  const std::string euler = slurp(model_path("gymnast-grm1.xml"));
  write("euler.xml",
        std::regex_replace(euler, std::regex("integrator=\"RK4\""), "integrator=\"Euler\""));
  expect_all({
      {"run " + kDdfc + kRun + " --set ddfc.epsilon=0", 1,
       "parameter ddfc.epsilon = 0 is outside (0, inf]", "o"},
      {"run " + kDdfc + kRun + " --set section.direction=-1", 1,
       "did not cross the section q1 = -3.14159 with q decreasing again", "o"},
      {"run " + kDdfc + kRun + " --set ddfc.design_model={dir}/euler.xml", 1,
       "ddfc.design_model: {dir}/euler.xml integrates with Euler", "o"},
      {"render " + kDdfc + " --duration 1 --compare-set ddfc.epsilon=0 -o {dir}/v.mp4", 1,
       "the right-hand run (--compare-set): parameter ddfc.epsilon", "v.mp4"},
      {"run {dir}/binary.xml" + kRun, 1, "not an XML file (binary data: a zero byte at offset 8)",
       "o"},
      {"stick " + kFree + " --duration 0.3 -o {dir}/p.png", 1, "no full revolution", "p.png"},
  });
}

// a diverging start: exit 3, one line, no history written
TEST_F(BadInputCli, ALyapunovRunThatDivergesSaysSoInOneLine) {
  expect_one_line_error(
      expand("lyapunov " + kRobot +
             " --state=0,0,0,1e9,1e9,1e9 --history {dir}/h.csv --png {dir}/h.png"),
      "lyapunov: the motion diverged after 0 s", dir_ / "h.csv", 3);
  EXPECT_FALSE(fs::exists(dir_ / "h.png"));
}

// outputs and values that could only fail after the work are refused before it
TEST_F(BadInputCli, FiguresAndListsAreCheckedFirst) {
  expect_all({
      {"sweep " + kFree +
           " --vary initial.qvel.0=7:8:2 --vary initial.qvel.1=0:1:2 --vary initial.qvel.2=4:5:2 "
           "--duration 0.3 -o {dir}/s.csv --png {dir}/b.png",
       1, "--png draws the basin of one or two --vary quantities, not 3", "s.csv"},
      {"sweep " + kFree + kSweep + " --png {dir}/no/b.png", 1, "cannot write {dir}/no/b.png",
       "s.csv"},
      {"sweep " + kFree + " --vary initial.qvel.0=7:nan:2 -o {dir}/s.csv", 1,
       "--vary initial.qvel.0: not a finite number: 'nan'", "s.csv"},
      {"lyapunov " + kRobot + kState + " --duration 1 --history {dir}/h.csv --png {dir}/no/l.png",
       1, "cannot write {dir}/no/l.png", "h.csv"},
      {"render " + kFree + " --duration 1 --snapshot-time 0.5 -o {dir}/v.mp4", 1,
       "--snapshot-time needs --snapshot FILE.png", "v.mp4"},
      {"shoot " + kRobot + " --qd1 7.483 --guess nan,1", 1, "--guess: not a finite number: 'nan'",
       ""},
      {"lyapunov " + kRobot + " --state=1,x --duration 1", 1, "--state: not a number: 'x'", ""},
  });
}

TEST_F(BadInputCli, Genmodel) {
  const std::string out = " -o {dir}/robot.xml";
  std::string links65;
  for (int i = 0; i < 65; ++i) links65 += "1,0,1,0.5;";
  expect_all({
      {"genmodel --links '" + links65 + "'" + out, 1, "--links gives 65 links; at most 64",
       "robot.xml"},
      {"genmodel --links '1e308,0,1,0.5;1,0,1,0.5'" + out, 1,
       "link 1: mass m must be in [1e-06, 1e+06] kg", "robot.xml"},
      {"genmodel --links '1,1e13,1,0.5;1,0,1,0.5'" + out, 1,
       "link 1: inertia I must be in [0, 1e+12] kg m^2", "robot.xml"},
      {"genmodel --links '1,0,1,0.5;1,0,1e4,0.5'" + out, 1,
       "link 2: length l must be in [0.001, 1000] m", "robot.xml"},
      {"genmodel --links '1,0,1,nan;1,0,1,0.5'" + out, 1, "not a finite number", "robot.xml"},
      {"genmodel --links " + kLinks + " --gravity 1e308" + out, 1,
       "--gravity = 1e+308 must be in (0, 1000] m/s^2", "robot.xml"},
      {"genmodel --links " + kLinks + " --gravity nan" + out, 1, "--gravity = nan must be in",
       "robot.xml"},
      {"genmodel --links " + kLinks + " --name \"$(printf 'a\\tb')\"" + out, 1,
       "--name must not contain control characters", "robot.xml"},
      {"genmodel --links '1e-6,0,1e-3,0.001;1e6,0,1e-3,0.001'" + out, 1,
       "the chain diverges at t = ", "robot.xml"},
  });
}

TEST_F(BadInputCli, CommandLines) {
  expect_all({
      {"frobnicate", 2, "gymsim: unknown subcommand 'frobnicate' (one of: run, shoot, genmodel",
       ""},
      {"--frob", 2, "gymsim: unknown option '--frob' before the subcommand", ""},
      {"", 2, "A subcommand is required", ""},
      {"run", 2, "scenario is required", ""},
      {"run " + kFree + " --duration abc --out {dir}/o", 2, "--duration", "o"},
  });
}

// a name and a source that would break the file's XML are written so that MuJoCo reads them back
TEST_F(BadInputCli, GenmodelNameAndSourceRoundTrip) {
  const fs::path out = dir_ / "robot.xml";
  const std::string name = R"(a"b<c>&d'e --> f)";
  const Result r = gymsim("genmodel --links " + kLinks + " --name '" +
                          std::regex_replace(name, std::regex("'"), R"('\'')") +
                          "' --source 'x --> <y/> --- <!-- end-' -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const ModelPtr m = load_model(out.string());
  EXPECT_EQ(std::string(m->names), name);  // the model's name comes first
  const std::string xml = slurp(out);
  const size_t open = xml.find("<!--"), close = xml.find("-->");
  ASSERT_NE(close, std::string::npos);
  EXPECT_EQ(xml.substr(open + 4, close - open - 4).find("--"), std::string::npos);
  EXPECT_NE(xml.find("source: x - -> <y/> - - - <!- - end- "), std::string::npos) << xml;
  const Result run =
      gymsim("run " + out.string() + " --duration 0.2 --out " + (dir_ / "r").string());
  EXPECT_EQ(run.code, 0) << run.err;
}

TEST_F(BadInputCli, VersionIsTheProjectVersion) {
  const Result r = gymsim("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "gymsim " GYMSIM_VERSION "\n");
  EXPECT_EQ(r.err, "");
}

}  // namespace
}  // namespace gymsim
