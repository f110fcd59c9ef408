// ik_benchmark: solve time of dynamic_kick::LegIK for BOTH legs together over kick-like poses.
//
//   rosrun dynamic_kick ik_benchmark [--urdf FILE] [--robot-yaml FILE] [--poses N] [--rounds N]
//
// Defaults: the package's kid humanoid (urdf/kid_humanoid.urdf and .yaml), 10000 poses, 5 rounds. The
// robot YAML gives the frames (frames.base_link, legs.*.sole) and the standing pose (standing.trunk_height,
// standing.foot_distance); the leg joints are read from the chains, the hip width from the zero pose's
// soles. Poses: 100 kicks of 100 samples (support side alternates, trunk shifted/tilted over the support
// foot, flying foot winding up, kicking forward, returning; every kick randomised), scaled with the robot:
// heights and reaches with the standing trunk height H, lateral offsets with the hip width W (on the kid
// humanoid, H 0.42 m and W 0.11 m, base_link 0.40 m up, soles 0.11 m apart). Three modes, measured in the
// same run:
//   warm    -- LegIK warm-started along each kick (reset at each kick's start)
//   neutral -- LegIK with the warm start reset before every solve (closed-form seed, then refine)
//   kdl     -- plain KDL ChainIkSolverPos_NR_JL from the neutral seed, both legs
// Prints per-round median / p99 / success and the medians over the rounds.
//
// Then the legs' self-collision check (LegSelfCollision, LegTrajectoryChecker) on kicks of 175 samples
// from the YAML's standing stance (the standing pose of the collision model: the IK of that stance,
// base_link the standing trunk height up), min_leg_distance 0.01 m:
//   per pose        -- closerThan (the check's query) and distance (exact smallest) on solved joints
//   per trajectory  -- the collision queries of one 175-sample kick; the whole check (IK + limits +
//                      collision) against the IK-only check of the same kick
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include "dynamic_kick/leg_ik.h"
#include "dynamic_kick/trajectory_check.h"

#ifndef DYNAMIC_KICK_URDF
#define DYNAMIC_KICK_URDF "urdf/kid_humanoid.urdf"
#endif
#ifndef DYNAMIC_KICK_ROBOT_YAML
#define DYNAMIC_KICK_ROBOT_YAML "urdf/kid_humanoid.yaml"
#endif

using dynamic_kick::LegIK;
using dynamic_kick::Side;
using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

struct Sample {
  Side support;
  Isometry3d trunk, flying;
  bool kick_start;
};

double smooth(double s) { return 0.5 - 0.5 * std::cos(M_PI * std::min(1.0, std::max(0.0, s))); }

// The robot's sizes the poses scale with.
struct RobotScale {
  double height = 0;      // H: standing base_link height above the soles (m)
  double hip_width = 0;   // W: the soles' distance with every leg joint at zero (m)
  double stance = 0;      // the standing foot distance (m)
};

// A minimal reader of the robot YAML's block mappings: "a.b.c" -> scalar text (comments and quotes
// stripped). Enough for the few keys read here; flow sequences and multi-line values are skipped.
std::map<std::string, std::string> readYamlScalars(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::map<std::string, std::string> out;
  std::vector<std::pair<size_t, std::string>> stack;  // (indent, key)
  std::string line;
  while (std::getline(f, line)) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    const size_t indent = line.find_first_not_of(' ');
    if (indent == std::string::npos || line[indent] == '-') continue;
    const size_t colon = line.find(':', indent);
    if (colon == std::string::npos) continue;
    std::string key = line.substr(indent, colon - indent), value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t\r") + 1);
    if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') && value.back() == value.front())
      value = value.substr(1, value.size() - 2);
    while (!stack.empty() && stack.back().first >= indent) stack.pop_back();
    std::string full;
    for (const auto& s : stack) full += s.second + ".";
    full += key;
    if (value.empty()) stack.emplace_back(indent, key);
    else out[full] = value;
  }
  return out;
}

std::string yamlValue(const std::map<std::string, std::string>& yaml, const std::string& key, const std::string& path) {
  const auto it = yaml.find(key);
  if (it == yaml.end()) throw std::runtime_error(path + " has no " + key);
  return it->second;
}

// foot_y_nominal: the soles' nominal distance (the IK figures use the hip width, the collision figures
// the standing stance).
std::vector<Sample> kickPoses(int n, unsigned seed, const RobotScale& r, int per_kick, double foot_y_nominal) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Sample> out;
  const double H = r.height, W = r.hip_width;
  for (int kick = 0; out.size() < static_cast<size_t>(n); ++kick) {
    const Side support = kick % 2 ? Side::Right : Side::Left;
    const double sy = support == Side::Left ? 1 : -1;  // flying foot lies at -sy * foot distance
    const double height = H * (0.952 + 0.0357 * u(rng)), shift = W * (0.409 + 0.0909 * u(rng)), lean = 0.06 * u(rng);
    const double back = H * (0.119 + 0.0476 * u(rng)), front = H * (0.286 + 0.095 * u(rng));
    const double lift = H * (0.107 + 0.0357 * u(rng));
    const double foot_y = foot_y_nominal + W * 0.0909 * u(rng), yaw = 0.1 * u(rng), toe = 0.15 * u(rng);
    for (int i = 0; i < per_kick && out.size() < static_cast<size_t>(n); ++i) {
      const double t = static_cast<double>(i) / (per_kick - 1);
      // phases: shift over (0-0.2), lift + wind up (0.2-0.45), kick (0.45-0.65), retract (0.65-0.85), set down
      const double w_shift = smooth(t / 0.2) * (1 - smooth((t - 0.9) / 0.1));
      const double w_lift = smooth((t - 0.2) / 0.15) * (1 - smooth((t - 0.8) / 0.12));
      double x = 0;
      if (t < 0.45) x = -back * smooth((t - 0.2) / 0.25);
      else if (t < 0.65) x = -back + (back + front) * smooth((t - 0.45) / 0.2);
      else x = front * (1 - smooth((t - 0.65) / 0.2));
      Sample s;
      s.support = support;
      s.kick_start = i == 0;
      s.trunk = Isometry3d::Identity();
      s.trunk.linear() = (AngleAxisd(0.05 * w_shift * yaw, Vector3d::UnitZ()) *
                          AngleAxisd(lean * w_lift, Vector3d::UnitY()) *
                          AngleAxisd(-sy * 0.05 * w_shift, Vector3d::UnitX())).toRotationMatrix();
      // base_link over the support foot: from the feet's midpoint towards the sole
      s.trunk.translation() << 0.0238 * H * w_lift, -sy * (foot_y_nominal / 2 - shift * w_shift), height;
      s.flying = Isometry3d::Identity();
      s.flying.linear() = (AngleAxisd(yaw * w_lift, Vector3d::UnitZ()) *
                           AngleAxisd(toe * w_lift, Vector3d::UnitY())).toRotationMatrix();
      s.flying.translation() << x, -sy * foot_y, lift * w_lift;
      out.push_back(s);
    }
  }
  return out;
}

struct Stats {
  double median_us = 0, p99_us = 0, success = 0;
};

Stats stats(std::vector<double>& t, int ok) {
  Stats s;
  std::sort(t.begin(), t.end());
  s.median_us = t[t.size() / 2];
  s.p99_us = t[std::min(t.size() - 1, static_cast<size_t>(0.99 * t.size()))];
  s.success = 100.0 * ok / t.size();
  return s;
}

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

constexpr int kTrajectorySamples = 175;  // a kick's samples as the planner checks them
constexpr double kMinLegDistance = 0.01;  // m, Kinematics.min_leg_distance

std::string reportLine(const char* name, std::vector<double>& t, const char* unit) {
  const Stats st = stats(t, 0);
  char buf[160];
  std::snprintf(buf, sizeof(buf), "  %-44s median %8.2f %s   p99 %8.2f %s", name, st.median_us, unit, st.p99_us, unit);
  return buf;
}

int selfCollisionBenchmark(const std::string& xml, const dynamic_kick::LegIKConfig& config, const RobotScale& robot,
                           int n, int rounds) {
  using dynamic_kick::LegAngles;
  using dynamic_kick::LegDistance;
  using dynamic_kick::TrajectorySample;
  using clock = std::chrono::steady_clock;
  const double stance = robot.stance;
  // The standing pose: the IK of the stance, both soles flat, base_link the standing height above them.
  LegIK ik(xml, config);
  LegIK::Result res;
  Isometry3d trunk = Isometry3d::Identity(), flying = Isometry3d::Identity();
  trunk.translation() << 0, -stance / 2, robot.height;
  flying.translation() << 0, -stance, 0;
  if (!ik.solve(Side::Left, trunk, flying, res)) {
    std::fprintf(stderr, "ik_benchmark: cannot solve the standing pose: %s\n", res.reason.c_str());
    return 1;
  }
  dynamic_kick::LegSelfCollision::Options options;
  for (int i = 0; i < LegIK::kLegJoints; ++i) {
    options.standing_joints[config.left_joints[i]] = res.left[i];
    options.standing_joints[config.right_joints[i]] = res.right[i];
  }
  const dynamic_kick::LegTrajectoryChecker checker(xml, config, options);
  const auto& collision = checker.selfCollision();
  auto state = checker.makeState();
  auto ws = collision.makeWorkspace();

  const std::vector<Sample> poses = kickPoses(n, 43, robot, kTrajectorySamples, stance);
  std::vector<std::vector<TrajectorySample>> kicks;
  for (const Sample& p : poses) {
    if (p.kick_start) kicks.emplace_back();
    kicks.back().push_back({p.support, p.trunk, p.flying});
  }
  if (kicks.back().size() < static_cast<size_t>(kTrajectorySamples)) kicks.pop_back();
  // The joints of every pose, solved once (IK only).
  std::vector<std::vector<LegAngles>> angles;
  dynamic_kick::TrajectoryVerdict verdict;
  int in_collision = 0;
  for (const auto& k : kicks) {
    checker.check(k, -1.0, verdict, *state);
    angles.push_back(verdict.angles);
    for (const auto& q : verdict.angles) {
      LegDistance d;
      in_collision += collision.closerThan(q, kMinLegDistance, d, *ws);
    }
  }
  size_t solved = 0;
  for (const auto& a : angles) solved += a.size();
  std::printf("\nself-collision: %zu + %zu collision links, %d pairs checked, %zu excluded; %zu kicks of %d samples "
              "from a %.2f m stance, %zu poses solved, %d within min_leg_distance %.3f m\n",
              collision.links(Side::Left).size(), collision.links(Side::Right).size(), collision.checkedPairs(),
              collision.excludedPairs().size(), kicks.size(), kTrajectorySamples, stance, solved, in_collision,
              kMinLegDistance);

  std::vector<double> med[5], p99[5];
  const char* labels[5] = {"per pose: closerThan (the check)", "per pose: distance (exact)",
                           "per trajectory: collision queries", "per trajectory: check, IK only",
                           "per trajectory: check, IK + collision"};
  const char* units[5] = {"us", "us", "us", "ms", "ms"};
  for (int round = 0; round < rounds; ++round) {
    std::vector<double> t[5];
    LegDistance d;
    for (const auto& kick : angles) {
      const auto k0 = clock::now();
      for (const auto& q : kick) {
        const auto t0 = clock::now();
        collision.closerThan(q, kMinLegDistance, d, *ws);
        t[0].push_back(std::chrono::duration<double, std::micro>(clock::now() - t0).count());
      }
      t[2].push_back(std::chrono::duration<double, std::micro>(clock::now() - k0).count());
      for (const auto& q : kick) {
        const auto t0 = clock::now();
        d = collision.distance(q, *ws);
        t[1].push_back(std::chrono::duration<double, std::micro>(clock::now() - t0).count());
      }
    }
    for (const auto& kick : kicks) {
      for (int mode : {3, 4}) {
        const auto t0 = clock::now();
        checker.check(kick, mode == 3 ? -1.0 : kMinLegDistance, verdict, *state);
        t[mode].push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
      }
    }
    for (int m = 0; m < 5; ++m) {
      const std::string line = reportLine(labels[m], t[m], units[m]);
      std::printf("  round %d%s\n", round + 1, line.c_str());
      const Stats st = stats(t[m], 0);
      med[m].push_back(st.median_us);
      p99[m].push_back(st.p99_us);
    }
  }
  std::printf("\nmedians over %d rounds (self-collision, min_leg_distance %.3f m):\n", rounds, kMinLegDistance);
  for (int m = 0; m < 5; ++m)
    std::printf("  %-44s median %8.2f %s   p99 %8.2f %s\n", labels[m], medianOf(med[m]), units[m], medianOf(p99[m]),
                units[m]);
  std::printf("target: the collision queries of a %d-sample trajectory well under 1 ms (median)\n", kTrajectorySamples);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = DYNAMIC_KICK_URDF, yaml_path = DYNAMIC_KICK_ROBOT_YAML;
  int n = 10000, rounds = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc || a.rfind("--", 0) != 0) {
      std::fprintf(stderr, "usage: ik_benchmark [--urdf FILE] [--robot-yaml FILE] [--poses N] [--rounds N]\n");
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--urdf") path = v;
    else if (a == "--robot-yaml") yaml_path = v;
    else if (a == "--poses") n = std::atoi(v.c_str());
    else if (a == "--rounds") rounds = std::atoi(v.c_str());
    else {
      std::fprintf(stderr, "ik_benchmark: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::ifstream f(path);
  if (!f) {
    std::fprintf(stderr, "ik_benchmark: cannot read %s\n", path.c_str());
    return 1;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string xml = ss.str();
  RobotScale robot;
  std::string base, lsole, rsole;
  try {
    const auto yaml = readYamlScalars(yaml_path);
    base = yamlValue(yaml, "frames.base_link", yaml_path);
    lsole = yamlValue(yaml, "legs.left.sole", yaml_path);
    rsole = yamlValue(yaml, "legs.right.sole", yaml_path);
    robot.height = std::stod(yamlValue(yaml, "standing.trunk_height", yaml_path));
    robot.stance = std::stod(yamlValue(yaml, "standing.foot_distance", yaml_path));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ik_benchmark: %s\n", e.what());
    return 1;
  }
  LegIK ik(xml, LegIK::configFromChains(xml, base, lsole, rsole));
  const LegIK::LegJoints zero{};
  robot.hip_width = (ik.forward(Side::Left, zero).translation() - ik.forward(Side::Right, zero).translation()).y();
  std::printf("ik_benchmark: %s (%s), %d kick-like poses x %d rounds, both legs per solve; closed form: left %s, "
              "right %s; standing height %.3f m, hip width %.3f m, stance %.3f m\n",
              path.c_str(), yaml_path.c_str(), n, rounds, ik.hasClosedForm(Side::Left) ? "yes" : "no",
              ik.hasClosedForm(Side::Right) ? "yes" : "no", robot.height, robot.hip_width, robot.stance);

  const std::vector<Sample> poses = kickPoses(n, 42, robot, 100, robot.hip_width);
  auto state = ik.makeState();
  LegIK::Result res;
  LegIK::LegJoints ql, qr;
  std::vector<double> times(poses.size());
  const char* names[3] = {"warm (along kicks)", "neutral seed", "plain KDL NR_JL"};
  std::vector<double> med[3], p99[3], succ[3];
  std::string first_failure[3];
  using clock = std::chrono::steady_clock;
  for (int round = 0; round < rounds; ++round) {
    for (int mode = 0; mode < 3; ++mode) {
      int ok = 0;
      ik.resetWarmStart(*state);
      for (size_t i = 0; i < poses.size(); ++i) {
        const Sample& s = poses[i];
        bool good;
        const auto t0 = clock::now();
        if (mode == 0) {
          if (s.kick_start) ik.resetWarmStart(*state);
          good = ik.solve(s.support, s.trunk, s.flying, res, *state);
        } else if (mode == 1) {
          ik.resetWarmStart(*state);
          good = ik.solve(s.support, s.trunk, s.flying, res, *state);
        } else {
          const Isometry3d support_in_base = s.trunk.inverse();
          const Isometry3d flying_in_base = support_in_base * s.flying;
          const bool a = ik.solveLegKdlNrJl(s.support, support_in_base, ql, *state);
          const bool b = ik.solveLegKdlNrJl(dynamic_kick::otherSide(s.support), flying_in_base, qr, *state);
          good = a && b;
        }
        const auto t1 = clock::now();
        times[i] = std::chrono::duration<double, std::micro>(t1 - t0).count();
        ok += good;
        if (!good && mode < 2 && first_failure[mode].empty())
          first_failure[mode] = "pose " + std::to_string(i) + ": " + res.reason;
      }
      const Stats st = stats(times, ok);
      med[mode].push_back(st.median_us);
      p99[mode].push_back(st.p99_us);
      succ[mode].push_back(st.success);
      std::printf("  round %d  %-20s median %8.1f us   p99 %8.1f us   solved %6.2f %%\n", round + 1, names[mode],
                  st.median_us, st.p99_us, st.success);
    }
  }
  std::printf("\nmedians over %d rounds (both legs per solve):\n", rounds);
  for (int mode = 0; mode < 3; ++mode)
    std::printf("  %-20s median %8.1f us   p99 %8.1f us   solved %6.2f %%\n", names[mode], medianOf(med[mode]),
                medianOf(p99[mode]), medianOf(succ[mode]));
  std::printf("targets (LegIK): median < 50 us, p99 < 200 us\n");
  for (int mode = 0; mode < 2; ++mode)
    if (!first_failure[mode].empty()) std::printf("first failure (%s): %s\n", names[mode], first_failure[mode].c_str());
  return selfCollisionBenchmark(xml, ik.config(), robot, n, rounds);
}
