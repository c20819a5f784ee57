// genmodel's robots against the shipped files: same dynamics for Tables 1 and 3,
// and the chain checks that any generated robot passes.
#include <gtest/gtest.h>

#include <random>

#include "plugins/mujoco/chain.h"
#include "plugins/mujoco/model_builder.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;

// max relative difference of M and qfrc_bias between two models over random states
double max_dynamics_difference(const mjModel* a, const mjModel* b, int states) {
  EXPECT_EQ(a->nv, b->nv);
  const int n = a->nv;
  DataPtr da = make_data(a), db = make_data(b);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-10, 10);
  std::vector<mjtNum> Ma(n * n), Mb(n * n);
  double worst = 0;
  for (int s = 0; s < states; ++s) {
    for (int i = 0; i < n; ++i) {
      da->qpos[i] = db->qpos[i] = angle(rng);
      da->qvel[i] = db->qvel[i] = rate(rng);
    }
    mj_forward(a, da.get());
    mj_forward(b, db.get());
    mj_fullM(a, Ma.data(), da->qM);
    mj_fullM(b, Mb.data(), db->qM);
    const Eigen::Map<Eigen::VectorXd> ma(Ma.data(), n * n), mb(Mb.data(), n * n);
    const Eigen::Map<Eigen::VectorXd> ba(da->qfrc_bias, n), bb(db->qfrc_bias, n);
    worst = std::max(worst, (ma - mb).norm() / ma.norm());
    worst = std::max(worst, (ba - bb).norm() / (ba.norm() + 1));
  }
  return worst;
}

TEST(Genmodel, TablesOneAndThreeMatchTheShippedRobots) {
  struct Case {
    const char* file;
    std::vector<LinkParams> links;
  };
  const std::vector<Case> cases = {
      {"gymnast-grm1.xml",
       {{6.06, 0.193, 0.593, 0.299}, {33.4, 1.80, 0.602, 0.245}, {20.7, 1.56, 0.879, 0.377}}},
      {"gymnast-grm2.xml",
       {{5.4, 0.15, 0.58, 0.31}, {29.5, 1.93, 0.50, 0.20}, {18.5, 1.03, 0.79, 0.33}}},
  };
  for (const Case& c : cases) {
    ChainSpec spec;
    spec.links = c.links;
    const ModelPtr generated = load_model_from_string(chain_mjcf(spec), "generated");
    const ModelPtr shipped = load_model(model_path(c.file));
    // the same numbers through the same compiler: equal up to rounding
    EXPECT_LT(max_dynamics_difference(generated.get(), shipped.get(), 100), 1e-14) << c.file;
    EXPECT_EQ(generated->opt.integrator, mjINT_RK4);
    EXPECT_DOUBLE_EQ(generated->opt.timestep, 0.001);
  }
}

TEST(Genmodel, ConventionsPlaceTheChainDownOrUp) {
  ChainSpec spec;
  spec.links = {{1, 0, 1, 1}, {1, 0, 1, 1}};
  spec.convention = Convention::chain;
  ChainInfo up = inspect_chain(load_model_from_string(chain_mjcf(spec), "up").get());
  EXPECT_EQ(up.convention, Convention::chain);
  EXPECT_DOUBLE_EQ(up.top_angle, 0.0);
  spec.convention = Convention::gymnast;
  ChainInfo down = inspect_chain(load_model_from_string(chain_mjcf(spec), "down").get());
  EXPECT_EQ(down.convention, Convention::gymnast);
  EXPECT_DOUBLE_EQ(down.top_angle, -M_PI);
  EXPECT_EQ(down.n, 2);
  ASSERT_EQ(down.u_lower.size(), 1);
  EXPECT_EQ(down.u_lower[0], -INFINITY);
  EXPECT_EQ(down.u_upper[0], INFINITY);
  EXPECT_FALSE(down.u_limited);
}

TEST(Genmodel, AnyNumberOfLinks) {
  for (int n = 2; n <= 7; ++n) {
    ChainSpec spec;
    for (int i = 0; i < n; ++i) spec.links.push_back({1.0 + i, 0.01 * (i + 1), 0.5, 0.2});
    const ModelPtr m = load_model_from_string(chain_mjcf(spec), "n-link");
    const ChainInfo info = inspect_chain(m.get());
    EXPECT_EQ(info.n, n);
    EXPECT_EQ(m->nu, n - 1);
  }
}

TEST(Genmodel, RejectsBadLinks) {
  EXPECT_THROW(parse_links("1,2,3"), std::invalid_argument);
  EXPECT_THROW(parse_links("1,2,3,nan"), std::invalid_argument);
  ChainSpec spec;
  spec.links = {{1, 0, 1, 0.5}, {0, 0, 1, 0.5}};
  EXPECT_THROW(chain_mjcf(spec), std::invalid_argument);
  spec.links = {{1, 0, 1, 0.5}, {1, -1, 1, 0.5}};
  EXPECT_THROW(chain_mjcf(spec), std::invalid_argument);
  spec.links = {{1, 0, 1, 0.5}};
  EXPECT_THROW(chain_mjcf(spec), std::invalid_argument);
}

}  // namespace
}  // namespace gymsim
