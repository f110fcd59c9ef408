// ik_node: Cartesian leg goals (kick/leg_poses) -> joint goals (joint_goals), and trajectory checks.
//
// Parameters: robot_description (URDF), /robot_config/frames/base_link,
// /robot_config/legs/{left,right}/{sole,joints}, optional /robot_config/standing/joints (the answer
// before the first good solution), optional ~position_tolerance (m), ~orientation_tolerance (rad).
//
// kick/leg_poses (dynamic_kick/LegPoses): header.frame_id is the support sole (l_sole / r_sole). Each
// message is answered on joint_goals (trajectory_msgs/JointTrajectory: the 12 leg joints, one point,
// header.stamp = the LegPoses stamp; the lockstep sim waits for it). On failure the last good
// solution is published with the new stamp. An empty frame_id means "kick done": an empty
// JointTrajectory (no names, no points) is published and the warm start is reset.
//
// check_trajectory (dynamic_kick/CheckTrajectory): every sample solved with its own warm start.
#include <ros/ros.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <cmath>
#include <map>
#include <memory>

#include "dynamic_kick/CheckTrajectory.h"
#include "dynamic_kick/LegPoses.h"
#include "dynamic_kick/leg_ik.h"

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
    ik_ = std::make_unique<LegIK>(urdf, c);
    check_state_ = ik_->makeState();

    // The answer before the first good solution: the standing pose of the robot config (else 0).
    std::map<std::string, double> standing;
    nh_.getParam("/robot_config/standing/joints", standing);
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
    srv_ = nh_.advertiseService("check_trajectory", &IkNode::onCheck, this);
    ROS_INFO("ik_node: legs %s -> %s / %s, closed-form seed: left %s, right %s", c.base_link.c_str(),
             c.left_sole.c_str(), c.right_sole.c_str(), ik_->hasClosedForm(Side::Left) ? "yes" : "no",
             ik_->hasClosedForm(Side::Right) ? "yes" : "no");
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
    ik_->resetWarmStart(*check_state_);
    res.reachable = true;
    res.first_unreachable = -1;
    res.reason.clear();
    const size_t n = req.support_frames.size();
    if (req.trunk.size() != 12 * n || req.flying_foot.size() != 12 * n ||
        (!req.times.empty() && req.times.size() != n)) {
      res.reachable = false;
      res.reason = "malformed request: " + std::to_string(n) + " support frames but " +
                   std::to_string(req.trunk.size()) + " trunk and " + std::to_string(req.flying_foot.size()) +
                   " flying-foot numbers (12 per sample)";
      return true;
    }
    for (size_t i = 0; i < n; ++i) {
      std::string problem;
      Side support;
      Eigen::Isometry3d trunk, flying;
      if (!supportOf(req.support_frames[i], support))
        problem = "frame '" + req.support_frames[i] + "' is neither support sole (" + ik_->config().left_sole +
                  ", " + ik_->config().right_sole + ")";
      else if (!fromRows(req.trunk, i, trunk) || !fromRows(req.flying_foot, i, flying))
        problem = "non-finite numbers or not a rotation";
      else if (!ik_->solve(support, trunk, flying, check_result_, *check_state_))
        problem = check_result_.reason;
      if (problem.empty()) continue;
      char where[96];
      if (!req.times.empty())
        std::snprintf(where, sizeof(where), "sample %zu (t≈%.3f s)", i, req.times[i]);
      else
        std::snprintf(where, sizeof(where), "sample %zu", i);
      res.reachable = false;
      res.first_unreachable = static_cast<int>(i);
      res.reason = std::string(where) + ": " + problem;
      break;
    }
    return true;
  }

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<LegIK> ik_;
  std::shared_ptr<LegIK::State> check_state_;
  LegIK::Result result_, check_result_, last_good_;
  trajectory_msgs::JointTrajectory goal_, done_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  ros::ServiceServer srv_;
};

}  // namespace
}  // namespace dynamic_kick

int main(int argc, char** argv) {
  ros::init(argc, argv, "ik_node");
  try {
    dynamic_kick::IkNode node;
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("ik_node: %s", e.what());
    return 1;
  }
  return 0;
}
