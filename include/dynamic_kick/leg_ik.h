// Inverse kinematics of a humanoid's two 6-DoF legs, built from the URDF with kdl_parser.
//
// Nothing about the robot is hard-coded: the base frame, the two sole frames and the leg joint names
// (hip to ankle) come from LegIKConfig, and the KDL chains base_link -> sole from the URDF. When the
// first three movable joints of a leg have intersecting axes (a hip) and so do the last two (an
// ankle) -- checked from the chain geometry at construction -- a closed-form solution (Paden-Kahan
// subproblems on the product of exponentials; up to 8 branches, the one nearest the warm start is
// taken) seeds the solve. Every solve is then refined by damped Newton on the KDL chain and verified:
// joint limits and the residual of KDL's forward kinematics. A residual above tolerance is reported
// as a failure with a reason, never returned as a pose.
//
// Warm starts live in a LegIK::State. LegIK owns one "live" state used by the overloads without a
// State argument; checking a planned trajectory uses its own State (makeState()), so it never
// disturbs the live warm start. The const overloads taking a State are safe to call concurrently
// with different States.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dynamic_kick {

enum class Side { Left = 0, Right = 1 };

/// "left"/"right" (also "l"/"r", case-insensitive) -> Side; throws std::invalid_argument otherwise.
Side sideFromString(const std::string& name);
const char* sideName(Side side);
inline Side otherSide(Side side) { return side == Side::Left ? Side::Right : Side::Left; }

struct LegIKConfig {
  std::string base_link, left_sole, right_sole;
  std::vector<std::string> left_joints, right_joints;  // hip to ankle, 6 each
  double position_tolerance = 1e-3;     // m
  double orientation_tolerance = 1e-2;  // rad
};

/// Mass properties of the whole URDF tree.
struct CentreOfMass {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // in base_link
  double mass = 0.0;                                   // kg
};

class LegIK {
 public:
  static constexpr int kLegJoints = 6;
  using LegJoints = std::array<double, kLegJoints>;

  struct LegResult {
    bool ok = false;
    LegJoints q{};                  // the solution when ok, else the best effort (within limits)
    double position_error = 0.0;    // m, |FK(q) - target|
    double orientation_error = 0.0; // rad
    std::string reason;             // empty when ok
  };

  struct Result {
    bool ok = false;
    LegJoints left{}, right{};
    double position_error = 0.0;     // worst of the two legs
    double orientation_error = 0.0;
    std::string reason;              // empty when ok; names the leg ("support leg (left): ...")
  };

  /// Warm-start and solver workspace of one caller. Obtain from makeState().
  class State;

  /// Throws std::runtime_error with a clear message on an unparsable URDF, an unknown frame, chains
  /// without exactly 6 movable joints, joint names that do not match the config, prismatic joints.
  LegIK(const std::string& urdf_xml, const LegIKConfig& config);
  ~LegIK();
  LegIK(const LegIK&) = delete;
  LegIK& operator=(const LegIK&) = delete;

  /// A config with the joint names read from the chains base_link -> sole (in chain order).
  static LegIKConfig configFromChains(const std::string& urdf_xml, const std::string& base_link,
                                      const std::string& left_sole, const std::string& right_sole);

  // ---- solving with the live warm start ----
  /// One leg: the sole's pose in base_link -> joint angles. Warm-started from this leg's last solution.
  bool solveLeg(Side side, const Eigen::Isometry3d& sole_in_base, LegResult& out);
  /// Both legs: the trunk (base_link) and the flying sole in the support sole's frame.
  bool solve(Side support, const Eigen::Isometry3d& trunk_in_support,
             const Eigen::Isometry3d& flying_in_support, Result& out);
  void resetWarmStart();

  // ---- solving with an explicit state (e.g. trajectory checking) ----
  std::shared_ptr<State> makeState() const;
  bool solveLeg(Side side, const Eigen::Isometry3d& sole_in_base, LegResult& out, State& state) const;
  bool solve(Side support, const Eigen::Isometry3d& trunk_in_support,
             const Eigen::Isometry3d& flying_in_support, Result& out, State& state) const;
  void resetWarmStart(State& state) const;

  /// Plain KDL ChainIkSolverPos_NR_JL from the neutral seed (for comparison in benchmarks only).
  bool solveLegKdlNrJl(Side side, const Eigen::Isometry3d& sole_in_base, LegJoints& q, State& state) const;

  // ---- model ----
  /// The sole's pose in base_link for the given leg joint angles.
  Eigen::Isometry3d forward(Side side, const LegJoints& q) const;
  /// Centre of mass (in base_link) and total mass over the whole URDF tree; joints missing from the
  /// map stand at 0, unknown names are ignored.
  CentreOfMass centreOfMass(const std::map<std::string, double>& joint_positions) const;

  const std::vector<std::string>& jointNames(Side side) const;
  const LegJoints& lowerLimits(Side side) const;
  const LegJoints& upperLimits(Side side) const;
  /// The neutral seed (no warm start yet): the middle of each joint's limits.
  const LegJoints& neutral(Side side) const;
  /// Whether the closed-form seed is available for this leg (hip and ankle axes intersect).
  bool hasClosedForm(Side side) const;
  const LegIKConfig& config() const { return config_; }
  /// Sum of the masses of all the URDF's links (kg).
  double totalMass() const;

  struct Leg;    // per-leg model (chain, limits, closed-form geometry); defined in leg_ik.cpp
  struct Model;  // whole-tree model for the centre of mass

 private:
  bool solveLegImpl(int leg, const Eigen::Isometry3d& target, LegResult& out, State& state) const;

  LegIKConfig config_;
  std::unique_ptr<Leg> legs_[2];
  std::unique_ptr<Model> model_;
  std::unique_ptr<State> live_;
};

}  // namespace dynamic_kick
