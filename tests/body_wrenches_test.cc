// BodyWrenches (plugin/body_wrenches.h) against its definition: the same forces and torques
// handed to mj_applyFT one by one. Known answer: the generalized force J^T F is linear, so
// the per-body sum about the centre of mass must give the same qfrc; only the order of the
// additions differs. Tolerance 1e-12 of the largest entry: each entry is a sum of a few dozen
// products of O(1) numbers, a few units in the last place (2.2e-16) each, far below 1e-12,
// and a wrong lever arm or a dropped force shows at O(1).
#include "dualhex/plugin/body_wrenches.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

namespace dualhex::plugin {
namespace {

// Six bodies in a chain of hinges and balls on a free base: every dof feels every force.
constexpr char kChain[] = R"(
<mujoco>
  <worldbody>
    <body name="b1" pos="0 0 1"><freejoint/><geom size="0.1" mass="1"/>
      <body name="b2" pos="0.2 0 0"><joint type="hinge" axis="0 1 0"/><geom size="0.05" mass="0.3"/>
        <body name="b3" pos="0.2 0.1 0"><joint type="ball"/><geom size="0.05" mass="0.3"/>
          <body name="b4" pos="0 0.2 0.1"><joint type="hinge" axis="1 0 0"/><geom size="0.05" mass="0.2"/>
            <body name="b5" pos="0.1 0 0.2"><joint type="hinge" axis="0 0 1"/><geom size="0.05" mass="0.2"/>
              <body name="b6" pos="0 0.1 0.1"><joint type="hinge" axis="1 1 0"/><geom size="0.05" mass="0.1"/>
              </body></body></body></body></body></body>
  </worldbody>
</mujoco>)";

struct Case {
  int body;
  double f[3], t[3], p[3];
};

class BodyWrenchesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char err[1000] = "";
    mjSpec* spec = mj_parseXMLString(kChain, nullptr, err, sizeof err);
    ASSERT_NE(spec, nullptr) << err;
    m_ = mj_compile(spec, nullptr);
    mj_deleteSpec(spec);
    ASSERT_NE(m_, nullptr);
    d_ = mj_makeData(m_);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < m_->nq; ++i) d_->qpos[i] += 0.3 * u(rng);
    mju_normalize4(d_->qpos + 3);
    mj_forward(m_, d_);
  }
  void TearDown() override {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  std::vector<Case> cases(int nbodies, int n) const {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Case> out;
    for (int k = 0; k < n; ++k) {
      Case c;
      c.body = 1 + k % nbodies;
      const mjtNum* x = d_->xipos + 3 * c.body;
      for (int i = 0; i < 3; ++i) {
        c.f[i] = 5.0 * u(rng);
        c.t[i] = 0.5 * u(rng);
        c.p[i] = x[i] + 0.2 * u(rng);  // a point near the body (rotor sites sit 0.1-0.2 m out)
      }
      out.push_back(c);
    }
    return out;
  }
  // qfrc_passive from the cases: one by one through mj_applyFT, or through BodyWrenches.
  std::vector<double> one_by_one(const std::vector<Case>& cs) {
    mju_zero(d_->qfrc_passive, m_->nv);
    for (Case c : cs) {
      mjtNum zero[3] = {0, 0, 0};
      mj_applyFT(m_, d_, c.f, zero, c.p, c.body, d_->qfrc_passive);
      mj_applyFT(m_, d_, zero, c.t, d_->xipos + 3 * c.body, c.body, d_->qfrc_passive);
    }
    return std::vector<double>(d_->qfrc_passive, d_->qfrc_passive + m_->nv);
  }
  std::vector<double> summed(const std::vector<Case>& cs) {
    mju_zero(d_->qfrc_passive, m_->nv);
    BodyWrenches w;
    for (const Case& c : cs) {
      w.add_force_at(m_, d_, c.body, c.f, c.p);
      w.add_torque(m_, d_, c.body, c.t);
    }
    w.apply(m_, d_);
    return std::vector<double>(d_->qfrc_passive, d_->qfrc_passive + m_->nv);
  }
  static void expect_close(const std::vector<double>& a, const std::vector<double>& b) {
    double scale = 0.0;
    for (double x : a) scale = std::max(scale, std::abs(x));
    ASSERT_GT(scale, 0.1);
    for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12 * scale) << "dof " << i;
  }
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
};

// Three bodies, as the vehicles use it: 14 forces and torques, summed in 3 slots.
TEST_F(BodyWrenchesTest, ThreeBodiesGiveTheGeneralizedForceOfEachForce) {
  const std::vector<Case> cs = cases(3, 14);
  expect_close(one_by_one(cs), summed(cs));
}

// Six bodies: four slots, then the fifth and sixth body go to MuJoCo directly. Nothing is lost.
TEST_F(BodyWrenchesTest, BodiesBeyondTheSlotsAreAppliedDirectly) {
  const std::vector<Case> cs = cases(6, 24);
  expect_close(one_by_one(cs), summed(cs));
}

// The lever arm matters: the same force at another point gives another generalized force
// (the test above would pass for a sum that ignored the points only if all points coincided).
TEST_F(BodyWrenchesTest, ForcesOffTheCentreOfMassCarryTheirMoment) {
  std::vector<Case> cs = cases(3, 3);
  const std::vector<double> a = summed(cs);
  for (Case& c : cs) c.p[0] += 0.1;
  const std::vector<double> b = summed(cs);
  double diff = 0.0;
  for (size_t i = 0; i < a.size(); ++i) diff = std::max(diff, std::abs(a[i] - b[i]));
  EXPECT_GT(diff, 0.05);
}

}  // namespace
}  // namespace dualhex::plugin
