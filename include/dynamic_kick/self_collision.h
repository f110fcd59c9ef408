// Self-collision between a humanoid's two legs, from the URDF's <collision> elements (FCL).
//
// Built once per URDF. Each leg is the subtree of the URDF below its first leg joint (LegIKConfig's
// joints, hip to ankle): every link there with collision geometry counts, fixed children such as
// soles, cleats and toes included. Boxes, cylinders and spheres become FCL primitives; a mesh is
// loaded as an FCL BVH model when it is an STL file that resolves (absolute path, file://, or
// package:// through ROS_PACKAGE_PATH), otherwise that geometry is skipped with one warning on stderr
// naming the link. (urdfdom 1.0 has no capsule type: its parser drops a <capsule> collision element
// with an error on the console, so this model never sees one.)
//
// The trunk: base_link and the links fixed to it (through fixed joints up and down the tree, the legs
// left out); a thigh swung forward or out can meet it as it can meet the other leg.
//
// Every (left-leg link, right-leg link) and (leg link, trunk link) pair is checked except the excluded
// ones, computed from the URDF like MoveIt's disabled collision pairs:
//   - adjacent pairs: joined by a path of joints of which at most one moves (fixed joints make one
//     rigid body). Two legs of one tree meet only above their first (movable) leg joints, so this
//     rule cannot fire between the legs of an ordinary humanoid; it is kept so that the rule is the
//     stated one and not an assumption about the tree.
//   - pairs closer than Options::exclusion_distance in the standing pose: parts that touch by design
//     (or nearly) would otherwise fail every check, standing included.
//
// A query takes the 12 leg joint angles in LegIK order (left hip..ankle, then right hip..ankle), puts
// every collision geometry into base_link (forward kinematics on the URDF joints; the same transforms
// as LegIK::forward), bounds each pair's distance from below by their axis-aligned boxes and runs
// fcl::distance only on the pairs whose bound is small enough. The queries are const and thread-safe
// with one Workspace per thread.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dynamic_kick/leg_ik.h"

namespace dynamic_kick {

/// The 12 leg joint angles, LegIK order: left hip..ankle, then right hip..ankle.
using LegAngles = std::array<double, 2 * LegIK::kLegJoints>;

/// The closest pair found by a query.
struct LegDistance {
  /// m between the closest geometries; negative when they intersect (the penetration depth for
  /// primitives, 0 for meshes); +inf when no pair was measured (no pair, or every pair far enough).
  double distance = std::numeric_limits<double>::infinity();
  std::string left_link, right_link;  // empty when no pair was measured; a leg against the trunk: the
                                      // leg's link, then the trunk's
};

/// A (left-leg link, right-leg link) pair that is not checked, and why.
struct ExcludedPair {
  std::string left_link, right_link;
  std::string reason;              // "adjacent" or "within 0.010 m when standing (0.004 m)"
  double standing_distance = 0.0;  // m, the pair's distance in the standing pose
};

class LegSelfCollision {
 public:
  struct Options {
    /// The standing pose: joint name -> angle (rad). Leg joints and any other movable joint below the
    /// hips (e.g. a toe joint, which then stays at this angle); joints not given stand at 0.
    std::map<std::string, double> standing_joints;
    /// Pairs closer than this (m) in the standing pose are excluded. Use the largest min_leg_distance
    /// the checks will ask for, so that the standing pose itself always passes.
    double exclusion_distance = 0.01;
  };

  /// Scratch space of one caller (poses, boxes, candidate pairs): no allocation per query.
  class Workspace;

  /// Throws std::runtime_error with a clear message on an unparsable URDF, an unknown base link or
  /// joint, leg joints that are not one chain below the base link, or legs that share links.
  LegSelfCollision(const std::string& urdf_xml, const LegIKConfig& config, const Options& options);
  LegSelfCollision(const std::string& urdf_xml, const LegIKConfig& config);
  ~LegSelfCollision();
  LegSelfCollision(const LegSelfCollision&) = delete;
  LegSelfCollision& operator=(const LegSelfCollision&) = delete;

  std::shared_ptr<Workspace> makeWorkspace() const;

  /// The smallest distance between the legs over the checked pairs (exact: a pair is skipped only
  /// when its lower bound shows it cannot be the closest).
  LegDistance distance(const LegAngles& q, Workspace& ws) const;
  LegDistance distance(const LegAngles& q) const;

  /// Whether some checked pair comes closer than min_distance (m); intersecting geometries always
  /// count, even with min_distance 0. Stops at the first such pair and returns it in `closest`; when
  /// the legs are clear, `closest` is the closest pair measured (+inf when the bounds alone sufficed).
  bool closerThan(const LegAngles& q, double min_distance, LegDistance& closest, Workspace& ws) const;
  /// closerThan, and when the legs are clear, `clearance`: a lower bound of their distance over the
  /// checked pairs (the distance of each pair measured, the gap of the others' boxes; +inf without
  /// pairs), for motionBound.
  bool closerThan(const LegAngles& q, double min_distance, LegDistance& closest, Workspace& ws,
                  double& clearance) const;

  /// An upper bound (m) of how far any point of the legs' collision geometry moves, relative to any
  /// other (the trunk's or the other leg's), when the 12 angles go straight from a to b: the sum over
  /// the joints of |b - a| times the joint's reach (the farthest the geometry below it can be from
  /// its axis in any pose: the links' lengths along the chain plus each shape's bounding sphere). So
  /// the legs' distance at b is at least their distance at a less this.
  double motionBound(const LegAngles& a, const LegAngles& b) const;
  /// Each leg joint's reach (m), LegIK order (left hip..ankle, then right).
  const LegAngles& jointReach() const;

  /// The pose in base_link of any link of either leg's subtree (e.g. the sole, for comparison with
  /// LegIK::forward). Throws std::invalid_argument for other links.
  Eigen::Isometry3d linkPose(const std::string& link, const LegAngles& q) const;

  /// Links with (loaded) collision geometry, per leg, depth first from the hip.
  const std::vector<std::string>& links(Side side) const;
  /// Links with (loaded) collision geometry fixed to base_link: the trunk.
  const std::vector<std::string>& trunkLinks() const;
  const std::vector<ExcludedPair>& excludedPairs() const;
  /// Number of (left link, right link) and (leg link, trunk link) pairs that are checked.
  int checkedPairs() const;
  /// The adjacency rule of the exclusions, for any two links of the URDF (throws on unknown links).
  bool adjacent(const std::string& link_a, const std::string& link_b) const;
  /// The 12 leg angles of the standing pose (from Options::standing_joints).
  const LegAngles& standingAngles() const;

  struct Model;  // defined in self_collision.cpp

 private:
  std::unique_ptr<Model> model_;
};

}  // namespace dynamic_kick
