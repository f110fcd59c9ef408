// Leg inverse kinematics: closed-form seed (when the geometry allows), damped-Newton refinement on the
// KDL chain, verification by KDL forward kinematics. See include/dynamic_kick/leg_ik.h.
#include "dynamic_kick/leg_ik.h"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf/model.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cctype>
#include <initializer_list>
#include <cstdarg>
#include <limits>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace dynamic_kick {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kAxisTolerance = 1e-6;   // m, how close axes must pass to count as intersecting
constexpr double kParallelTolerance = 1e-3;
constexpr double kRefinePosition = 1e-7;  // refinement stops below these (well under the tolerances)
constexpr double kRefineOrientation = 1e-6;
constexpr double kRotationWeight = 0.1;   // m/rad: weighs orientation against position in the solve

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, args);
  va_end(args);
  return buf;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s = "[";
  for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s + "]";
}

KDL::Frame toKdl(const Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

Isometry3d toEigen(const KDL::Frame& F) {
  Isometry3d T = Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = F.M(r, c);
    T.translation()(r) = F.p(r);
  }
  return T;
}

Vector3d toEigen(const KDL::Vector& v) { return Vector3d(v.x(), v.y(), v.z()); }

// Rigid motion of a rotation by theta about the axis (unit w) through r.
Isometry3d screw(const Vector3d& w, const Vector3d& r, double theta) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(theta, w).toRotationMatrix();
  T.translation() = r - T.linear() * r;
  return T;
}

// ---- Paden-Kahan subproblems (Murray, Li, Sastry ch. 3.3) ----
// 1: the rotation about (w, r) that takes p onto q (as far as possible).
double subproblem1(const Vector3d& w, const Vector3d& r, const Vector3d& p, const Vector3d& q) {
  const Vector3d u = p - r, v = q - r;
  const Vector3d up = u - w * w.dot(u), vp = v - w * w.dot(v);
  return std::atan2(w.dot(up.cross(vp)), up.dot(vp));
}

// 2: rotations t1 about (w1, r) and t2 about (w2, r) with e1(t1) e2(t2) p = q. Two branches; when
// there is no exact solution (gamma^2 < 0) both branches are the nearest approximation.
void subproblem2(const Vector3d& w1, const Vector3d& w2, const Vector3d& r, const Vector3d& p,
                 const Vector3d& q, double t1[2], double t2[2]) {
  const Vector3d u = p - r, v = q - r;
  const double c = w1.dot(w2);
  const double denom = c * c - 1.0;
  const double alpha = (c * w2.dot(u) - w1.dot(v)) / denom;
  const double beta = (c * w1.dot(v) - w2.dot(u)) / denom;
  const Vector3d n = w1.cross(w2);
  const double g2 = (u.squaredNorm() - alpha * alpha - beta * beta - 2 * alpha * beta * c) / n.squaredNorm();
  const double gamma = std::sqrt(std::max(0.0, g2));
  for (int k = 0; k < 2; ++k) {
    const Vector3d z = alpha * w1 + beta * w2 + (k ? -gamma : gamma) * n;
    const Vector3d cpt = r + z;
    t2[k] = subproblem1(w2, r, p, cpt);
    t1[k] = subproblem1(w1, r, cpt, q);
  }
}

// 3: rotation t about (w, r) with |e(t) p - q| = delta. Returns false when no exact solution exists
// (the two branches then coincide at the nearest approximation).
bool subproblem3(const Vector3d& w, const Vector3d& r, const Vector3d& p, const Vector3d& q, double delta,
                 double t[2]) {
  const Vector3d u = p - r, v = q - r;
  const Vector3d up = u - w * w.dot(u), vp = v - w * w.dot(v);
  const double axial = w.dot(p - q);
  const double dp2 = delta * delta - axial * axial;
  const double theta0 = std::atan2(w.dot(up.cross(vp)), up.dot(vp));
  const double nu = up.norm(), nv = vp.norm();
  double cosarg = (nu * nu + nv * nv - dp2) / (2 * nu * nv);
  const bool exact = dp2 >= 0 && cosarg >= -1.0 && cosarg <= 1.0;
  cosarg = std::min(1.0, std::max(-1.0, cosarg));
  const double phi = std::acos(cosarg);
  t[0] = theta0 - phi;
  t[1] = theta0 + phi;
  return exact;
}

// Closest point to two lines; returns the larger distance of that point to the lines.
double lineIntersection(const Vector3d& p1, const Vector3d& d1, const Vector3d& p2, const Vector3d& d2,
                        Vector3d& point) {
  const Vector3d w0 = p1 - p2;
  const double b = d1.dot(d2), d = d1.dot(w0), e = d2.dot(w0);
  const double denom = 1 - b * b;
  if (denom < 1e-12) {
    point = p1;
    return std::numeric_limits<double>::infinity();
  }
  const double s = (b * e - d) / denom, t = (e - b * d) / denom;
  const Vector3d c1 = p1 + s * d1, c2 = p2 + t * d2;
  point = 0.5 * (c1 + c2);
  return 0.5 * (c1 - c2).norm();
}

double distanceToLine(const Vector3d& x, const Vector3d& p, const Vector3d& d) {
  const Vector3d v = x - p;
  return (v - d * d.dot(v)).norm();
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
struct LegIK::Leg {
  std::string side_name;  // "left" / "right"
  KDL::Chain chain;
  std::vector<std::string> names;
  LegJoints lower{}, upper{}, neutral{};
  KDL::JntArray kdl_lower, kdl_upper;
  double position_tolerance = 1e-3, orientation_tolerance = 1e-2;

  // Closed-form geometry at q = 0, in base_link.
  bool closed_form = false;
  std::string closed_form_why_not;
  Vector3d w[kLegJoints], r[kLegJoints];
  Vector3d hip, ankle, hip_perp;  // hip_perp: unit vector perpendicular to axis 2
  Isometry3d g0_inv = Isometry3d::Identity();
  double reach_min = 0, reach_max = 0;  // hip-to-ankle distance over the knee's full turn

  // Seeds for the fallback (non-closed-form or failing) iterative solve.
  std::vector<LegJoints> extra_seeds;
};

struct LegIK::Model {
  struct Node {
    KDL::Segment segment;
    int parent = -1;
    int joint = -1;  // index into joint_names, -1 for a fixed joint
    double mass = 0;
    KDL::Vector cog;  // in the segment's tip (link) frame
  };
  std::vector<Node> nodes;  // depth first, parents before children
  std::vector<std::string> joint_names;
  int base_node = -1;
  double root_mass = 0;
  KDL::Vector root_cog;
  double total_mass = 0;
};

namespace {
struct LegWork {
  const LegIK::Leg* leg;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac_solver;
  KDL::JntArray q, q_try;
  KDL::Jacobian J;
  LegIK::LegJoints last{};
  bool has_last = false;
  // The last successful solve's inputs (the target, the warm start) and its answer. A solve is a
  // function of those alone, so the same inputs, bit for bit, get the same answer without solving
  // again: a trunk held still (the support leg's target repeats) or both feet held.
  bool memo = false, memo_has_last = false;
  Eigen::Isometry3d memo_target;
  LegIK::LegJoints memo_ref{}, memo_q{};
  double memo_p = 0.0, memo_r = 0.0;
  // Plain KDL Newton-Raphson with joint limits, for comparison.
  KDL::ChainIkSolverVel_pinv vel;
  KDL::ChainIkSolverPos_NR_JL nr_jl;
  KDL::JntArray nr_seed, nr_out;

  explicit LegWork(const LegIK::Leg& l)
      : leg(&l),
        fk(l.chain),
        jac_solver(l.chain),
        q(l.chain.getNrOfJoints()),
        q_try(l.chain.getNrOfJoints()),
        J(l.chain.getNrOfJoints()),
        vel(l.chain),
        nr_jl(l.chain, l.kdl_lower, l.kdl_upper, fk, vel, 100, 1e-6),
        nr_seed(l.chain.getNrOfJoints()),
        nr_out(l.chain.getNrOfJoints()) {}
};
}  // namespace

class LegIK::State {
 public:
  explicit State(const LegIK& ik) : legs{LegWork(*ik.legs_[0]), LegWork(*ik.legs_[1])} {}
  LegWork legs[2];
};

// ---------------------------------------------------------------------------------------------------
Side sideFromString(const std::string& name) {
  std::string s;
  for (char c : name) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (s == "left" || s == "l") return Side::Left;
  if (s == "right" || s == "r") return Side::Right;
  throw std::invalid_argument("unknown side '" + name + "' (expected 'left' or 'right')");
}

const char* sideName(Side side) { return side == Side::Left ? "left" : "right"; }

namespace {

void parseUrdf(const std::string& urdf_xml, urdf::Model& model, KDL::Tree& tree) {
  if (urdf_xml.empty()) throw std::runtime_error("LegIK: the URDF string is empty");
  if (!model.initString(urdf_xml)) throw std::runtime_error("LegIK: cannot parse the URDF");
  if (!kdl_parser::treeFromUrdfModel(model, tree))
    throw std::runtime_error("LegIK: kdl_parser cannot build a KDL tree from the URDF");
}

KDL::Chain getChain(const KDL::Tree& tree, const std::string& base, const std::string& tip,
                    const char* what) {
  const auto& segs = tree.getSegments();
  if (segs.find(base) == segs.end())
    throw std::runtime_error("LegIK: base frame '" + base + "' is not a link of the URDF");
  if (segs.find(tip) == segs.end())
    throw std::runtime_error(std::string("LegIK: ") + what + " sole frame '" + tip +
                             "' is not a link of the URDF");
  KDL::Chain chain;
  if (!tree.getChain(base, tip, chain))
    throw std::runtime_error("LegIK: no kinematic chain from '" + base + "' to '" + tip + "'");
  return chain;
}

std::vector<std::string> movableJoints(const KDL::Chain& chain) {
  std::vector<std::string> names;
  for (const auto& seg : chain.segments)
    if (seg.getJoint().getType() != KDL::Joint::None) names.push_back(seg.getJoint().getName());
  return names;
}

void wrapNear(double& angle, double ref) {
  angle += 2 * kPi * std::round((ref - angle) / (2 * kPi));
}

}  // namespace

LegIKConfig LegIK::configFromChains(const std::string& urdf_xml, const std::string& base_link,
                                    const std::string& left_sole, const std::string& right_sole) {
  urdf::Model model;
  KDL::Tree tree;
  parseUrdf(urdf_xml, model, tree);
  LegIKConfig c;
  c.base_link = base_link;
  c.left_sole = left_sole;
  c.right_sole = right_sole;
  c.left_joints = movableJoints(getChain(tree, base_link, left_sole, "left"));
  c.right_joints = movableJoints(getChain(tree, base_link, right_sole, "right"));
  return c;
}

LegIK::LegIK(const std::string& urdf_xml, const LegIKConfig& config) : config_(config) {
  urdf::Model model;
  KDL::Tree tree;
  parseUrdf(urdf_xml, model, tree);

  for (int s = 0; s < 2; ++s) {
    auto leg = std::make_unique<Leg>();
    leg->side_name = s == 0 ? "left" : "right";
    const std::string& sole = s == 0 ? config.left_sole : config.right_sole;
    const auto& want = s == 0 ? config.left_joints : config.right_joints;
    leg->chain = getChain(tree, config.base_link, sole, leg->side_name.c_str());
    leg->names = movableJoints(leg->chain);
    leg->position_tolerance = config.position_tolerance;
    leg->orientation_tolerance = config.orientation_tolerance;
    if (leg->names.size() != kLegJoints)
      throw std::runtime_error(format("LegIK: the chain %s -> %s has %zu movable joints %s, a leg needs 6",
                                      config.base_link.c_str(), sole.c_str(), leg->names.size(),
                                      joinNames(leg->names).c_str()));
    if (want != leg->names)
      throw std::runtime_error("LegIK: the " + leg->side_name + " leg's joints in the config " +
                               joinNames(want) + " do not match the URDF chain " + config.base_link +
                               " -> " + sole + " " + joinNames(leg->names) + " (hip to ankle)");
    leg->kdl_lower.resize(kLegJoints);
    leg->kdl_upper.resize(kLegJoints);
    for (int i = 0; i < kLegJoints; ++i) {
      auto j = model.getJoint(leg->names[i]);
      if (!j) throw std::runtime_error("LegIK: joint '" + leg->names[i] + "' not in the URDF");
      if (j->type == urdf::Joint::REVOLUTE) {
        if (!j->limits) throw std::runtime_error("LegIK: revolute joint '" + leg->names[i] + "' has no <limit>");
        leg->lower[i] = j->limits->lower;
        leg->upper[i] = j->limits->upper;
      } else if (j->type == urdf::Joint::CONTINUOUS) {
        leg->lower[i] = -kPi;
        leg->upper[i] = kPi;
      } else {
        throw std::runtime_error("LegIK: joint '" + leg->names[i] +
                                 "' is not revolute; only revolute leg joints are supported");
      }
      if (leg->lower[i] > leg->upper[i])
        throw std::runtime_error("LegIK: joint '" + leg->names[i] + "' has lower limit above upper limit");
      leg->kdl_lower(i) = leg->lower[i];
      leg->kdl_upper(i) = leg->upper[i];
      leg->neutral[i] = 0.5 * (leg->lower[i] + leg->upper[i]);
    }

    // Joint axes and points at q = 0, in base_link.
    KDL::Frame F = KDL::Frame::Identity();
    int k = 0;
    for (const auto& seg : leg->chain.segments) {
      const KDL::Joint& jt = seg.getJoint();
      if (jt.getType() != KDL::Joint::None) {
        leg->w[k] = toEigen(F.M * jt.JointAxis()).normalized();
        leg->r[k] = toEigen(F * jt.JointOrigin());
        ++k;
      }
      F = F * seg.pose(0.0);
    }
    leg->g0_inv = toEigen(F).inverse();

    // Closed form: hip axes 0, 1, 2 through one point, ankle axes 4, 5 through one point.
    {
      Vector3d h, a;
      const double d01 = lineIntersection(leg->r[0], leg->w[0], leg->r[1], leg->w[1], h);
      const double d2 = distanceToLine(h, leg->r[2], leg->w[2]);
      const double d45 = lineIntersection(leg->r[4], leg->w[4], leg->r[5], leg->w[5], a);
      const auto parallel = [&](int i, int j) { return leg->w[i].cross(leg->w[j]).norm() < kParallelTolerance; };
      if (parallel(0, 1) || !(d01 < kAxisTolerance) || !(d2 < kAxisTolerance) || parallel(1, 2) || parallel(0, 2)) {
        leg->closed_form_why_not = "the three hip axes do not intersect in one point";
      } else if (parallel(4, 5) || !(d45 < kAxisTolerance)) {
        leg->closed_form_why_not = "the two ankle axes do not intersect";
      } else if (distanceToLine(h, leg->r[3], leg->w[3]) < 1e-4 || distanceToLine(a, leg->r[3], leg->w[3]) < 1e-4) {
        leg->closed_form_why_not = "the knee axis passes through the hip or ankle point";
      } else {
        leg->closed_form = true;
        leg->hip = h;
        leg->ankle = a;
        Vector3d perp = leg->w[2].cross(Vector3d::UnitX());
        if (perp.norm() < 0.1) perp = leg->w[2].cross(Vector3d::UnitY());
        leg->hip_perp = perp.normalized();
        const Vector3d& w3 = leg->w[3];
        const Vector3d u = a - leg->r[3], v = h - leg->r[3];
        const double nu = (u - w3 * w3.dot(u)).norm(), nv = (v - w3 * w3.dot(v)).norm();
        const double axial = w3.dot(a - h);
        leg->reach_min = std::sqrt((nu - nv) * (nu - nv) + axial * axial);
        leg->reach_max = std::sqrt((nu + nv) * (nu + nv) + axial * axial);
      }
    }

    // Fallback seeds: mid-limits and a few fixed points spread over the limits.
    {
      LegJoints mid;
      for (int i = 0; i < kLegJoints; ++i) mid[i] = 0.5 * (leg->lower[i] + leg->upper[i]);
      leg->extra_seeds.push_back(mid);
      const double fractions[4][kLegJoints] = {{0.5, 0.5, 0.3, 0.3, 0.6, 0.5},
                                               {0.5, 0.5, 0.7, 0.6, 0.3, 0.5},
                                               {0.3, 0.6, 0.5, 0.2, 0.5, 0.4},
                                               {0.7, 0.4, 0.4, 0.8, 0.4, 0.6}};
      for (const auto& f : fractions) {
        LegJoints q;
        for (int i = 0; i < kLegJoints; ++i) q[i] = leg->lower[i] + f[i] * (leg->upper[i] - leg->lower[i]);
        leg->extra_seeds.push_back(q);
      }
    }
    legs_[s] = std::move(leg);
  }

  // Whole tree, for the centre of mass.
  model_ = std::make_unique<Model>();
  {
    Model& m = *model_;
    std::vector<std::pair<KDL::SegmentMap::const_iterator, int>> stack;
    stack.push_back({tree.getRootSegment(), -1});
    while (!stack.empty()) {
      auto [it, parent] = stack.back();
      stack.pop_back();
      const auto& el = it->second;
      Model::Node n;
      n.segment = el.segment;
      n.parent = parent;
      if (parent >= 0 && n.segment.getJoint().getType() != KDL::Joint::None) {
        n.joint = static_cast<int>(m.joint_names.size());
        m.joint_names.push_back(n.segment.getJoint().getName());
      }
      const KDL::RigidBodyInertia& I = n.segment.getInertia();
      n.mass = I.getMass();
      n.cog = I.getCOG();
      m.total_mass += parent >= 0 ? n.mass : 0.0;
      if (parent < 0) n.mass = 0;  // the root's inertia is taken from the URDF below
      const int idx = static_cast<int>(m.nodes.size());
      if (it->first == config.base_link) m.base_node = idx;
      m.nodes.push_back(n);
      for (const auto& child : el.children) stack.push_back({child, idx});
    }
    auto root = model.getRoot();
    if (root && root->inertial) {
      m.root_mass = root->inertial->mass;
      m.root_cog = KDL::Vector(root->inertial->origin.position.x, root->inertial->origin.position.y,
                               root->inertial->origin.position.z);
      m.total_mass += m.root_mass;
    }
    if (m.base_node < 0) throw std::runtime_error("LegIK: base frame '" + config.base_link + "' not in the tree");
  }
  live_ = std::make_unique<State>(*this);
}

LegIK::~LegIK() = default;

std::shared_ptr<LegIK::State> LegIK::makeState() const { return std::make_shared<State>(*this); }

void LegIK::resetWarmStart() { resetWarmStart(*live_); }
void LegIK::resetWarmStart(State& state) const {
  for (auto& w : state.legs) w.has_last = false;
}

const std::vector<std::string>& LegIK::jointNames(Side side) const { return legs_[int(side)]->names; }
const LegIK::LegJoints& LegIK::lowerLimits(Side side) const { return legs_[int(side)]->lower; }
const LegIK::LegJoints& LegIK::upperLimits(Side side) const { return legs_[int(side)]->upper; }
const LegIK::LegJoints& LegIK::neutral(Side side) const { return legs_[int(side)]->neutral; }
bool LegIK::hasClosedForm(Side side) const { return legs_[int(side)]->closed_form; }
double LegIK::totalMass() const { return model_->total_mass; }

Isometry3d LegIK::forward(Side side, const LegJoints& q) const {
  const Leg& leg = *legs_[int(side)];
  KDL::Frame F = KDL::Frame::Identity();
  int k = 0;
  for (const auto& seg : leg.chain.segments)
    F = F * seg.pose(seg.getJoint().getType() != KDL::Joint::None ? q[k++] : 0.0);
  return toEigen(F);
}

CentreOfMass LegIK::centreOfMass(const std::map<std::string, double>& joint_positions) const {
  const Model& m = *model_;
  std::vector<KDL::Frame> frames(m.nodes.size());  // in the tree root
  KDL::Vector weighted = m.root_mass * m.root_cog;
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    const auto& n = m.nodes[i];
    if (n.parent < 0) {
      frames[i] = KDL::Frame::Identity();
      continue;
    }
    double q = 0.0;
    if (n.joint >= 0) {
      auto it = joint_positions.find(m.joint_names[n.joint]);
      if (it != joint_positions.end()) q = it->second;
    }
    frames[i] = frames[n.parent] * n.segment.pose(q);
    weighted += n.mass * (frames[i] * n.cog);
  }
  CentreOfMass c;
  c.mass = m.total_mass;
  if (m.total_mass > 0) {
    const KDL::Vector com_root = weighted / m.total_mass;
    c.position = toEigen(frames[m.base_node].Inverse(com_root));
  }
  return c;
}

// ---------------------------------------------------------------------------------------------------
namespace {

struct SeedInfo {
  bool reachable = true;      // the knee subproblem had an exact solution
  double hip_ankle = 0;       // target hip-to-ankle distance
  int limit_joint = -1;       // the best branch needed this joint outside its limits
  double limit_value = 0;
};

// Closed-form seed nearest `ref`; clamped into the limits.
void closedFormSeed(const LegIK::Leg& L, const Isometry3d& target, const LegIK::LegJoints& ref,
                    LegIK::LegJoints& seed, SeedInfo& info) {
  const Isometry3d M = target * L.g0_inv;
  const Isometry3d Minv = M.inverse();
  const Vector3d q_h = Minv * L.hip;
  const double delta = (q_h - L.ankle).norm();
  info.hip_ankle = delta;
  double t3[2];
  info.reachable = subproblem3(L.w[3], L.r[3], L.ankle, L.hip, delta, t3);

  // Each branch is wrapped near the reference and scored: limit violation dominates, then distance to
  // ref. A joint's wrap depends on that joint alone. A branch whose score over the joints known so far
  // is no better than the best yet cannot become the best (the whole score, a sum of those terms and
  // more, non-negative, is as large in floating point too), so its rest is not computed; every wrap the
  // branches make is still made, in the same order (a joint wrapped twice can move by a rounding), so
  // the seed is the one the full enumeration gives, to the last bit.
  const auto wrap = [&](int i, double& a) {
    wrapNear(a, ref[i]);
    if (a > L.upper[i] && a - 2 * kPi >= L.lower[i]) a -= 2 * kPi;
    if (a < L.lower[i] && a + 2 * kPi <= L.upper[i]) a += 2 * kPi;
  };
  const auto excess = [&](int i, double a) { return std::max(0.0, std::max(a - L.upper[i], L.lower[i] - a)); };
  // the score over some joints (increasing order, as the whole score sums them)
  const auto partial = [&](std::initializer_list<int> joints, const LegIK::LegJoints& q) {
    double violation = 0, dist = 0;
    for (int i : joints) {
      violation += excess(i, q[i]);
      dist += (q[i] - ref[i]) * (q[i] - ref[i]);
    }
    return 1e3 * violation + dist;
  };
  double best_cost = std::numeric_limits<double>::infinity();
  LegIK::LegJoints cand;
  const Vector3d pp = L.hip + L.hip_perp;
  const Vector3d p2 = L.hip + L.w[2];
  for (int k3 = 0; k3 < (info.reachable ? 2 : 1); ++k3) {
    cand[3] = t3[k3];
    {  // the knee as the four ankle-and-hip branches below would wrap it (once per hip branch)
      LegIK::LegJoints wrapped = cand;
      double lowest = std::numeric_limits<double>::infinity();
      for (int n = 0; n < 4; ++n) {
        wrap(3, wrapped[3]);
        lowest = std::min(lowest, partial({3}, wrapped));
      }
      if (lowest >= best_cost) {
        cand[3] = wrapped[3];
        continue;
      }
    }
    const Isometry3d E3inv = screw(L.w[3], L.r[3], -cand[3]);
    const Vector3d p = E3inv * L.hip;
    double t4[2], t5[2];
    subproblem2(L.w[4], L.w[5], L.ankle, q_h, p, t4, t5);
    for (int k4 = 0; k4 < 2; ++k4) {
      cand[4] = t4[k4];
      cand[5] = t5[k4];
      {  // joints 3-5 as the two hip branches below would wrap them (once, then again)
        LegIK::LegJoints once = cand, twice;
        for (int i = 3; i < 6; ++i) wrap(i, once[i]);
        twice = once;
        for (int i = 3; i < 6; ++i) wrap(i, twice[i]);
        if (std::min(partial({3, 4, 5}, once), partial({3, 4, 5}, twice)) >= best_cost) {
          for (int i = 3; i < 6; ++i) cand[i] = twice[i];
          continue;
        }
      }
      const Isometry3d N =
          M * screw(L.w[5], L.r[5], -cand[5]) * screw(L.w[4], L.r[4], -cand[4]) * E3inv;
      double t0[2], t1[2];
      subproblem2(L.w[0], L.w[1], L.hip, p2, N * p2, t0, t1);
      for (int k0 = 0; k0 < 2; ++k0) {
        cand[0] = t0[k0];
        cand[1] = t1[k0];
        for (int i : {0, 1, 3, 4, 5}) wrap(i, cand[i]);
        if (partial({0, 1, 3, 4, 5}, cand) >= best_cost) continue;
        const Vector3d qq = screw(L.w[1], L.hip, -t1[k0]) * (screw(L.w[0], L.hip, -t0[k0]) * (N * pp));
        cand[2] = subproblem1(L.w[2], L.hip, pp, qq);
        wrap(2, cand[2]);
        double violation = 0, dist = 0;
        int worst = -1;
        double worst_v = 0;
        for (int i = 0; i < LegIK::kLegJoints; ++i) {
          const double v = excess(i, cand[i]);
          if (v > worst_v) {
            worst_v = v;
            worst = i;
          }
          violation += v;
          dist += (cand[i] - ref[i]) * (cand[i] - ref[i]);
        }
        const double cost = 1e3 * violation + dist;
        if (cost < best_cost) {
          best_cost = cost;
          seed = cand;
          info.limit_joint = worst;
          info.limit_value = worst >= 0 ? cand[worst] : 0;
        }
      }
    }
  }
  for (int i = 0; i < LegIK::kLegJoints; ++i) seed[i] = std::min(L.upper[i], std::max(L.lower[i], seed[i]));
}

inline void weightedError(const KDL::Frame& f, const KDL::Frame& target, Vector6d& e, double& perr,
                          double& rerr) {
  const KDL::Twist d = KDL::diff(f, target);
  for (int i = 0; i < 3; ++i) {
    e(i) = d.vel(i);
    e(3 + i) = kRotationWeight * d.rot(i);
  }
  perr = d.vel.Norm();
  rerr = d.rot.Norm();
}

// Damped Newton (Levenberg-Marquardt) on the KDL chain, clamped to the joint limits. q in/out.
void refine(LegWork& w, const KDL::Frame& target, LegIK::LegJoints& q, int max_iter, double& perr,
            double& rerr, KDL::Frame& at) {
  const LegIK::Leg& L = *w.leg;
  KDL::Frame f;
  Vector6d e, e_try;
  Matrix6d Jw;
  for (int i = 0; i < LegIK::kLegJoints; ++i) w.q(i) = q[i];
  w.fk.JntToCart(w.q, f);
  at = f;  // the sole at w.q, kept with it (verify needs no second forward kinematics)
  weightedError(f, target, e, perr, rerr);
  double cost = e.squaredNorm();
  double lambda = 1e-8;
  bool need_jac = true;
  for (int it = 0; it < max_iter; ++it) {
    if (perr < kRefinePosition && rerr < kRefineOrientation) break;
    if (need_jac) {
      w.jac_solver.JntToJac(w.q, w.J);
      Jw = w.J.data;
      Jw.bottomRows<3>() *= kRotationWeight;
      need_jac = false;
    }
    Matrix6d A = Jw.transpose() * Jw;
    A.diagonal().array() += lambda;
    const Vector6d g = Jw.transpose() * e;
    const Vector6d dq = A.ldlt().solve(g);
    for (int i = 0; i < LegIK::kLegJoints; ++i)
      w.q_try(i) = std::min(L.upper[i], std::max(L.lower[i], w.q(i) + dq(i)));
    w.fk.JntToCart(w.q_try, f);
    double p_try, r_try;
    weightedError(f, target, e_try, p_try, r_try);
    const double cost_try = e_try.squaredNorm();
    if (cost_try < cost) {
      w.q = w.q_try;
      at = f;
      e = e_try;
      perr = p_try;
      rerr = r_try;
      const double gain = cost - cost_try;
      cost = cost_try;
      lambda = std::max(1e-12, lambda * 0.1);
      need_jac = true;
      if (gain < 1e-20) break;
    } else {
      lambda *= 10;
      if (lambda > 1e4) break;  // stalled (limits or out of reach)
    }
  }
  for (int i = 0; i < LegIK::kLegJoints; ++i) q[i] = w.q(i);
}

// The check of q whose sole frame f is known (refine's): residual and limits.
bool verifyAt(LegWork& w, const KDL::Frame& target, const LegIK::LegJoints& q, const KDL::Frame& f, double& perr,
              double& rerr) {
  const LegIK::Leg& L = *w.leg;
  bool in_limits = true;
  for (int i = 0; i < LegIK::kLegJoints; ++i) {
    w.q(i) = q[i];
    if (q[i] < L.lower[i] - 1e-9 || q[i] > L.upper[i] + 1e-9) in_limits = false;
  }
  const KDL::Twist d = KDL::diff(f, target);
  perr = d.vel.Norm();
  rerr = d.rot.Norm();
  return in_limits && perr <= L.position_tolerance && rerr <= L.orientation_tolerance;
}

// verifyAt for refine's answer: refine leaves q's residual (p, r) as verifyAt would compute it (the
// same KDL::diff of the same frames), so only the limits and the tolerances are left to check.
bool refinedOk(LegWork& w, const LegIK::LegJoints& q, double perr, double rerr) {
  const LegIK::Leg& L = *w.leg;
  bool in_limits = true;
  for (int i = 0; i < LegIK::kLegJoints; ++i) {
    w.q(i) = q[i];
    if (q[i] < L.lower[i] - 1e-9 || q[i] > L.upper[i] + 1e-9) in_limits = false;
  }
  return in_limits && perr <= L.position_tolerance && rerr <= L.orientation_tolerance;
}

// KDL forward kinematics check: residual and limits.
bool verify(LegWork& w, const KDL::Frame& target, const LegIK::LegJoints& q, double& perr, double& rerr) {
  for (int i = 0; i < LegIK::kLegJoints; ++i) w.q(i) = q[i];
  KDL::Frame f;
  if (w.fk.JntToCart(w.q, f) < 0) return false;
  return verifyAt(w, target, q, f, perr, rerr);
}

}  // namespace

bool LegIK::solveLegImpl(int leg_index, const Isometry3d& target_eigen, LegResult& out, State& state) const {
  LegWork& w = state.legs[leg_index];
  const Leg& L = *legs_[leg_index];
  const KDL::Frame target = toKdl(target_eigen);
  const LegJoints& ref = w.has_last ? w.last : L.neutral;

  double best_p = std::numeric_limits<double>::infinity(), best_r = best_p;
  LegJoints best_q = ref;
  const auto consider = [&](const LegJoints& q, double p, double r) {
    if (p + kRotationWeight * r < best_p + kRotationWeight * best_r) {
      best_p = p;
      best_r = r;
      best_q = q;
    }
  };
  const auto accept = [&](const LegJoints& q, double p, double r) {
    out.ok = true;
    out.q = q;
    out.position_error = p;
    out.orientation_error = r;
    out.reason.clear();
    w.last = q;
    w.has_last = true;
    return true;
  };

  if (w.memo && w.memo_has_last == w.has_last &&
      std::memcmp(w.memo_ref.data(), ref.data(), sizeof(LegJoints)) == 0 &&
      std::memcmp(w.memo_target.data(), target_eigen.data(), sizeof(double) * 16) == 0)
    return accept(w.memo_q, w.memo_p, w.memo_r);
  const auto remember = [&](const LegJoints& q, double p, double r) {
    w.memo = true;
    w.memo_has_last = w.has_last;
    w.memo_ref = ref;
    w.memo_target = target_eigen;
    w.memo_q = q;
    w.memo_p = p;
    w.memo_r = r;
    return accept(q, p, r);
  };

  SeedInfo info;
  LegJoints q;
  double p, r;
  KDL::Frame at;
  if (L.closed_form) {
    closedFormSeed(L, target_eigen, ref, q, info);
    refine(w, target, q, 20, p, r, at);
    if (refinedOk(w, q, p, r)) return remember(q, p, r);
    consider(q, p, r);
    // The closed form enumerates every solution: out of reach, or all branches outside the joint
    // limits, means there is none. Only one iterative try (from the warm start) for degenerate
    // geometries (e.g. hip yaw aligned with ankle roll), then report; otherwise the full fallback.
    if (!info.reachable) goto failed;
    if (info.limit_joint >= 0) {
      q = ref;
      refine(w, target, q, 30, p, r, at);
      if (refinedOk(w, q, p, r)) return remember(q, p, r);
      consider(q, p, r);
      goto failed;
    }
  }
  // Iterative: warm start, neutral, then spread seeds.
  q = ref;
  refine(w, target, q, 60, p, r, at);
  if (refinedOk(w, q, p, r)) return remember(q, p, r);
  consider(q, p, r);
  if (w.has_last) {
    q = L.neutral;
    refine(w, target, q, 60, p, r, at);
    if (refinedOk(w, q, p, r)) return remember(q, p, r);
    consider(q, p, r);
  }
  for (const auto& s : L.extra_seeds) {
    q = s;
    refine(w, target, q, 60, p, r, at);
    if (refinedOk(w, q, p, r)) return remember(q, p, r);
    consider(q, p, r);
  }

failed:
  out.ok = false;
  out.q = best_q;
  out.position_error = best_p;
  out.orientation_error = best_r;
  const std::string residual = format("residual %.1f mm, %.3f rad (tolerance %.1f mm, %.3f rad)", best_p * 1e3,
                                      best_r, L.position_tolerance * 1e3, L.orientation_tolerance);
  if (L.closed_form && !info.reachable) {
    out.reason = format("out of reach (hip-to-ankle %.3f m, the leg spans %.3f..%.3f m), ", info.hip_ankle,
                        L.reach_min, L.reach_max) + residual;
  } else if (L.closed_form && info.limit_joint >= 0) {
    const int j = info.limit_joint;
    out.reason = format("outside joint limits (%s would need %.3f rad, range [%.3f, %.3f]), ", L.names[j].c_str(),
                        info.limit_value, L.lower[j], L.upper[j]) + residual;
  } else {
    out.reason = "no solution within tolerance (out of reach or outside joint limits), " + residual;
  }
  return false;
}

bool LegIK::solveLeg(Side side, const Isometry3d& sole_in_base, LegResult& out) {
  return solveLeg(side, sole_in_base, out, *live_);
}

bool LegIK::solveLeg(Side side, const Isometry3d& sole_in_base, LegResult& out, State& state) const {
  const bool ok = solveLegImpl(int(side), sole_in_base, out, state);
  if (!ok) out.reason = std::string(sideName(side)) + " leg " + out.reason;
  return ok;
}

bool LegIK::solve(Side support, const Isometry3d& trunk_in_support, const Isometry3d& flying_in_support,
                  Result& out) {
  return solve(support, trunk_in_support, flying_in_support, out, *live_);
}

bool LegIK::solve(Side support, const Isometry3d& trunk_in_support, const Isometry3d& flying_in_support,
                  Result& out, State& state) const {
  const Isometry3d support_in_base = trunk_in_support.inverse();
  const Isometry3d flying_in_base = support_in_base * flying_in_support;
  const Side flying = otherSide(support);
  LegResult rs, rf;  // strings stay empty (no allocation) on success
  const bool ok_s = solveLegImpl(int(support), support_in_base, rs, state);
  const bool ok_f = solveLegImpl(int(flying), flying_in_base, rf, state);
  LegJoints& qs = support == Side::Left ? out.left : out.right;
  LegJoints& qf = support == Side::Left ? out.right : out.left;
  qs = rs.q;
  qf = rf.q;
  out.ok = ok_s && ok_f;
  out.position_error = std::max(rs.position_error, rf.position_error);
  out.orientation_error = std::max(rs.orientation_error, rf.orientation_error);
  out.reason.clear();
  if (!ok_s) out.reason = std::string("support foot (") + sideName(support) + ") " + rs.reason;
  if (!ok_f) {
    if (!out.reason.empty()) out.reason += "; ";
    out.reason += std::string("flying foot (") + sideName(flying) + ") " + rf.reason;
  }
  return out.ok;
}

bool LegIK::solveLegKdlNrJl(Side side, const Isometry3d& sole_in_base, LegJoints& q, State& state) const {
  LegWork& w = state.legs[int(side)];
  const Leg& L = *legs_[int(side)];
  for (int i = 0; i < kLegJoints; ++i) w.nr_seed(i) = L.neutral[i];
  const int rc = w.nr_jl.CartToJnt(w.nr_seed, toKdl(sole_in_base), w.nr_out);
  for (int i = 0; i < kLegJoints; ++i) q[i] = w.nr_out(i);
  double p, r;
  return rc >= 0 && verify(w, toKdl(sole_in_base), q, p, r);
}

}  // namespace dynamic_kick
