// ik_node: Cartesian leg goals (kick/leg_poses) -> joint goals (joint_goals), and trajectory checks.
//
// Parameters: robot_description (URDF), /robot_config/frames/base_link,
// /robot_config/legs/{left,right}/{sole,joints}, optional /robot_config/standing/joints (the answer
// before the first good solution, and the standing pose of the legs' collision model), optional
// ~position_tolerance (m), ~orientation_tolerance (rad), ~exclusion_distance (m, leg link pairs nearer
// than this when standing are not checked for self-collision; default 0.01).
//
// kick/leg_poses (dynamic_kick/LegPoses): header.frame_id is the support sole (l_sole / r_sole). Each
// message is answered on joint_goals (trajectory_msgs/JointTrajectory: the 12 leg joints, one point,
// header.stamp = the LegPoses stamp; the lockstep sim waits for it). On failure the last good
// solution is published with the new stamp. An empty frame_id means "kick done": an empty
// JointTrajectory (no names, no points) is published and the warm start is reset.
//
// check_trajectory (dynamic_kick/CheckTrajectory), served on a thread of its own: every sample solved
// with its own warm start, then
// the legs' self-collision of the solved joints (request.min_leg_distance); the library's
// LegTrajectoryChecker::check, the same as the Python binding's solve_trajectory.
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <cmath>
#include <map>
#include <memory>

#include "dynamic_kick/CheckTrajectory.h"
#include "dynamic_kick/LegPoses.h"
#include "dynamic_kick/leg_ik.h"
#include "dynamic_kick/trajectory_check.h"

namespace dynamic_kick {
namespace {

template <typename T>
T requireParam(const ros::NodeHandle& nh, const std::string& key) {
  T value;
  if (!nh.getParam(key, value)) throw std::runtime_error("missing parameter " + nh.resolveName(key));
  return value;
}

bool toIsometry(const geometry_msgs::Pose& p, Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  const double n = q.norm();
  if (!(n > 1e-6) || !std::isfinite(n) || !std::isfinite(p.position.x) || !std::isfinite(p.position.y) ||
      !std::isfinite(p.position.z))
    return false;
  T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q.coeffs() / n).toRotationMatrix();
  T.translation() << p.position.x, p.position.y, p.position.z;
  return true;
}

class IkNode {
 public:
  IkNode() : nh_(), pnh_("~") {
    std::string urdf;
    if (!nh_.getParam("robot_description", urdf))
      throw std::runtime_error("missing parameter " + nh_.resolveName("robot_description"));
    LegIKConfig c;
    c.base_link = requireParam<std::string>(nh_, "/robot_config/frames/base_link");
    c.left_sole = requireParam<std::string>(nh_, "/robot_config/legs/left/sole");
    c.right_sole = requireParam<std::string>(nh_, "/robot_config/legs/right/sole");
    c.left_joints = requireParam<std::vector<std::string>>(nh_, "/robot_config/legs/left/joints");
    c.right_joints = requireParam<std::vector<std::string>>(nh_, "/robot_config/legs/right/joints");
    pnh_.param("position_tolerance", c.position_tolerance, c.position_tolerance);
    pnh_.param("orientation_tolerance", c.orientation_tolerance, c.orientation_tolerance);
    // The standing pose (else 0): the answer before the first good solution, and the pose in which
    // touching leg parts are excluded from the self-collision check.
    LegSelfCollision::Options collision;
    nh_.getParam("/robot_config/standing/joints", collision.standing_joints);
    pnh_.param("exclusion_distance", collision.exclusion_distance, collision.exclusion_distance);
    checker_ = std::make_unique<LegTrajectoryChecker>(urdf, c, collision);
    ik_ = &checker_->ik();
    check_state_ = checker_->makeState();
    const auto& standing = collision.standing_joints;
    for (int i = 0; i < LegIK::kLegJoints; ++i) {
      const auto l = standing.find(c.left_joints[i]), r = standing.find(c.right_joints[i]);
      last_good_.left[i] = l != standing.end() ? l->second : 0.0;
      last_good_.right[i] = r != standing.end() ? r->second : 0.0;
    }

    goal_.joint_names = c.left_joints;
    goal_.joint_names.insert(goal_.joint_names.end(), c.right_joints.begin(), c.right_joints.end());
    goal_.points.resize(1);
    goal_.points[0].positions.resize(2 * LegIK::kLegJoints);
    goal_.points[0].time_from_start = ros::Duration(0);

    pub_ = nh_.advertise<trajectory_msgs::JointTrajectory>("joint_goals", 10);
    sub_ = nh_.subscribe("kick/leg_poses", 10, &IkNode::onPoses, this, ros::TransportHints().tcpNoDelay());
    // the checks run on their own queue and thread: a 5 ms check never delays the joint goals of the
    // running kick (the checker's state is its own, the live warm start is the running kick's)
    check_nh_.setCallbackQueue(&check_queue_);
    srv_ = check_nh_.advertiseService("check_trajectory", &IkNode::onCheck, this);
    ROS_INFO("ik_node: legs %s -> %s / %s, closed-form seed: left %s, right %s", c.base_link.c_str(),
             c.left_sole.c_str(), c.right_sole.c_str(), ik_->hasClosedForm(Side::Left) ? "yes" : "no",
             ik_->hasClosedForm(Side::Right) ? "yes" : "no");
    const LegSelfCollision& sc = checker_->selfCollision();
    ROS_INFO("ik_node: self-collision: %zu + %zu leg links with collision geometry, %d pairs checked, %zu excluded",
             sc.links(Side::Left).size(), sc.links(Side::Right).size(), sc.checkedPairs(), sc.excludedPairs().size());
    for (const auto& e : sc.excludedPairs())
      ROS_INFO("ik_node: not checked: %s - %s (%s)", e.left_link.c_str(), e.right_link.c_str(), e.reason.c_str());
  }

  void startCheckThread() {
    check_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &check_queue_);
    check_spinner_->start();
  }

 private:
  // Support side from a sole frame name; false when it is neither sole.
  bool supportOf(const std::string& frame, Side& side) const {
    if (frame == ik_->config().left_sole) side = Side::Left;
    else if (frame == ik_->config().right_sole) side = Side::Right;
    else return false;
    return true;
  }

  void onPoses(const LegPoses::ConstPtr& msg) {
    if (msg->header.frame_id.empty()) {  // kick done: release the lockstep, forget the warm start
      done_.header.stamp = msg->header.stamp;
      pub_.publish(done_);
      ik_->resetWarmStart();
      return;
    }
    Side support;
    Eigen::Isometry3d trunk, flying;
    if (!supportOf(msg->header.frame_id, support)) {
      ROS_ERROR_THROTTLE(1.0, "ik_node: leg_poses frame_id '%s' is neither support sole (%s, %s); "
                         "publishing the last good joint goals", msg->header.frame_id.c_str(),
                         ik_->config().left_sole.c_str(), ik_->config().right_sole.c_str());
    } else if (!toIsometry(msg->trunk, trunk) || !toIsometry(msg->flying_foot, flying)) {
      ROS_ERROR_THROTTLE(1.0, "ik_node: leg_poses with a zero or non-finite pose; publishing the last good joint goals");
    } else if (ik_->solve(support, trunk, flying, result_)) {
      last_good_.left = result_.left;
      last_good_.right = result_.right;
    } else {
      ROS_ERROR_THROTTLE(1.0, "ik_node: %s; publishing the last good joint goals", result_.reason.c_str());
    }
    auto& pos = goal_.points[0].positions;
    for (int i = 0; i < LegIK::kLegJoints; ++i) {
      pos[i] = last_good_.left[i];
      pos[LegIK::kLegJoints + i] = last_good_.right[i];
    }
    goal_.header.stamp = msg->header.stamp;
    pub_.publish(goal_);
  }

  // A pose as the 12 numbers of its 3x4 [R | p] matrix, row by row (CheckTrajectory's flat format).
  static bool fromRows(const std::vector<double>& v, size_t i, Eigen::Isometry3d& T) {
    const double* r = v.data() + 12 * i;
    for (int k = 0; k < 12; ++k)
      if (!std::isfinite(r[k])) return false;
    T.setIdentity();
    T.linear() << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
    T.translation() << r[3], r[7], r[11];
    return std::abs(T.linear().determinant() - 1.0) < 1e-3;
  }

  bool onCheck(CheckTrajectory::Request& req, CheckTrajectory::Response& res) {
    res.reachable = true;
    res.first_unreachable = -1;
    res.failure.clear();
    res.reason.clear();
    const size_t n = req.support_frames.size();
    if (req.trunk.size() != 12 * n || req.flying_foot.size() != 12 * n ||
        (!req.times.empty() && req.times.size() != n)) {
      res.reachable = false;
      res.failure = "request";
      res.reason = "malformed request: " + std::to_string(n) + " support frames but " +
                   std::to_string(req.trunk.size()) + " trunk and " + std::to_string(req.flying_foot.size()) +
                   " flying-foot numbers (12 per sample)";
      return true;
    }
    samples_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      TrajectorySample& s = samples_[i];
      s.t = req.times.empty() ? NAN : req.times[i];
      std::string problem;
      if (!supportOf(req.support_frames[i], s.support))
        problem = "frame '" + req.support_frames[i] + "' is neither support sole (" + ik_->config().left_sole +
                  ", " + ik_->config().right_sole + ")";
      else if (!fromRows(req.trunk, i, s.trunk) || !fromRows(req.flying_foot, i, s.flying))
        problem = "non-finite numbers or not a rotation";
      if (problem.empty()) continue;
      res.reachable = false;
      res.first_unreachable = static_cast<int>(i);
      res.failure = "request";
      res.reason = "malformed request at sample " + std::to_string(i) + ": " + problem;
      return true;
    }
    checker_->check(samples_, req.min_leg_distance, verdict_, *check_state_);
    res.reachable = verdict_.ok;
    res.first_unreachable = verdict_.first_bad;
    res.failure = failureName(verdict_.failure);
    res.reason = verdict_.reason;
    return true;
  }

  ros::NodeHandle nh_, pnh_, check_nh_;
  ros::CallbackQueue check_queue_;
  std::unique_ptr<LegTrajectoryChecker> checker_;
  LegIK* ik_ = nullptr;  // the checker's, with the live warm start of the running kick
  std::shared_ptr<LegTrajectoryChecker::State> check_state_;
  std::vector<TrajectorySample> samples_;
  TrajectoryVerdict verdict_;
  LegIK::Result result_, last_good_;
  trajectory_msgs::JointTrajectory goal_, done_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  ros::ServiceServer srv_;
  std::unique_ptr<ros::AsyncSpinner> check_spinner_;
};

}  // namespace
}  // namespace dynamic_kick

int main(int argc, char** argv) {
  ros::init(argc, argv, "ik_node");
  try {
    dynamic_kick::IkNode node;
    node.startCheckThread();
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("ik_node: %s", e.what());
    return 1;
  }
  return 0;
}
