// One pass over a planned trajectory: IK (reach, joint limits) and the legs' self-collision per sample.
// See include/dynamic_kick/trajectory_check.h.
#include "dynamic_kick/trajectory_check.h"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace dynamic_kick {

const char* failureName(TrajectoryFailure failure) {
  switch (failure) {
    case TrajectoryFailure::IK: return "ik";
    case TrajectoryFailure::Collision: return "collision";
    default: return "";
  }
}

LegTrajectoryChecker::LegTrajectoryChecker(const std::string& urdf_xml, const LegIKConfig& config,
                                           const LegSelfCollision::Options& collision_options)
    : ik_(std::make_unique<LegIK>(urdf_xml, config)),
      collision_(std::make_unique<LegSelfCollision>(urdf_xml, config, collision_options)) {}

LegTrajectoryChecker::~LegTrajectoryChecker() = default;

std::shared_ptr<LegTrajectoryChecker::State> LegTrajectoryChecker::makeState() const {
  return std::make_shared<State>(*this);
}

namespace {

// m: the margin over min_leg_distance a pose must be proved clear by to go unmeasured, far above
// FCL's distance tolerance (the measured distance it starts from, and the one it stands for).
constexpr double kClearanceSlack = 1e-4;

std::string where(const std::vector<TrajectorySample>& samples, size_t i) {
  char buf[64];
  if (std::isfinite(samples[i].t)) std::snprintf(buf, sizeof(buf), "sample %zu (t≈%.3f s): ", i, samples[i].t);
  else std::snprintf(buf, sizeof(buf), "sample %zu: ", i);
  return buf;
}

std::string collisionReason(const LegDistance& d, double min_leg_distance, const LegSelfCollision& model) {
  const auto& trunk = model.trunkLinks();
  const bool with_trunk = std::find(trunk.begin(), trunk.end(), d.right_link) != trunk.end();
  const char* what = with_trunk ? "a leg and the trunk" : "the legs";
  char buf[256];
  if (d.distance < 0)
    std::snprintf(buf, sizeof(buf), "%s would intersect by %.3f m (%s and %s; min_leg_distance %.3f m)", what,
                  -d.distance, d.left_link.c_str(), d.right_link.c_str(), min_leg_distance);
  else
    std::snprintf(buf, sizeof(buf), "%s would come within %.3f m of each other (%s and %s; min_leg_distance %.3f m)",
                  what, d.distance, d.left_link.c_str(), d.right_link.c_str(), min_leg_distance);
  return buf;
}

}  // namespace

void LegTrajectoryChecker::check(const std::vector<TrajectorySample>& samples, double min_leg_distance,
                                 TrajectoryVerdict& out, State& state) const {
  ik_->resetWarmStart(*state.ik);
  out = TrajectoryVerdict();
  out.angles.reserve(samples.size());
  LegDistance closest;
  // The legs' distance at the last pose measured bounds it from below at the next ones, less how far
  // the joints' way there can move them (LegSelfCollision::motionBound): a pose it proves clear by
  // kClearanceSlack more than min_leg_distance is not measured (it would pass), so the verdict, the
  // first bad sample and its reason are the dense check's.
  LegAngles measured{};
  double clearance = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < samples.size(); ++i) {
    const TrajectorySample& s = samples[i];
    if (!ik_->solve(s.support, s.trunk, s.flying, state.result, *state.ik)) {
      out.failure = TrajectoryFailure::IK;
      out.reason = where(samples, i) + state.result.reason;
    } else {
      LegAngles q;
      std::copy(state.result.left.begin(), state.result.left.end(), q.begin());
      std::copy(state.result.right.begin(), state.result.right.end(), q.begin() + LegIK::kLegJoints);
      out.angles.push_back(q);
      if (min_leg_distance < 0) continue;
      if (clearance - collision_->motionBound(measured, q) >= min_leg_distance + kClearanceSlack) continue;
      measured = q;
      if (!collision_->closerThan(q, min_leg_distance, closest, *state.collision, clearance)) continue;
      out.failure = TrajectoryFailure::Collision;
      out.collision = closest;
      out.reason = where(samples, i) + collisionReason(closest, min_leg_distance, *collision_);
    }
    out.ok = false;
    out.first_bad = static_cast<int>(i);
    return;
  }
}

}  // namespace dynamic_kick
