// Validity of a planned kick trajectory in one pass, as MoveIt checks state validity: for every sample
// the IK of both legs (reach, joint limits) and then the self-collision of the solved joints. The
// first failing sample is reported with its kind and a reason. The Python binding
// (solve_trajectory) and the IK node's check_trajectory service both call LegTrajectoryChecker::check.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "dynamic_kick/leg_ik.h"
#include "dynamic_kick/self_collision.h"

namespace dynamic_kick {

/// One sample of a planned trajectory; both poses in the support sole's frame.
struct TrajectorySample {
  Side support = Side::Left;
  Eigen::Isometry3d trunk = Eigen::Isometry3d::Identity();   // base_link
  Eigen::Isometry3d flying = Eigen::Isometry3d::Identity();  // the flying sole
  double t = NAN;  // s since the trajectory's start, only for the reason ("sample 3 (t≈0.012 s)")
};

enum class TrajectoryFailure { None, IK, Collision };
/// "", "ik", "collision".
const char* failureName(TrajectoryFailure failure);

struct TrajectoryVerdict {
  bool ok = true;
  int first_bad = -1;  // index of the first failing sample, -1 when ok
  TrajectoryFailure failure = TrajectoryFailure::None;
  std::string reason;  // "sample 12 (t≈0.480 s): the legs would come within 0.004 m of each other (...)"
  LegDistance collision;  // the pair when failure == Collision
  /// Joint angles of the samples solved so far: all of them when ok, else up to and including
  /// first_bad for a collision, up to first_bad (excluded) for an IK failure.
  std::vector<LegAngles> angles;
};

/// Owns the leg IK and the legs' collision model of one URDF.
class LegTrajectoryChecker {
 public:
  /// The IK and the warm start of one caller's checks.
  class State;

  /// Throws std::runtime_error (from LegIK or LegSelfCollision) on a bad URDF or config.
  LegTrajectoryChecker(const std::string& urdf_xml, const LegIKConfig& config,
                       const LegSelfCollision::Options& collision_options);
  ~LegTrajectoryChecker();

  std::shared_ptr<State> makeState() const;

  /// Checks the samples in order with the state's own warm start (reset first) and stops at the
  /// first failure. min_leg_distance (m): the legs must stay at least this far apart; 0 still rejects
  /// intersecting legs; a negative value skips the self-collision check (IK and limits only).
  void check(const std::vector<TrajectorySample>& samples, double min_leg_distance, TrajectoryVerdict& out,
             State& state) const;

  /// The live solver (warm-started from its last solution) for the running kick.
  LegIK& ik() { return *ik_; }
  const LegIK& ik() const { return *ik_; }
  const LegSelfCollision& selfCollision() const { return *collision_; }

 private:
  std::unique_ptr<LegIK> ik_;
  std::unique_ptr<LegSelfCollision> collision_;
};

class LegTrajectoryChecker::State {
 public:
  explicit State(const LegTrajectoryChecker& c)
      : ik(c.ik().makeState()), collision(c.selfCollision().makeWorkspace()) {}
  std::shared_ptr<LegIK::State> ik;
  std::shared_ptr<LegSelfCollision::Workspace> collision;
  LegIK::Result result;
};

}  // namespace dynamic_kick
