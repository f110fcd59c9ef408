// Tests of dynamic_kick::LegSelfCollision and LegTrajectoryChecker on urdf/kid_humanoid.urdf
// (DYNAMIC_KICK_URDF) and on a biped written below with other link and joint names, other sizes and
// other shapes (a box turned by rpy, cylinders, a sphere, an STL mesh): nothing is robot-specific.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <unistd.h>

#include "dynamic_kick/self_collision.h"
#include "dynamic_kick/trajectory_check.h"
#include "kid_robot.h"

using dynamic_kick::ExcludedPair;
using dynamic_kick::LegAngles;
using dynamic_kick::LegDistance;
using dynamic_kick::LegIK;
using dynamic_kick::LegIKConfig;
using dynamic_kick::LegSelfCollision;
using dynamic_kick::LegTrajectoryChecker;
using dynamic_kick::Side;
using dynamic_kick::TrajectoryFailure;
using dynamic_kick::TrajectorySample;
using dynamic_kick::TrajectoryVerdict;
using Eigen::Isometry3d;

using kid_robot::kidConfig;
using kid_robot::kidUrdf;
using kid_robot::readFile;

namespace {

// urdf/kid_humanoid.yaml's standing pose (soles 0.16 m apart)
LegSelfCollision::Options kidOptions() {
  LegSelfCollision::Options o;
  o.standing_joints = {{"LHipRoll", 0.0807},     {"LHipPitch", -0.4179},  {"LKnee", 0.8331},
                       {"LAnklePitch", -0.4153}, {"LAnkleRoll", -0.0807}, {"RHipRoll", -0.0807},
                       {"RHipPitch", -0.4179},   {"RKnee", 0.8331},       {"RAnklePitch", -0.4153},
                       {"RAnkleRoll", 0.0807}};
  return o;
}

// ---- another biped: pelvis, 0.2 m between the hips, 0.5 m legs, 0.22 x 0.12 m feet ----
// `foot_geometry` replaces the left foot's collision geometry, `extra` adds links and joints.
std::string bipedUrdf(const std::string& foot_geometry = "", const std::string& extra = "") {
  std::ostringstream u;
  u << "<?xml version=\"1.0\"?><robot name=\"walker\"><link name=\"pelvis\">"
       "<collision><origin xyz=\"0 0 0.2\"/><geometry><box size=\"0.15 0.3 0.2\"/></geometry></collision></link>";
  const auto joint = [&](const std::string& name, const std::string& type, const std::string& parent,
                         const std::string& child, const std::string& xyz, const std::string& axis) {
    u << "<joint name=\"" << name << "\" type=\"" << type << "\"><parent link=\"" << parent << "\"/><child link=\""
      << child << "\"/><origin xyz=\"" << xyz << "\"/>";
    if (type != "fixed") u << "<axis xyz=\"" << axis << "\"/><limit lower=\"-1.5\" upper=\"1.5\" effort=\"10\" velocity=\"5\"/>";
    u << "</joint>";
  };
  const auto link = [&](const std::string& name, const std::string& collision) {
    u << "<link name=\"" << name << "\"><inertial><mass value=\"0.5\"/><inertia ixx=\"1e-3\" ixy=\"0\" ixz=\"0\" "
         "iyy=\"1e-3\" iyz=\"0\" izz=\"1e-3\"/></inertial>"
      << collision << "</link>";
  };
  for (const std::string side : {"left", "right"}) {
    const std::string y = side == "left" ? "0.1" : "-0.1";
    const std::string p = side + "_";
    joint(p + "hip_z", "revolute", "pelvis", p + "hip_z_link", "0 " + y + " -0.05", "0 0 1");
    link(p + "hip_z_link", "");
    joint(p + "hip_x", "revolute", p + "hip_z_link", p + "hip_x_link", "0 0 -0.05", "1 0 0");
    link(p + "hip_x_link", "");
    joint(p + "hip_y", "revolute", p + "hip_x_link", p + "thigh", "0 0 0", "0 1 0");
    // a box given lying along y and turned upright by the origin's rpy
    link(p + "thigh", "<collision><origin xyz=\"0 0 -0.125\" rpy=\"1.5707963 0 0\"/><geometry><box size=\"0.07 "
                      "0.25 0.07\"/></geometry></collision>");
    joint(p + "knee", "revolute", p + "thigh", p + "shin", "0 0 -0.25", "0 1 0");
    link(p + "shin", "<collision><origin xyz=\"0 0 -0.125\"/><geometry><cylinder radius=\"0.03\" "
                     "length=\"0.25\"/></geometry></collision>");
    joint(p + "ankle_y", "revolute", p + "shin", p + "ankle_link", "0 0 -0.25", "0 1 0");
    link(p + "ankle_link", "");
    joint(p + "ankle_x", "revolute", p + "ankle_link", p + "foot_link", "0 0 0", "1 0 0");
    const std::string box = "<geometry><box size=\"0.22 0.12 0.02\"/></geometry>";
    link(p + "foot_link", "<collision><origin xyz=\"0 0 -0.03\"/>" +
                              (side == "left" && !foot_geometry.empty() ? foot_geometry : box) + "</collision>");
    joint(p + "sole_joint", "fixed", p + "foot_link", p + "sole_frame", "0 0 -0.04", "");
    link(p + "sole_frame", "");
    joint(p + "toe_joint", "fixed", p + "sole_frame", p + "toe_cap", "0.11 0 0", "");
    link(p + "toe_cap", "<collision><origin xyz=\"0 0 0.01\"/><geometry><sphere radius=\"0.015\"/></geometry></collision>");
  }
  u << extra << "</robot>";
  return u.str();
}

LegIKConfig bipedConfig() {
  LegIKConfig c;
  c.base_link = "pelvis";
  c.left_sole = "left_sole_frame";
  c.right_sole = "right_sole_frame";
  for (const char* j : {"hip_z", "hip_x", "hip_y", "knee", "ankle_y", "ankle_x"}) {
    c.left_joints.push_back(std::string("left_") + j);
    c.right_joints.push_back(std::string("right_") + j);
  }
  return c;
}

// The biped's left foot moved sideways by rolling at the hip and back at the ankle (the foot stays flat).
LegAngles bipedLeftRoll(double roll) {
  LegAngles q{};
  q[1] = roll;
  q[5] = -roll;
  return q;
}

LegAngles join(const LegIK::LegJoints& left, const LegIK::LegJoints& right) {
  LegAngles q;
  std::copy(left.begin(), left.end(), q.begin());
  std::copy(right.begin(), right.end(), q.begin() + 6);
  return q;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

void printExcluded(const char* robot, const LegSelfCollision& c) {
  std::printf("  %s: %d pairs checked, %zu excluded\n", robot, c.checkedPairs(), c.excludedPairs().size());
  for (const ExcludedPair& e : c.excludedPairs())
    std::printf("    excluded %s - %s: %s\n", e.left_link.c_str(), e.right_link.c_str(), e.reason.c_str());
}

// A binary (or ASCII) STL of an axis-aligned box centred at the origin.
std::string writeBoxStl(double x, double y, double z, bool ascii = false) {
  char path[] = "/tmp/test_self_collision_XXXXXX.stl";
  const int fd = mkstemps(path, 4);
  if (fd < 0) return "";
  close(fd);
  const float hx = x / 2, hy = y / 2, hz = z / 2;
  const float c[8][3] = {{-hx, -hy, -hz}, {hx, -hy, -hz}, {hx, hy, -hz}, {-hx, hy, -hz},
                         {-hx, -hy, hz},  {hx, -hy, hz},  {hx, hy, hz},  {-hx, hy, hz}};
  const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                            {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  std::ofstream f(path, std::ios::binary);
  if (ascii) {
    f << "solid box\n";
    for (const auto& t : faces) {
      f << " facet normal 0 0 0\n  outer loop\n";
      for (int k : t) f << "   vertex " << c[k][0] << " " << c[k][1] << " " << c[k][2] << "\n";
      f << "  endloop\n endfacet\n";
    }
    f << "endsolid box\n";
    return path;
  }
  const char header[80] = "box";
  f.write(header, 80);
  const uint32_t n = 12;
  f.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : faces) {
    const float normal[3] = {0, 0, 0};
    f.write(reinterpret_cast<const char*>(normal), 12);
    for (int k : t) f.write(reinterpret_cast<const char*>(c[k]), 12);
    const uint16_t attr = 0;
    f.write(reinterpret_cast<const char*>(&attr), 2);
  }
  return path;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
TEST(KidSelfCollision, LinksOfEachLegFromTheUrdf) {
  const LegSelfCollision c(kidUrdf(), kidConfig(), kidOptions());
  // every link below the hip with a <collision>, fixed children (cleats) included; the hip and ankle
  // links have visuals only
  for (const char* l : {"l_upper_leg", "l_lower_leg", "l_foot", "l_cleat_fl", "l_cleat_br"})
    EXPECT_TRUE(contains(c.links(Side::Left), l)) << l;
  for (const char* l : {"r_upper_leg", "r_lower_leg", "r_foot", "r_cleat_fr"})
    EXPECT_TRUE(contains(c.links(Side::Right), l)) << l;
  EXPECT_EQ(c.links(Side::Left).size(), 7u);
  EXPECT_EQ(c.links(Side::Right).size(), 7u);
  EXPECT_FALSE(contains(c.links(Side::Left), "torso"));
  printExcluded("kid_humanoid", c);
  // The legs meet only at base_link (two hip joints apart) and stand 5 cm apart: nothing excluded.
  EXPECT_TRUE(c.excludedPairs().empty());
  EXPECT_EQ(c.checkedPairs(), 49 + 14);   // and each leg link against the torso
}

TEST(KidSelfCollision, ForwardKinematicsAgreesWithLegIK) {
  const LegSelfCollision c(kidUrdf(), kidConfig(), kidOptions());
  const LegIK ik(kidUrdf(), kidConfig());
  std::mt19937 rng(3);
  for (int n = 0; n < 200; ++n) {
    LegAngles q;
    LegIK::LegJoints l, r;
    for (int i = 0; i < 6; ++i) {
      l[i] = std::uniform_real_distribution<double>(ik.lowerLimits(Side::Left)[i], ik.upperLimits(Side::Left)[i])(rng);
      r[i] = std::uniform_real_distribution<double>(ik.lowerLimits(Side::Right)[i], ik.upperLimits(Side::Right)[i])(rng);
    }
    q = join(l, r);
    EXPECT_TRUE(c.linkPose("l_sole", q).isApprox(ik.forward(Side::Left, l), 1e-12));
    EXPECT_TRUE(c.linkPose("r_sole", q).isApprox(ik.forward(Side::Right, r), 1e-12));
  }
  EXPECT_THROW(c.linkPose("torso", LegAngles{}), std::invalid_argument);
}

TEST(KidSelfCollision, StandingPoseIsFree) {
  const LegSelfCollision c(kidUrdf(), kidConfig(), kidOptions());
  const LegDistance d = c.distance(c.standingAngles());
  std::printf("  standing: %.4f m (%s - %s)\n", d.distance, d.left_link.c_str(), d.right_link.c_str());
  // hips 0.11 m apart, thighs 0.06 m wide and rolled out a little (the feet, 0.16 m apart and
  // 0.106 m wide, are 0.054 m apart)
  EXPECT_NEAR(d.distance, 0.0514, 0.001);
  EXPECT_EQ(d.left_link, "l_upper_leg");
  EXPECT_EQ(d.right_link, "r_upper_leg");
  LegDistance closest;
  auto ws = c.makeWorkspace();
  EXPECT_FALSE(c.closerThan(c.standingAngles(), 0.01, closest, *ws));
}

TEST(KidSelfCollision, CrossedLegIsReportedWithTheTwoLinks) {
  const LegSelfCollision c(kidUrdf(), kidConfig(), kidOptions());
  // The left hip rolls inward far enough to drive the left leg into the right one: the shins cross
  // deepest.
  LegAngles q = c.standingAngles();
  q[1] = -0.35;  // LHipRoll
  q[5] = 0.35;   // LAnkleRoll keeps the foot flat
  const LegDistance d = c.distance(q);
  std::printf("  crossed: %.4f m (%s - %s)\n", d.distance, d.left_link.c_str(), d.right_link.c_str());
  EXPECT_LT(d.distance, -0.02);
  EXPECT_EQ(d.left_link, "l_lower_leg");
  EXPECT_EQ(d.right_link, "r_lower_leg");
  // closerThan stops at the first pair found below the minimum (nearest boxes first)
  LegDistance closest;
  auto ws = c.makeWorkspace();
  EXPECT_TRUE(c.closerThan(q, 0.0, closest, *ws));
  EXPECT_TRUE(contains(c.links(Side::Left), closest.left_link));
  EXPECT_TRUE(contains(c.links(Side::Right), closest.right_link));
  EXPECT_LT(closest.distance, 0.0);

  // Hip yaw turns the 0.18 m long left foot about the hip's vertical axis: its heel swings into the
  // right foot (with a little inward roll, 1.5 cm deep).
  LegAngles yawed = c.standingAngles();
  yawed[0] = 0.8;   // LHipYaw
  yawed[1] = -0.2;  // LHipRoll
  const LegDistance y = c.distance(yawed);
  std::printf("  yawed: %.4f m (%s - %s)\n", y.distance, y.left_link.c_str(), y.right_link.c_str());
  EXPECT_LT(y.distance, -0.01);
  EXPECT_EQ(y.left_link, "l_foot");
  EXPECT_EQ(y.right_link, "r_foot");
  EXPECT_TRUE(c.closerThan(yawed, 0.0, closest, *ws));
}

TEST(KidSelfCollision, CloserThanAgreesWithTheExactDistance) {
  // The box bounds only skip work: the verdict equals the one from the exact smallest distance.
  const LegSelfCollision c(kidUrdf(), kidConfig(), kidOptions());
  auto ws = c.makeWorkspace();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int colliding = 0;
  for (int n = 0; n < 2000; ++n) {
    LegAngles q = c.standingAngles();
    for (double& a : q) a += u(rng);
    const LegDistance d = c.distance(q, *ws);
    for (double min : {0.0, 0.005, 0.02}) {
      LegDistance closest;
      const bool hit = c.closerThan(q, min, closest, *ws);
      ASSERT_EQ(hit, d.distance < min || d.distance <= 0) << "pose " << n << " min " << min << " exact " << d.distance;
      if (!hit) EXPECT_GE(closest.distance, d.distance - 1e-12);
      colliding += hit && min == 0.0;
    }
  }
  std::printf("  %d of 2000 random poses intersect\n", colliding);
  EXPECT_GT(colliding, 20);  // the sample covers both verdicts
}

// Where the legs are apart at a, their distance after the 12 angles go straight from a to b is at least
// the distance at a less motionBound(a, b) (what the trajectory check relies on where that is still
// positive): on random pairs of poses, near and far apart, on the robot given.
void expectMotionBoundHolds(const LegSelfCollision& c, unsigned seed) {
  auto ws = c.makeWorkspace();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int proved = 0;
  double used = 0.0;
  for (int n = 0; n < 3000; ++n) {
    LegAngles a = c.standingAngles(), b;
    for (double& x : a) x += u(rng);
    const double step = std::array<double, 4>{0.005, 0.02, 0.1, 0.4}[n % 4];
    for (size_t i = 0; i < a.size(); ++i) b[i] = a[i] + step * 2 * u(rng);
    const double da = c.distance(a, *ws).distance, bound = c.motionBound(a, b);
    if (!(da - bound > 0)) continue;
    const double db = c.distance(b, *ws).distance;
    ASSERT_GE(db, da - bound - 1e-9) << "pose " << n << ": " << da << " -> " << db << ", bound " << bound;
    ++proved;
    used = std::max(used, (da - db) / bound);
  }
  std::printf("  %d pose pairs proved apart; at most %.0f%% of the bound used\n", proved, 100 * used);
  EXPECT_GT(proved, 300);   // the sample covers the case
}

TEST(KidSelfCollision, MotionBoundBoundsTheChangeOfDistance) {
  const LegSelfCollision c(kidUrdf(), kidConfig(), kidOptions());
  const LegAngles& reach = c.jointReach();
  // the hip's joints reach the whole leg (0.2 m and more), the ankle's the foot only
  for (int s = 0; s < 2; ++s) {
    EXPECT_GT(reach[6 * s], 0.2);
    EXPECT_GT(reach[6 * s], reach[6 * s + 5]);
    EXPECT_GT(reach[6 * s + 5], 0.05);
  }
  expectMotionBoundHolds(c, 11);
}

// ---------------------------------------------------------------------------------------------------
TEST(OtherBiped, WorksFromItsUrdfAlone) {
  const LegSelfCollision c(bipedUrdf(), bipedConfig());
  EXPECT_EQ(c.links(Side::Left), (std::vector<std::string>{"left_thigh", "left_shin", "left_foot_link", "left_toe_cap"}));
  EXPECT_EQ(c.links(Side::Right).size(), 4u);
  EXPECT_FALSE(contains(c.links(Side::Left), "pelvis"));
  printExcluded("walker", c);
  EXPECT_TRUE(c.excludedPairs().empty());
  EXPECT_EQ(c.checkedPairs(), 16 + 8);   // and each leg link against the pelvis
  // straight legs: the feet (0.12 m wide, 0.2 m apart) are nearest
  const LegDistance d = c.distance(LegAngles{});
  EXPECT_NEAR(d.distance, 0.08, 1e-6);
  EXPECT_EQ(d.left_link, "left_foot_link");
  EXPECT_EQ(d.right_link, "right_foot_link");
  // the sole frame from the URDF alone: hip 0.1 m below the pelvis, 0.5 m of leg, 0.04 m of foot
  EXPECT_TRUE(c.linkPose("left_sole_frame", LegAngles{}).translation().isApprox(Eigen::Vector3d(0, 0.1, -0.64)));
  // the crossed left leg intersects the right one, the shin deepest
  const LegDistance crossed = c.distance(bipedLeftRoll(-0.5));
  EXPECT_LT(crossed.distance, 0.0);
  EXPECT_EQ(crossed.left_link, "left_shin");
}

TEST(OtherBiped, ThighBoxIsTurnedByTheOriginRpy) {
  // The thigh's box is given 0.25 m long in y and turned upright by the origin's roll of 90 degrees:
  // 0.07 m wide, the thighs 0.13 m apart. (Without the rpy the thighs would overlap.) The feet are
  // turned on edge (ankle roll 1.5) so that the thighs are the nearest pair.
  const LegSelfCollision c(bipedUrdf(), bipedConfig());
  LegAngles q{};
  q[5] = 1.5;  // both feet turn outward
  q[11] = -1.5;
  const LegDistance d = c.distance(q);
  EXPECT_EQ(d.left_link, "left_thigh");
  EXPECT_EQ(d.right_link, "right_thigh");
  EXPECT_NEAR(d.distance, 0.13, 1e-4);
}

TEST(OtherBiped, AdjacencyRule) {
  const LegSelfCollision c(bipedUrdf(), bipedConfig());
  EXPECT_TRUE(c.adjacent("left_foot_link", "left_sole_frame"));  // fixed
  EXPECT_TRUE(c.adjacent("left_foot_link", "left_toe_cap"));     // two fixed joints: one rigid body
  EXPECT_TRUE(c.adjacent("left_thigh", "left_shin"));            // one movable joint (the knee)
  EXPECT_TRUE(c.adjacent("left_ankle_link", "left_toe_cap"));    // one movable, then fixed
  EXPECT_FALSE(c.adjacent("left_shin", "left_foot_link"));       // two movable joints (the ankle)
  EXPECT_FALSE(c.adjacent("left_hip_z_link", "right_hip_z_link"));  // two hip joints apart
  EXPECT_FALSE(c.adjacent("left_toe_cap", "left_toe_cap"));
  EXPECT_THROW(c.adjacent("left_toe_cap", "nose"), std::invalid_argument);
}

// A link with one collision box, fixed to `parent` at `xyz`: URDF text to add to bipedUrdf's.
std::string fixedBox(const std::string& parent, const std::string& name, const std::string& xyz,
                     const std::string& size) {
  return "<joint name=\"" + name + "_joint\" type=\"fixed\"><parent link=\"" + parent + "\"/><child link=\"" +
         name + "\"/><origin xyz=\"" + xyz + "\"/></joint><link name=\"" + name +
         "\"><collision><geometry><box size=\"" + size + "\"/></geometry></collision></link>";
}

TEST(OtherBiped, LegAgainstTheTrunk) {
  // A belly box fixed to the pelvis, ahead of and below the hips: clear of the legs standing, in the
  // way of a thigh swung forward (a trunk the planner did not see: the simulated thigh stopped on it).
  const std::string belly = fixedBox("pelvis", "belly", "0.12 0 -0.15", "0.04 0.3 0.1");
  const LegSelfCollision c(bipedUrdf("", belly), bipedConfig());
  printExcluded("walker + belly", c);
  EXPECT_EQ(c.trunkLinks(), (std::vector<std::string>{"pelvis", "belly"}));
  EXPECT_TRUE(c.excludedPairs().empty());
  EXPECT_EQ(c.checkedPairs(), 16 + 2 * 8);   // left x right, and each leg link against each trunk link
  LegDistance closest;
  auto ws = c.makeWorkspace();
  EXPECT_FALSE(c.closerThan(LegAngles{}, 0.01, closest, *ws));
  LegAngles swung{};
  swung[2] = -1.2;   // the left hip pitch: the thigh forward
  EXPECT_TRUE(c.closerThan(swung, 0.01, closest, *ws));
  EXPECT_EQ(closest.left_link, "left_thigh");
  EXPECT_EQ(closest.right_link, "belly");
  const LegDistance d = c.distance(swung);
  EXPECT_LT(d.distance, 0.0);
  EXPECT_EQ(d.right_link, "belly");
}

TEST(OtherBiped, PairTouchingWhenStandingIsExcluded) {
  // A guard fixed to the left foot reaching over to the right foot, touching it when standing.
  const std::string guard = fixedBox("left_foot_link", "left_guard", "0 -0.1 -0.03", "0.05 0.081 0.01");
  const LegSelfCollision c(bipedUrdf("", guard), bipedConfig());
  printExcluded("walker + guard", c);
  EXPECT_TRUE(contains(c.links(Side::Left), "left_guard"));
  ASSERT_EQ(c.excludedPairs().size(), 1u);
  const ExcludedPair& e = c.excludedPairs()[0];
  EXPECT_EQ(e.left_link, "left_guard");
  EXPECT_EQ(e.right_link, "right_foot_link");
  EXPECT_LT(e.standing_distance, 0.01);
  EXPECT_NE(e.reason.find("when standing"), std::string::npos) << e.reason;
  EXPECT_EQ(c.checkedPairs(), 5 * 4 - 1 + 9);   // and the 9 leg links against the pelvis
  // the guard's other pairs are still checked: standing is clear (the excluded pair is not measured)
  LegDistance closest;
  auto ws = c.makeWorkspace();
  EXPECT_FALSE(c.closerThan(LegAngles{}, 0.01, closest, *ws));
  // a larger exclusion distance excludes more pairs: the feet (0.08 m apart) and the guard's pairs
  // with the right shin (0.039 m) and foot; every excluded pair is nearer than the distance
  LegSelfCollision::Options wide;
  wide.exclusion_distance = 0.085;
  const LegSelfCollision c2(bipedUrdf("", guard), bipedConfig(), wide);
  printExcluded("walker + guard, exclusion 0.085 m", c2);
  EXPECT_EQ(c2.excludedPairs().size(), 3u);
  for (const ExcludedPair& x : c2.excludedPairs()) EXPECT_LT(x.standing_distance, 0.085);
  EXPECT_EQ(c2.checkedPairs() + static_cast<int>(c2.excludedPairs().size()), 20 + 9);
}

TEST(OtherBiped, StandingPoseFromTheOptions) {
  // Standing with the legs rolled in 5 mm short of touching: the feet pair is excluded at 0.01 m.
  LegSelfCollision::Options o;
  const double roll = std::asin(0.075 / 0.5);
  o.standing_joints = {{"left_hip_x", -roll}, {"left_ankle_x", roll}};
  const LegSelfCollision c(bipedUrdf(), bipedConfig(), o);
  EXPECT_DOUBLE_EQ(c.standingAngles()[1], -roll);
  printExcluded("walker, feet 5 mm apart standing", c);
  ASSERT_EQ(c.excludedPairs().size(), 1u);
  EXPECT_EQ(c.excludedPairs()[0].left_link, "left_foot_link");
  EXPECT_EQ(c.excludedPairs()[0].right_link, "right_foot_link");
  EXPECT_NEAR(c.excludedPairs()[0].standing_distance, 0.005, 1e-3);
}

TEST(OtherBiped, MinDistanceChangesTheVerdict) {
  const LegSelfCollision c(bipedUrdf(), bipedConfig());
  const LegAngles q = bipedLeftRoll(-std::asin(0.075 / 0.5));  // the feet 5 mm apart
  const LegDistance d = c.distance(q);
  EXPECT_NEAR(d.distance, 0.005, 1e-3);
  LegDistance closest;
  auto ws = c.makeWorkspace();
  EXPECT_FALSE(c.closerThan(q, 0.0, closest, *ws));
  EXPECT_FALSE(c.closerThan(q, 0.004, closest, *ws));
  EXPECT_TRUE(c.closerThan(q, 0.01, closest, *ws));
  EXPECT_EQ(closest.left_link, "left_foot_link");
  EXPECT_EQ(closest.right_link, "right_foot_link");
  EXPECT_NEAR(closest.distance, d.distance, 1e-9);
}

TEST(OtherBiped, StlMeshIsLoadedMissingMeshIsSkipped) {
  const std::string stl = writeBoxStl(0.22, 0.12, 0.02);
  ASSERT_FALSE(stl.empty());
  for (const std::string& uri : {stl, "file://" + stl}) {
    const LegSelfCollision c(bipedUrdf("<geometry><mesh filename=\"" + uri + "\"/></geometry>"), bipedConfig());
    EXPECT_TRUE(contains(c.links(Side::Left), "left_foot_link")) << uri;
    const LegDistance d = c.distance(bipedLeftRoll(-std::asin(0.075 / 0.5)));
    EXPECT_NEAR(d.distance, 0.005, 1e-3) << uri;  // the same as the box
    const LegDistance crossed = c.distance(bipedLeftRoll(-0.5));
    EXPECT_LE(crossed.distance, 0.0) << uri;
  }
  // package:// through ROS_PACKAGE_PATH (the package found below one of its entries)
  {
    char root[] = "/tmp/test_self_collision_pkgXXXXXX";
    ASSERT_NE(mkdtemp(root), nullptr);
    const std::string dir = std::string(root) + "/src/walker_meshes";
    ASSERT_EQ(std::system(("mkdir -p " + dir + "/meshes && touch " + dir + "/package.xml && cp " + stl + " " + dir +
                           "/meshes/foot.stl").c_str()), 0);
    const char* old_path = std::getenv("ROS_PACKAGE_PATH");
    const std::string saved = old_path ? old_path : "";
    setenv("ROS_PACKAGE_PATH", (std::string("/nonexistent:") + root).c_str(), 1);
    const LegSelfCollision c(bipedUrdf("<geometry><mesh filename=\"package://walker_meshes/meshes/foot.stl\"/></geometry>"),
                             bipedConfig());
    if (old_path) setenv("ROS_PACKAGE_PATH", saved.c_str(), 1);
    else unsetenv("ROS_PACKAGE_PATH");
    std::system(("rm -rf " + std::string(root)).c_str());
    EXPECT_TRUE(contains(c.links(Side::Left), "left_foot_link"));
    EXPECT_NEAR(c.distance(LegAngles{}).distance, 0.08, 1e-6);
  }
  // ASCII STL
  const std::string ascii = writeBoxStl(0.22, 0.12, 0.02, true);
  const LegSelfCollision a(bipedUrdf("<geometry><mesh filename=\"" + ascii + "\"/></geometry>"), bipedConfig());
  std::remove(ascii.c_str());
  EXPECT_NEAR(a.distance(LegAngles{}).distance, 0.08, 1e-6);
  // scaled: half as wide
  const LegSelfCollision half(
      bipedUrdf("<geometry><mesh filename=\"" + stl + "\" scale=\"1 0.5 1\"/></geometry>"), bipedConfig());
  EXPECT_NEAR(half.distance(LegAngles{}).distance, 0.08 + 0.03, 1e-6);
  std::remove(stl.c_str());
  // Missing or not STL: that geometry is skipped (with a warning), nothing crashes, the rest is checked.
  for (const std::string& uri : {std::string("/nonexistent/foot.stl"), std::string("package://no_such_pkg/foot.stl"),
                                 std::string(DYNAMIC_KICK_URDF), std::string("meshes/relative.stl")}) {
    const LegSelfCollision c(bipedUrdf("<geometry><mesh filename=\"" + uri + "\"/></geometry>"), bipedConfig());
    EXPECT_FALSE(contains(c.links(Side::Left), "left_foot_link")) << uri;
    EXPECT_EQ(c.checkedPairs(), 12 + 7) << uri;   // and the other 7 leg links against the pelvis
  }
}

TEST(OtherBiped, BadConfigsAreClearErrors) {
  LegIKConfig c = bipedConfig();
  c.left_joints[3] = "left_elbow";
  try {
    LegSelfCollision s(bipedUrdf(), c);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("left_elbow"), std::string::npos) << e.what();
  }
  c = bipedConfig();
  std::swap(c.left_joints[2], c.left_joints[3]);  // not hip to ankle
  EXPECT_THROW(LegSelfCollision(bipedUrdf(), c), std::runtime_error);
  c = bipedConfig();
  c.right_joints = c.left_joints;  // both legs the same
  EXPECT_THROW(LegSelfCollision(bipedUrdf(), c), std::runtime_error);
  EXPECT_THROW(LegSelfCollision("<robot", bipedConfig()), std::runtime_error);
}

// ---------------------------------------------------------------------------------------------------
namespace {

// base_link midway between the soles (0.40 m up), the flying sole `gap` m beside the support foot.
TrajectorySample sideBySide(double flying_y) {
  TrajectorySample s;
  s.support = Side::Left;
  s.trunk.translation() << 0.0, flying_y / 2, 0.40;
  s.flying.translation() << 0.0, flying_y, 0.0;
  return s;
}

}  // namespace

TEST(KidTrajectoryCheck, ReportsTheFirstCollidingSample) {
  const LegTrajectoryChecker checker(kidUrdf(), kidConfig(), kidOptions());
  auto state = checker.makeState();
  // The flying (right) foot slides in from 0.16 m to 0.09 m beside the left one (feet 0.106 m wide).
  std::vector<TrajectorySample> samples;
  for (int i = 0; i <= 20; ++i) {
    samples.push_back(sideBySide(-0.16 + 0.07 * i / 20.0));
    samples.back().t = 0.01 * i;
  }
  TrajectoryVerdict v;
  checker.check(samples, 0.01, v, *state);
  std::printf("  %s\n", v.reason.c_str());
  ASSERT_FALSE(v.ok);
  EXPECT_EQ(v.failure, TrajectoryFailure::Collision);
  EXPECT_STREQ(dynamic_kick::failureName(v.failure), "collision");
  // the first sample whose feet gap (|y| - 0.106) is under 1 cm
  int expected = -1;
  for (int i = 0; i <= 20 && expected < 0; ++i)
    if (-samples[i].flying.translation().y() - 0.106 < 0.01) expected = i;
  EXPECT_EQ(v.first_bad, expected);
  EXPECT_EQ(v.collision.left_link, "l_foot");
  EXPECT_EQ(v.collision.right_link, "r_foot");
  EXPECT_EQ(static_cast<int>(v.angles.size()), expected + 1);
  EXPECT_EQ(v.reason.find("sample " + std::to_string(expected) + " (t≈"), 0u) << v.reason;
  EXPECT_NE(v.reason.find("the legs would come within"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("l_foot and r_foot; min_leg_distance 0.010 m"), std::string::npos) << v.reason;
  // the samples before it are clear, and the IK angles are those of the check
  const LegSelfCollision& c = checker.selfCollision();
  for (int i = 0; i < expected; ++i) EXPECT_GE(c.distance(v.angles[i]).distance, 0.01) << i;
  EXPECT_LT(c.distance(v.angles[expected]).distance, 0.01);

  // without the self-collision check (negative), all samples are reached
  checker.check(samples, -1.0, v, *state);
  EXPECT_TRUE(v.ok) << v.reason;
  EXPECT_EQ(v.failure, TrajectoryFailure::None);
  EXPECT_EQ(v.angles.size(), samples.size());
}

TEST(KidTrajectoryCheck, MinLegDistanceChangesTheVerdict) {
  const LegTrajectoryChecker checker(kidUrdf(), kidConfig(), kidOptions());
  auto state = checker.makeState();
  const std::vector<TrajectorySample> five_mm{sideBySide(-(0.106 + 0.005))};  // feet 5 mm apart
  TrajectoryVerdict v;
  checker.check(five_mm, 0.004, v, *state);
  EXPECT_TRUE(v.ok) << v.reason;
  checker.check(five_mm, 0.0, v, *state);
  EXPECT_TRUE(v.ok) << v.reason;
  checker.check(five_mm, 0.01, v, *state);
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.first_bad, 0);
  EXPECT_EQ(v.failure, TrajectoryFailure::Collision);
  EXPECT_NEAR(v.collision.distance, 0.005, 5e-4);
  EXPECT_NE(v.reason.find("within 0.005 m"), std::string::npos) << v.reason;
}

TEST(KidTrajectoryCheck, IkFailureComesFirstAndIsNamed) {
  const LegTrajectoryChecker checker(kidUrdf(), kidConfig(), kidOptions());
  auto state = checker.makeState();
  std::vector<TrajectorySample> samples{sideBySide(-0.16), sideBySide(-0.16), sideBySide(-0.16)};
  samples[1].flying.translation().x() = 1.0;  // 1 m ahead: out of reach
  samples[2] = sideBySide(-0.05);             // intersecting, but after the IK failure
  TrajectoryVerdict v;
  checker.check(samples, 0.01, v, *state);
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.first_bad, 1);
  EXPECT_EQ(v.failure, TrajectoryFailure::IK);
  EXPECT_STREQ(dynamic_kick::failureName(v.failure), "ik");
  EXPECT_EQ(v.reason.find("sample 1: "), 0u) << v.reason;
  EXPECT_NE(v.reason.find("flying foot (right)"), std::string::npos) << v.reason;
  EXPECT_EQ(v.angles.size(), 1u);
  // intersecting feet say so
  checker.check({sideBySide(-0.09)}, 0.0, v, *state);
  EXPECT_EQ(v.failure, TrajectoryFailure::Collision);
  EXPECT_NE(v.reason.find("the legs would intersect by"), std::string::npos) << v.reason;
}

// The check measures the legs' distance only where the last measured one, less motionBound, cannot
// prove them clear: its verdict is the dense one's, pose by pose. Random sweeps of the flying foot in
// and out beside the support foot, turned and tilted, against every pose measured.
void expectSparseCheckIsTheDenseOne(const LegTrajectoryChecker& checker, double trunk_z, double home_y,
                                    double min_leg_distance, unsigned seed) {
  auto state = checker.makeState();
  auto dense_state = checker.makeState();
  auto ws = checker.selfCollision().makeWorkspace();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int failing = 0, passing = 0;
  for (int n = 0; n < 60; ++n) {
    const double in = home_y * (0.45 + 0.5 * u(rng)), ahead = 0.12 * (u(rng) - 0.5), yaw = 0.8 * (u(rng) - 0.5);
    const double tilt = 0.3 * (u(rng) - 0.5), rise = 0.05 * u(rng);
    std::vector<TrajectorySample> samples;
    for (int i = 0; i <= 40; ++i) {
      const double w = 0.5 - 0.5 * std::cos(M_PI * i / 40.0);   // at rest at both ends
      TrajectorySample s;
      s.support = Side::Left;
      const double y = -(home_y + (in - home_y) * w);
      s.trunk.translation() << 0.0, -home_y / 2, trunk_z;
      s.flying = Eigen::Translation3d(ahead * w, y, rise * std::sin(M_PI * w)) *
                 Eigen::AngleAxisd(yaw * w, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt * w, Eigen::Vector3d::UnitY());
      s.t = 0.01 * i;
      samples.push_back(s);
    }
    TrajectoryVerdict sparse, ik_only;
    checker.check(samples, min_leg_distance, sparse, *state);
    checker.check(samples, -1.0, ik_only, *dense_state);
    int first_bad = -1;
    TrajectoryFailure failure = TrajectoryFailure::None;
    LegDistance at_bad;
    for (size_t i = 0; i < ik_only.angles.size() && first_bad < 0; ++i)
      if (checker.selfCollision().closerThan(ik_only.angles[i], min_leg_distance, at_bad, *ws)) {
        first_bad = static_cast<int>(i);
        failure = TrajectoryFailure::Collision;
      }
    if (first_bad < 0 && !ik_only.ok) {
      first_bad = ik_only.first_bad;
      failure = TrajectoryFailure::IK;
    }
    ASSERT_EQ(sparse.first_bad, first_bad) << "sweep " << n << ": " << sparse.reason;
    ASSERT_EQ(sparse.failure, failure) << "sweep " << n;
    if (failure == TrajectoryFailure::Collision) {
      EXPECT_EQ(sparse.collision.left_link, at_bad.left_link);
      EXPECT_EQ(sparse.collision.right_link, at_bad.right_link);
      EXPECT_EQ(sparse.collision.distance, at_bad.distance);
    }
    for (size_t i = 0; i < sparse.angles.size(); ++i) EXPECT_EQ(sparse.angles[i], ik_only.angles[i]);
    failing += failure == TrajectoryFailure::Collision;
    passing += sparse.ok;
  }
  std::printf("  %d sweeps collide, %d pass\n", failing, passing);
  EXPECT_GT(failing, 5);   // the sweeps cover both verdicts
  EXPECT_GT(passing, 5);
}

TEST(KidTrajectoryCheck, SparseCheckGivesTheDenseVerdict) {
  const LegTrajectoryChecker checker(kidUrdf(), kidConfig(), kidOptions());
  expectSparseCheckIsTheDenseOne(checker, 0.40, 0.16, 0.01, 5);
  expectSparseCheckIsTheDenseOne(checker, 0.40, 0.16, 0.0, 6);
}

TEST(OtherBipedTrajectoryCheck, SameCheckOnAnotherRobot) {
  const LegTrajectoryChecker checker(bipedUrdf(), bipedConfig(), LegSelfCollision::Options());
  auto state = checker.makeState();
  // the left foot supports, the right one slides in from 0.2 m to 0.1 m beside it (feet 0.12 m wide)
  std::vector<TrajectorySample> samples;
  for (int i = 0; i <= 10; ++i) {
    TrajectorySample s;
    s.support = Side::Left;
    const double y = -0.2 + 0.0095 * i;
    s.trunk.translation() << 0.0, y / 2, 0.55;
    s.flying.translation() << 0.0, y, 0.0;
    samples.push_back(s);
  }
  TrajectoryVerdict v;
  checker.check(samples, 0.01, v, *state);
  std::printf("  %s\n", v.reason.c_str());
  ASSERT_FALSE(v.ok);
  EXPECT_EQ(v.failure, TrajectoryFailure::Collision);
  EXPECT_EQ(v.first_bad, 8);  // the gap 0.08 - 0.0095 i: 0.0135 m at 7, 0.004 m at 8
  EXPECT_EQ(v.collision.left_link, "left_foot_link");
  EXPECT_EQ(v.collision.right_link, "right_foot_link");
}

TEST(OtherBipedTrajectoryCheck, SparseCheckGivesTheDenseVerdict) {
  const LegTrajectoryChecker checker(bipedUrdf(), bipedConfig(), LegSelfCollision::Options());
  expectSparseCheckIsTheDenseOne(checker, 0.55, 0.2, 0.01, 8);
}

TEST(OtherBiped, MotionBoundBoundsTheChangeOfDistance) {
  const LegSelfCollision c(bipedUrdf(), bipedConfig());
  expectMotionBoundHolds(c, 12);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
