// Tests of dynamic_kick::LegIK on urdf/kid_humanoid.urdf (DYNAMIC_KICK_URDF) and on two other
// 6-DoF legs defined below (one with the closed form, one without).
#include <gtest/gtest.h>
#include <urdf/model.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "dynamic_kick/leg_ik.h"
#include "kid_robot.h"

using dynamic_kick::CentreOfMass;
using dynamic_kick::LegIK;
using dynamic_kick::LegIKConfig;
using dynamic_kick::Side;
using Eigen::Isometry3d;
using Eigen::Vector3d;

using kid_robot::kidConfig;
using kid_robot::kidUrdf;
using kid_robot::readFile;

namespace {

double positionError(const Isometry3d& a, const Isometry3d& b) { return (a.translation() - b.translation()).norm(); }
double orientationError(const Isometry3d& a, const Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// A random configuration within the limits, in a kicking-relevant range.
LegIK::LegJoints randomKickConfig(const LegIK& ik, Side side, std::mt19937& rng) {
  // hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll
  const double lo[6] = {-0.4, -0.4, -1.4, 0.05, -1.1, -0.4};
  const double hi[6] = {0.4, 0.4, 0.6, 2.0, 0.8, 0.4};
  LegIK::LegJoints q;
  for (int i = 0; i < 6; ++i) {
    const double a = std::max(lo[i], ik.lowerLimits(side)[i]);
    const double b = std::min(hi[i], ik.upperLimits(side)[i]);
    q[i] = std::uniform_real_distribution<double>(a, b)(rng);
  }
  return q;
}

struct RoundTripStats {
  int n = 0, ok = 0, within = 0;
  double worst_pos = 0, worst_rot = 0;
};

RoundTripStats roundTrip(LegIK& ik, Side side, int n, unsigned seed,
                         LegIK::LegJoints (*gen)(const LegIK&, Side, std::mt19937&)) {
  std::mt19937 rng(seed);
  RoundTripStats s;
  LegIK::LegResult res;
  for (int k = 0; k < n; ++k) {
    const auto q = gen(ik, side, rng);
    const Isometry3d target = ik.forward(side, q);
    if (k % 2 == 0) ik.resetWarmStart();  // half from the neutral seed, half warm-started from a far pose
    ++s.n;
    if (!ik.solveLeg(side, target, res)) continue;
    ++s.ok;
    for (int i = 0; i < 6; ++i) {
      EXPECT_GE(res.q[i], ik.lowerLimits(side)[i] - 1e-9);
      EXPECT_LE(res.q[i], ik.upperLimits(side)[i] + 1e-9);
    }
    const Isometry3d got = ik.forward(side, res.q);
    const double pe = positionError(got, target), re = orientationError(got, target);
    s.worst_pos = std::max(s.worst_pos, pe);
    s.worst_rot = std::max(s.worst_rot, re);
    if (pe <= 1e-3 && re <= 1e-2) ++s.within;
  }
  return s;
}

class KidHumanoid : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(kidUrdf().empty()) << "cannot read " << DYNAMIC_KICK_URDF;
    ik = std::make_unique<LegIK>(kidUrdf(), kidConfig());
  }
  std::unique_ptr<LegIK> ik;
};

}  // namespace

TEST_F(KidHumanoid, ClosedFormAvailable) {
  EXPECT_TRUE(ik->hasClosedForm(Side::Left));
  EXPECT_TRUE(ik->hasClosedForm(Side::Right));
}

TEST_F(KidHumanoid, RoundTripTenThousandPosesPerLeg) {
  for (Side side : {Side::Left, Side::Right}) {
    const RoundTripStats s = roundTrip(*ik, side, 10000, side == Side::Left ? 1 : 2, randomKickConfig);
    std::printf("  %s leg: %d/%d solved within 1 mm and 0.01 rad; worst %.2e m, %.2e rad\n",
                dynamic_kick::sideName(side), s.within, s.n, s.worst_pos, s.worst_rot);
    EXPECT_GE(s.within, static_cast<int>(0.999 * s.n))
        << dynamic_kick::sideName(side) << ": " << s.within << "/" << s.n << " within 1 mm, 0.01 rad";
    EXPECT_EQ(s.ok, s.within) << "a solve reported ok outside the tolerance";
    EXPECT_LE(s.worst_pos, 1e-3);
    EXPECT_LE(s.worst_rot, 1e-2);
  }
}

TEST_F(KidHumanoid, OutOfReachIsAFailureWithReason) {
  LegIK::LegResult res;
  Isometry3d far = Isometry3d::Identity();
  far.translation() << 0.0, 0.055, -1.0;  // 1 m below the hip
  EXPECT_FALSE(ik->solveLeg(Side::Left, far, res));
  EXPECT_NE(res.reason.find("out of reach"), std::string::npos) << res.reason;
  EXPECT_GT(res.position_error, 0.5);
  far.translation() << 1.0, -0.055, -0.3;  // 1 m in front
  EXPECT_FALSE(ik->solveLeg(Side::Right, far, res));
  EXPECT_FALSE(res.reason.empty());
  EXPECT_GT(res.position_error, 1e-3);
  // A reachable point with an impossible orientation (sole upside down) fails too.
  Isometry3d flipped = ik->forward(Side::Left, ik->neutral(Side::Left));
  flipped.linear() = Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
  flipped.translation().z() += 0.1;
  EXPECT_FALSE(ik->solveLeg(Side::Left, flipped, res));
  EXPECT_FALSE(res.reason.empty());
  EXPECT_TRUE(res.position_error > 1e-3 || res.orientation_error > 1e-2);
  // The both-leg solve names the failing foot.
  LegIK::Result both;
  Isometry3d trunk = Isometry3d::Identity();
  trunk.translation() << 0, -0.055, 0.40;
  Isometry3d flying = Isometry3d::Identity();
  flying.translation() << 1.0, -0.11, 0.0;
  EXPECT_FALSE(ik->solve(Side::Left, trunk, flying, both));
  EXPECT_NE(both.reason.find("flying foot (right)"), std::string::npos) << both.reason;
  EXPECT_EQ(both.reason.find("support foot"), std::string::npos) << both.reason;
}

TEST_F(KidHumanoid, StandingPose) {
  // kid_humanoid.yaml: base_link 0.42 m above the soles, feet 0.11 m apart.
  Isometry3d trunk = Isometry3d::Identity();
  trunk.translation() << 0, -0.055, 0.42;
  Isometry3d flying = Isometry3d::Identity();
  flying.translation() << 0, -0.11, 0;
  LegIK::Result res;
  ASSERT_TRUE(ik->solve(Side::Left, trunk, flying, res)) << res.reason;
  const double expected[6] = {0, 0, -0.4252, 0.8477, -0.4225, 0};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(res.left[i], expected[i], 5e-3) << ik->jointNames(Side::Left)[i];
    EXPECT_NEAR(res.right[i], expected[i], 5e-3) << ik->jointNames(Side::Right)[i];
  }
}

TEST_F(KidHumanoid, BothLegsConsistentWithForwardKinematics) {
  // Reachable both-leg goals made by forward kinematics from random kick-range configurations: the
  // trunk in the support sole and the flying sole in the support sole, as the kick engine sends them.
  std::mt19937 rng(7);
  LegIK::Result res;
  int solved = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const Side support = k % 2 ? Side::Right : Side::Left;
    const Side flying_side = dynamic_kick::otherSide(support);
    if (k % 100 == 0) ik->resetWarmStart();
    const Isometry3d s_in_base = ik->forward(support, randomKickConfig(*ik, support, rng));
    const Isometry3d f_in_base = ik->forward(flying_side, randomKickConfig(*ik, flying_side, rng));
    const Isometry3d trunk = s_in_base.inverse();
    const Isometry3d flying = trunk * f_in_base;
    if (!ik->solve(support, trunk, flying, res)) {
      ADD_FAILURE() << "pose " << k << " not solved: " << res.reason;
      continue;
    }
    ++solved;
    const LegIK::LegJoints& qs = support == Side::Left ? res.left : res.right;
    const LegIK::LegJoints& qf = support == Side::Left ? res.right : res.left;
    const Isometry3d support_in_base = ik->forward(support, qs);
    const Isometry3d flying_in_base = ik->forward(flying_side, qf);
    EXPECT_LE(positionError(support_in_base.inverse(), trunk), 1e-3);
    EXPECT_LE(orientationError(support_in_base.inverse(), trunk), 1e-2);
    const Isometry3d flying_got = support_in_base.inverse() * flying_in_base;
    EXPECT_LE(positionError(flying_got, flying), 1e-3);
    EXPECT_LE(orientationError(flying_got, flying), 1e-2);
  }
  EXPECT_GE(solved, static_cast<int>(0.999 * n));
}

TEST_F(KidHumanoid, CheckingStateDoesNotDisturbLiveWarmStart) {
  // The same live sequence with and without solves on a separate state in between.
  std::mt19937 rng(3);
  std::vector<Isometry3d> targets, others;
  for (int k = 0; k < 50; ++k) {
    targets.push_back(ik->forward(Side::Left, randomKickConfig(*ik, Side::Left, rng)));
    others.push_back(ik->forward(Side::Left, randomKickConfig(*ik, Side::Left, rng)));
  }
  LegIK::LegResult r;
  std::vector<LegIK::LegJoints> plain, interleaved;
  ik->resetWarmStart();
  for (const auto& t : targets) {
    ik->solveLeg(Side::Left, t, r);
    plain.push_back(r.q);
  }
  ik->resetWarmStart();
  auto state = ik->makeState();
  for (size_t k = 0; k < targets.size(); ++k) {
    ik->solveLeg(Side::Left, targets[k], r);
    interleaved.push_back(r.q);
    LegIK::LegResult other;
    ik->solveLeg(Side::Left, others[k], other, *state);
  }
  EXPECT_EQ(plain, interleaved);
}

TEST_F(KidHumanoid, CentreOfMass) {
  urdf::Model model;
  ASSERT_TRUE(model.initString(kidUrdf()));
  double mass = 0;
  for (const auto& kv : model.links_)
    if (kv.second->inertial) mass += kv.second->inertial->mass;
  std::map<std::string, double> standing = {{"LHipPitch", -0.4252}, {"LKnee", 0.8477}, {"LAnklePitch", -0.4225},
                                            {"RHipPitch", -0.4252}, {"RKnee", 0.8477}, {"RAnklePitch", -0.4225},
                                            {"LShoulderRoll", 0.15}, {"RShoulderRoll", -0.15},
                                            {"LElbow", -0.6}, {"RElbow", -0.6}, {"NoSuchJoint", 1.0}};
  const CentreOfMass com = ik->centreOfMass(standing);
  EXPECT_NEAR(com.mass, mass, 1e-9);
  EXPECT_NEAR(ik->totalMass(), mass, 1e-9);
  EXPECT_GT(mass, 0.5);
  LegIK::LegJoints ql{0, 0, -0.4252, 0.8477, -0.4225, 0};
  const Isometry3d l = ik->forward(Side::Left, ql), r = ik->forward(Side::Right, ql);
  EXPECT_LT(com.position.y(), l.translation().y());  // between the feet
  EXPECT_GT(com.position.y(), r.translation().y());
  EXPECT_LT(std::abs(com.position.x() - l.translation().x()), 0.09);  // over the soles (0.18 m long)
  EXPECT_GT(com.position.z(), l.translation().z());
  EXPECT_LT(com.position.z(), 0.3);
  // Moving a leg moves the centre of mass the same way.
  std::map<std::string, double> kick = standing;
  kick["RHipPitch"] = -1.2;  // swing the right leg forward
  EXPECT_GT(ik->centreOfMass(kick).position.x(), com.position.x());
  // Missing joints stand at 0: an empty map is the zero configuration.
  EXPECT_NEAR(ik->centreOfMass({}).mass, mass, 1e-9);
}

TEST_F(KidHumanoid, ConfigErrors) {
  LegIKConfig c = kidConfig();
  c.left_sole = "no_such_sole";
  try {
    LegIK bad(kidUrdf(), c);
    FAIL() << "no throw for an unknown sole frame";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_sole"), std::string::npos) << e.what();
  }
  c = kidConfig();
  std::swap(c.right_joints[1], c.right_joints[2]);
  try {
    LegIK bad(kidUrdf(), c);
    FAIL() << "no throw for joints out of order";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("do not match"), std::string::npos) << e.what();
  }
  c = kidConfig();
  c.base_link = "nowhere";
  EXPECT_THROW(LegIK(kidUrdf(), c), std::runtime_error);
  EXPECT_THROW(LegIK("<robot", kidConfig()), std::runtime_error);
  EXPECT_THROW(dynamic_kick::sideFromString("middle"), std::invalid_argument);
  const LegIKConfig from_chains = LegIK::configFromChains(kidUrdf(), "base_link", "l_sole", "r_sole");
  EXPECT_EQ(from_chains.left_joints, kidConfig().left_joints);
  EXPECT_EQ(from_chains.right_joints, kidConfig().right_joints);
}

// ---- Other legs: the solver must not depend on kid_humanoid's geometry ----
namespace {

// A leg of 6 revolute joints with the given axes and origins (each link 0.3 kg); fixed sole at the end.
std::string legUrdf(const char* axes[6], const double origins[6][3], double sole_z) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?><robot name=\"other\"><link name=\"base_link\"/>";
  for (const char* side : {"l", "r"}) {
    const double y = side[0] == 'l' ? 1 : -1;
    std::string parent = "base_link";
    for (int i = 0; i < 6; ++i) {
      const std::string link = std::string(side) + "_link" + std::to_string(i);
      s << "<link name=\"" << link << "\"><inertial><mass value=\"0.3\"/>"
        << "<inertia ixx=\"1e-3\" iyy=\"1e-3\" izz=\"1e-3\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
        << "<joint name=\"" << side << "_j" << i << "\" type=\"revolute\"><parent link=\"" << parent
        << "\"/><child link=\"" << link << "\"/><origin xyz=\"" << origins[i][0] << " "
        << y * origins[i][1] << " " << origins[i][2] << "\" rpy=\"0 0 0\"/><axis xyz=\"" << axes[i]
        << "\"/><limit lower=\"" << (i == 3 ? -2.5 : -1.5) << "\" upper=\"" << (i == 3 ? 0.0 : 1.5)
        << "\" effort=\"1\" velocity=\"1\"/></joint>";
      parent = link;
    }
    s << "<link name=\"" << side << "_sole\"/><joint name=\"" << side << "_sole_joint\" type=\"fixed\"><parent link=\""
      << parent << "\"/><child link=\"" << side << "_sole\"/><origin xyz=\"0.01 0 " << sole_z << "\" rpy=\"0 0 0\"/></joint>";
  }
  s << "</robot>";
  return s.str();
}

LegIK::LegJoints randomWithinLimits(const LegIK& ik, Side side, std::mt19937& rng) {
  LegIK::LegJoints q;
  for (int i = 0; i < 6; ++i) {
    const double lo = ik.lowerLimits(side)[i], hi = ik.upperLimits(side)[i];
    const double m = 0.2 * (hi - lo);  // keep off the limits a little
    q[i] = std::uniform_real_distribution<double>(lo + m, hi - m)(rng);
  }
  return q;
}

}  // namespace

TEST(OtherLegs, ClosedFormWithOtherAxisOrder) {
  // Hip yaw-pitch-roll intersecting, knee bending the other way (negative), ankle roll-pitch.
  const char* axes[6] = {"0 0 1", "0 1 0", "1 0 0", "0 1 0", "1 0 0", "0 1 0"};
  const double origins[6][3] = {{0.01, 0.07, -0.05}, {0, 0, -0.03}, {0, 0, 0}, {0.0, 0.01, -0.22}, {0, 0, -0.21}, {0, 0, 0}};
  const std::string xml = legUrdf(axes, origins, -0.05);
  LegIK ik(xml, LegIK::configFromChains(xml, "base_link", "l_sole", "r_sole"));
  EXPECT_TRUE(ik.hasClosedForm(Side::Left));
  EXPECT_TRUE(ik.hasClosedForm(Side::Right));
  for (Side side : {Side::Left, Side::Right}) {
    const RoundTripStats s = roundTrip(ik, side, 3000, 11, randomWithinLimits);
    EXPECT_GE(s.within, static_cast<int>(0.999 * s.n)) << s.within << "/" << s.n;
    EXPECT_EQ(s.ok, s.within);
  }
  EXPECT_NEAR(ik.centreOfMass({}).mass, 12 * 0.3, 1e-9);
}

TEST(OtherLegs, NoClosedFormFallsBackToIterative) {
  // Hip pitch offset 2 cm forward of the roll axis: the hip axes do not intersect.
  const char* axes[6] = {"0 0 1", "1 0 0", "0 1 0", "0 1 0", "0 1 0", "1 0 0"};
  const double origins[6][3] = {{0, 0.06, -0.03}, {0, 0, -0.04}, {0.02, 0, 0}, {0, 0, -0.2}, {0, 0, -0.2}, {0, 0, 0}};
  const std::string xml = legUrdf(axes, origins, -0.04);
  LegIK ik(xml, LegIK::configFromChains(xml, "base_link", "l_sole", "r_sole"));
  EXPECT_FALSE(ik.hasClosedForm(Side::Left));
  const RoundTripStats s = roundTrip(ik, Side::Left, 2000, 5, randomWithinLimits);
  EXPECT_GE(s.within, static_cast<int>(0.99 * s.n)) << s.within << "/" << s.n;
  EXPECT_EQ(s.ok, s.within);
  LegIK::LegResult res;
  Isometry3d far = Isometry3d::Identity();
  far.translation() << 0, 0.06, -1.2;
  EXPECT_FALSE(ik.solveLeg(Side::Left, far, res));
  EXPECT_FALSE(res.reason.empty());
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
