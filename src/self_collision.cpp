// Self-collision between the legs: collision geometry from the URDF, forward kinematics on the URDF
// joints, an axis-aligned-box lower bound per pair, fcl::distance on the pairs that could be near.
// See include/dynamic_kick/self_collision.h.
#include "dynamic_kick/self_collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>
#include <urdf/model.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dynamic_kick {

using Eigen::Isometry3d;
using Eigen::Vector3d;
namespace fs = std::filesystem;

namespace {

constexpr int kJoints = LegIK::kLegJoints;
constexpr int kTrunk = 2;  // Model::links and Geometry::side: the links fixed to base_link

Isometry3d toEigen(const urdf::Pose& p) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  T.translation() << p.position.x, p.position.y, p.position.z;
  return T;
}

bool movable(const urdf::Joint& j) { return j.type != urdf::Joint::FIXED; }

// The joint's own motion at angle (or offset) q. Floating and planar joints have no single value:
// they stay at their origin.
Isometry3d jointMotion(const urdf::Joint& j, double q) {
  Isometry3d M = Isometry3d::Identity();
  const Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
  if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS)
    M.linear() = Eigen::AngleAxisd(q, axis.normalized()).toRotationMatrix();
  else if (j.type == urdf::Joint::PRISMATIC)
    M.translation() = q * axis.normalized();
  return M;
}

// ---- meshes: STL only (binary or ASCII), no extra dependency ----
bool readStl(const std::string& path, const Vector3d& scale, std::vector<fcl::Vector3d>& vertices,
             std::vector<fcl::Triangle>& triangles, std::string& error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = "cannot open " + path;
    return false;
  }
  const std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto add = [&](const float* v) {
    for (int k = 0; k < 3; ++k)
      vertices.emplace_back(scale.x() * v[3 * k], scale.y() * v[3 * k + 1], scale.z() * v[3 * k + 2]);
    const size_t n = vertices.size();
    triangles.emplace_back(n - 3, n - 2, n - 1);
  };
  // Binary: 80-byte header, uint32 count, 50 bytes per triangle. Some binary files also begin with
  // "solid", so the size decides.
  if (data.size() >= 84) {
    uint32_t count;
    std::memcpy(&count, data.data() + 80, 4);
    if (data.size() == 84 + 50 * static_cast<size_t>(count)) {
      for (uint32_t t = 0; t < count; ++t) {
        float v[9];
        std::memcpy(v, data.data() + 84 + 50 * t + 12, sizeof(v));
        add(v);
      }
      if (count == 0) error = "no triangles in " + path;
      return count > 0;
    }
  }
  std::istringstream in(data);
  std::string word;
  in >> word;
  if (word != "solid") {
    error = path + " is neither a binary nor an ASCII STL file";
    return false;
  }
  float v[9];
  int k = 0;
  while (in >> word) {
    if (word != "vertex") continue;
    if (!(in >> v[3 * k] >> v[3 * k + 1] >> v[3 * k + 2])) {
      error = "malformed vertex in " + path;
      return false;
    }
    if (++k == 3) {
      add(v);
      k = 0;
    }
  }
  if (triangles.empty()) error = "no triangles in " + path;
  return !triangles.empty();
}

// A package's directory from ROS_PACKAGE_PATH, searched as rospack does: each entry and the folders
// below it, not descending into a package.
std::string findPackage(const std::string& name) {
  const char* env = std::getenv("ROS_PACKAGE_PATH");
  if (!env) return "";
  std::stringstream roots(env);
  std::string root;
  while (std::getline(roots, root, ':')) {
    std::error_code ec;
    if (root.empty() || !fs::is_directory(root, ec)) continue;
    if (fs::path(root).filename() == name && fs::exists(fs::path(root) / "package.xml", ec)) return root;
    for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
         it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (ec) break;
      if (!it->is_directory(ec) || it->path().filename().string().rfind('.', 0) == 0) {
        if (it->is_directory(ec)) it.disable_recursion_pending();
        continue;
      }
      if (fs::exists(it->path() / "package.xml", ec)) {
        if (it->path().filename() == name) return it->path().string();
        it.disable_recursion_pending();
      }
    }
  }
  return "";
}

// A mesh's file name from the URDF -> a readable path, or "" with the reason in `error`.
std::string resolveMesh(const std::string& filename, std::string& error) {
  std::string path;
  if (filename.rfind("package://", 0) == 0) {
    const std::string rest = filename.substr(10);
    const size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string dir = findPackage(package);
    if (dir.empty()) {
      error = "package '" + package + "' not found in ROS_PACKAGE_PATH";
      return "";
    }
    path = dir + (slash == std::string::npos ? "" : rest.substr(slash));
  } else if (filename.rfind("file://", 0) == 0) {
    path = filename.substr(7);
  } else {
    path = filename;
  }
  if (path.empty() || path[0] != '/') {
    error = "not an absolute path, file:// or package:// URI";
    return "";
  }
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    error = path + " does not exist";
    return "";
  }
  return path;
}

bool isStl(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".stl";
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
struct LegSelfCollision::Model {
  struct Geometry {
    std::shared_ptr<fcl::CollisionGeometryd> shape;
    bool mesh = false;
    int side = 0, frame = 0;     // rides on the child link of leg joint `frame` of leg `side`; side
                                 // kTrunk: fixed to base_link (offset from base_link)
    int link = 0;                // index into links[side]
    Isometry3d offset;           // from that child link's frame to the geometry's frame
    Vector3d box_center, box_half;  // axis-aligned box around the shape, in the geometry's frame
  };
  struct LinkFrame {
    int side = 0, frame = 0;
    Isometry3d offset;
  };
  struct Pair {
    int left, right;  // indices into geometries
  };

  urdf::Model urdf;
  // Per leg: the constant transform from the previous joint's child link (base_link for the first
  // joint) to joint k's frame at q = 0, and joint k's axis.
  Isometry3d before[2][kJoints];
  Vector3d axis[2][kJoints];
  std::vector<Geometry> geometries;
  std::map<std::string, LinkFrame> link_frames;  // every link of both subtrees
  std::vector<std::string> links[3];                // left leg, right leg, trunk (kTrunk)
  std::vector<Pair> pairs;
  std::vector<ExcludedPair> excluded;
  LegAngles standing{};
  LegAngles reach{};  // per leg joint: the farthest its geometry can be from its axis (motionBound)
  fcl::DistanceRequestd request, mesh_request;  // signed (primitive pairs), unsigned (pairs with a mesh)
  int checked_link_pairs = 0;

  const std::string& linkName(int geometry) const {
    return links[geometries[geometry].side][geometries[geometry].link];
  }

  // Joint frames (child link of each leg joint) in base_link.
  void jointFrames(const LegAngles& q, Isometry3d F[2][kJoints]) const {
    for (int s = 0; s < 2; ++s) {
      for (int k = 0; k < kJoints; ++k) {
        F[s][k] = k == 0 ? before[s][0] : F[s][k - 1] * before[s][k];
        F[s][k].linear() = F[s][k].linear() * Eigen::AngleAxisd(q[s * kJoints + k], axis[s][k]).toRotationMatrix();
      }
    }
  }

  double pairDistance(const Pair& p, const std::vector<Isometry3d>& poses) const {
    const Geometry& a = geometries[p.left];
    const Geometry& b = geometries[p.right];
    fcl::DistanceResultd result;
    // FCL's signed distance (the penetration depth) is for primitive shapes; for a pair with a mesh it
    // falls back on a collision query whose contacts it asserts (an abort where a touching mesh gives
    // none), and its answer would mean "touching", not a depth: such a pair gets the unsigned distance.
    const bool mesh = a.mesh || b.mesh;
    fcl::distance(a.shape.get(), poses[p.left], b.shape.get(), poses[p.right], mesh ? mesh_request : request,
                  result);
    return mesh ? std::max(0.0, result.min_distance) : result.min_distance;
  }
};

class LegSelfCollision::Workspace {
 public:
  explicit Workspace(const Model& m) : poses(m.geometries.size()), centers(m.geometries.size()),
                                       halves(m.geometries.size()) {
    candidates.reserve(m.pairs.size());
  }
  std::vector<Isometry3d> poses;
  std::vector<Vector3d> centers, halves;
  std::vector<std::pair<double, int>> candidates;  // (lower bound, pair index)
};

namespace {

// Poses and world boxes of every geometry.
void place(const LegSelfCollision::Model& m, const LegAngles& q, LegSelfCollision::Workspace& ws) {
  Isometry3d F[2][kJoints];
  m.jointFrames(q, F);
  for (size_t i = 0; i < m.geometries.size(); ++i) {
    const auto& g = m.geometries[i];
    ws.poses[i] = g.side == kTrunk ? g.offset : F[g.side][g.frame] * g.offset;
    ws.centers[i] = ws.poses[i] * g.box_center;
    ws.halves[i] = ws.poses[i].linear().cwiseAbs() * g.box_half;
  }
}

// A lower bound of the distance of two shapes: the gap between their axis-aligned boxes.
inline double boxGap(const LegSelfCollision::Workspace& ws, int a, int b) {
  const Vector3d gap = ((ws.centers[a] - ws.centers[b]).cwiseAbs() - ws.halves[a] - ws.halves[b]).cwiseMax(0.0);
  return gap.norm();
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
LegSelfCollision::LegSelfCollision(const std::string& urdf_xml, const LegIKConfig& config)
    : LegSelfCollision(urdf_xml, config, Options()) {}

LegSelfCollision::LegSelfCollision(const std::string& urdf_xml, const LegIKConfig& config, const Options& options)
    : model_(std::make_unique<Model>()) {
  Model& m = *model_;
  if (urdf_xml.empty()) throw std::runtime_error("LegSelfCollision: the URDF string is empty");
  if (!m.urdf.initString(urdf_xml)) throw std::runtime_error("LegSelfCollision: cannot parse the URDF");
  if (!m.urdf.getLink(config.base_link))
    throw std::runtime_error("LegSelfCollision: base link '" + config.base_link + "' is not in the URDF");
  m.request.enable_signed_distance = true;  // a depth for intersecting primitives, for the reasons
  m.request.enable_nearest_points = false;
  m.mesh_request.enable_signed_distance = false;
  m.mesh_request.enable_nearest_points = false;

  const auto standingOf = [&](const std::string& joint) {
    const auto it = options.standing_joints.find(joint);
    return it == options.standing_joints.end() ? 0.0 : it->second;
  };

  // The link's collision shapes as geometries riding on leg joint `frame` of side `s` (kTrunk: on
  // base_link), `offset` from that frame to the link's; whether any was loaded.
  const auto addGeometries = [&](const urdf::Link& link, int s, int frame, const Isometry3d& offset) {
  bool any = false;
  for (const auto& c : link.collision_array) {
      if (!c || !c->geometry) continue;
      Model::Geometry g;
      g.side = s;
      g.frame = frame;
      g.link = static_cast<int>(m.links[s].size());
      g.offset = offset * toEigen(c->origin);
      g.box_center = Vector3d::Zero();
      const auto& geom = *c->geometry;
      if (geom.type == urdf::Geometry::BOX) {
        const auto& b = static_cast<const urdf::Box&>(geom);
        g.shape = std::make_shared<fcl::Boxd>(b.dim.x, b.dim.y, b.dim.z);
        g.box_half = 0.5 * Vector3d(b.dim.x, b.dim.y, b.dim.z);
      } else if (geom.type == urdf::Geometry::CYLINDER) {  // along z in both URDF and FCL
        const auto& cy = static_cast<const urdf::Cylinder&>(geom);
        g.shape = std::make_shared<fcl::Cylinderd>(cy.radius, cy.length);
        g.box_half = Vector3d(cy.radius, cy.radius, 0.5 * cy.length);
      } else if (geom.type == urdf::Geometry::SPHERE) {
        const auto& sp = static_cast<const urdf::Sphere&>(geom);
        g.shape = std::make_shared<fcl::Sphered>(sp.radius);
        g.box_half = Vector3d::Constant(sp.radius);
      } else if (geom.type == urdf::Geometry::MESH) {
        const auto& me = static_cast<const urdf::Mesh&>(geom);
        std::string error;
        const std::string path = resolveMesh(me.filename, error);
        std::vector<fcl::Vector3d> vertices;
        std::vector<fcl::Triangle> triangles;
        if (!path.empty() && !isStl(path)) error = "only STL meshes are loaded";
        if (error.empty()) readStl(path, Vector3d(me.scale.x, me.scale.y, me.scale.z), vertices, triangles, error);
        if (!error.empty()) {
          std::fprintf(stderr,
                       "LegSelfCollision: warning: link '%s': collision mesh '%s' skipped (%s); the leg "
                       "self-collision check does not see this geometry\n",
                       link.name.c_str(), me.filename.c_str(), error.c_str());
          continue;
        }
        auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
        bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
        bvh->addSubModel(vertices, triangles);
        bvh->endModel();
        Vector3d lo = vertices[0], hi = vertices[0];
        for (const auto& v : vertices) {
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
        g.shape = bvh;
        g.mesh = true;
        g.box_center = 0.5 * (lo + hi);
        g.box_half = 0.5 * (hi - lo);
      } else {
        continue;
      }
      m.geometries.push_back(g);
      any = true;
    }
    return any;
  };

  std::set<std::string> seen;  // links of the left subtree, to catch legs that share links
  for (int s = 0; s < 2; ++s) {
    const char* side = s == 0 ? "left" : "right";
    const auto& names = s == 0 ? config.left_joints : config.right_joints;
    if (names.size() != static_cast<size_t>(kJoints))
      throw std::runtime_error(std::string("LegSelfCollision: the ") + side + " leg needs 6 joints, got " +
                               std::to_string(names.size()));
    std::vector<urdf::JointConstSharedPtr> joints;
    for (const auto& name : names) {
      auto j = m.urdf.getJoint(name);
      if (!j) throw std::runtime_error("LegSelfCollision: joint '" + name + "' is not in the URDF");
      if (j->type != urdf::Joint::REVOLUTE && j->type != urdf::Joint::CONTINUOUS)
        throw std::runtime_error("LegSelfCollision: leg joint '" + name + "' is not revolute");
      joints.push_back(j);
    }
    // The chain: from each joint's parent link up to the previous joint's child (or base_link), only
    // fixed joints may lie between.
    for (int k = 0; k < kJoints; ++k) {
      const std::string target = k == 0 ? config.base_link : joints[k - 1]->child_link_name;
      Isometry3d T = toEigen(joints[k]->parent_to_joint_origin_transform);
      auto link = m.urdf.getLink(joints[k]->parent_link_name);
      while (link->name != target) {
        const auto& pj = link->parent_joint;
        if (!pj)
          throw std::runtime_error("LegSelfCollision: joint '" + names[k] + "' is not below '" + target +
                                   "' (" + side + " leg, hip to ankle)");
        if (movable(*pj))
          throw std::runtime_error("LegSelfCollision: movable joint '" + pj->name + "' between '" + target +
                                   "' and leg joint '" + names[k] + "' is not one of the " + side + " leg's joints");
        T = toEigen(pj->parent_to_joint_origin_transform) * T;
        link = m.urdf.getLink(pj->parent_link_name);
      }
      m.before[s][k] = T;
      m.axis[s][k] = Vector3d(joints[k]->axis.x, joints[k]->axis.y, joints[k]->axis.z).normalized();
      m.standing[s * kJoints + k] = standingOf(names[k]);
    }

    // The subtree below the first leg joint, depth first. Each link rides on the deepest leg joint
    // above it; other movable joints on the way (say, a toe) stay at their standing angle.
    std::vector<urdf::LinkConstSharedPtr> stack{m.urdf.getLink(joints[0]->child_link_name)};
    while (!stack.empty()) {
      const auto link = stack.back();
      stack.pop_back();
      for (auto it = link->child_links.rbegin(); it != link->child_links.rend(); ++it) stack.push_back(*it);
      if (s == 0) seen.insert(link->name);
      else if (seen.count(link->name))
        throw std::runtime_error("LegSelfCollision: link '" + link->name + "' lies below both legs' first joints");
      Model::LinkFrame lf;
      lf.side = s;
      Isometry3d T = Isometry3d::Identity();
      for (auto l = link;; l = m.urdf.getLink(l->parent_joint->parent_link_name)) {
        const auto& pj = *l->parent_joint;
        const auto k = std::find(names.begin(), names.end(), pj.name);
        if (k != names.end()) {
          lf.frame = static_cast<int>(k - names.begin());
          break;
        }
        T = toEigen(pj.parent_to_joint_origin_transform) * jointMotion(pj, standingOf(pj.name)) * T;
      }
      lf.offset = T;
      m.link_frames[link->name] = lf;

      if (addGeometries(*link, s, lf.frame, lf.offset)) m.links[s].push_back(link->name);
    }
    if (m.links[s].empty())
      std::fprintf(stderr,
                   "LegSelfCollision: warning: the %s leg (below %s) has no collision geometry; the legs' "
                   "self-collision check sees nothing\n", side, names[0].c_str());
  }

  // The trunk: the links fixed to base_link (above and below it through fixed joints), outside the legs.
  std::vector<std::pair<urdf::LinkConstSharedPtr, Isometry3d>> trunk{{m.urdf.getLink(config.base_link),
                                                                      Isometry3d::Identity()}};
  for (auto l = trunk[0].first; l->parent_joint && !movable(*l->parent_joint);) {
    const Isometry3d T = trunk.back().second * toEigen(l->parent_joint->parent_to_joint_origin_transform).inverse();
    l = m.urdf.getLink(l->parent_joint->parent_link_name);
    trunk.push_back({l, T});
  }
  for (size_t i = 0; i < trunk.size(); ++i) {
    for (const auto& j : trunk[i].first->child_joints) {
      const auto child = m.urdf.getLink(j->child_link_name);
      const bool known = std::any_of(trunk.begin(), trunk.end(), [&](const auto& t) { return t.first == child; });
      if (!movable(*j) && !known && !m.link_frames.count(child->name))
        trunk.push_back({child, trunk[i].second * toEigen(j->parent_to_joint_origin_transform)});
    }
  }
  for (const auto& [link, T] : trunk)
    if (addGeometries(*link, kTrunk, 0, T)) m.links[kTrunk].push_back(link->name);

  // Each leg joint's reach: a point of a shape riding on joint f lies within its bounding sphere (about
  // the frame's origin: |offset * box centre| + the box's half diagonal) of joint f's origin, and joint
  // m's origin lies |before[m]'s translation| from joint m-1's in every pose, so from joint k <= f the
  // point is at most the sum of those lengths plus the sphere's radius away, whatever the angles.
  for (const auto& g : m.geometries) {
    if (g.side == kTrunk) continue;
    const double radius = (g.offset * g.box_center).norm() + g.box_half.norm();
    double along = 0.0;
    for (int k = g.frame; k >= 0; --k) {
      double& r = m.reach[g.side * kJoints + k];
      r = std::max(r, along + radius);
      along += m.before[g.side][k].translation().norm();
    }
  }

  // Pairs: every (left link, right link) and (leg link, trunk link) pair, less the adjacent ones and
  // those near in the standing pose. Exact distances here (every geometry pair, no bounds): this runs once.
  Workspace ws(m);
  place(m, m.standing, ws);
  const auto pairLinks = [&](int sa, size_t ia, int sb, size_t ib) {
    std::vector<Model::Pair> link_pairs;
    double d = std::numeric_limits<double>::infinity();
    for (size_t a = 0; a < m.geometries.size(); ++a) {
      if (m.geometries[a].side != sa || m.geometries[a].link != static_cast<int>(ia)) continue;
      for (size_t b = 0; b < m.geometries.size(); ++b) {
        if (m.geometries[b].side != sb || m.geometries[b].link != static_cast<int>(ib)) continue;
        link_pairs.push_back({static_cast<int>(a), static_cast<int>(b)});
        d = std::min(d, m.pairDistance(link_pairs.back(), ws.poses));
      }
    }
    ExcludedPair e{m.links[sa][ia], m.links[sb][ib], "", d};
    if (adjacent(e.left_link, e.right_link)) {
      e.reason = "adjacent";
    } else if (d < options.exclusion_distance || d <= 0) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "within %.3f m when standing (%.4f m)", options.exclusion_distance, d);
      e.reason = buf;
    } else {
      m.pairs.insert(m.pairs.end(), link_pairs.begin(), link_pairs.end());
      ++m.checked_link_pairs;
      return;
    }
    m.excluded.push_back(e);
  };
  for (size_t li = 0; li < m.links[0].size(); ++li)
    for (size_t ri = 0; ri < m.links[1].size(); ++ri) pairLinks(0, li, 1, ri);
  for (int s = 0; s < 2; ++s)
    for (size_t li = 0; li < m.links[s].size(); ++li)
      for (size_t ti = 0; ti < m.links[kTrunk].size(); ++ti) pairLinks(s, li, kTrunk, ti);
}

LegSelfCollision::~LegSelfCollision() = default;

std::shared_ptr<LegSelfCollision::Workspace> LegSelfCollision::makeWorkspace() const {
  return std::make_shared<Workspace>(*model_);
}

bool LegSelfCollision::adjacent(const std::string& link_a, const std::string& link_b) const {
  const urdf::Model& u = model_->urdf;
  for (const auto* name : {&link_a, &link_b})
    if (!u.getLink(*name)) throw std::invalid_argument("LegSelfCollision: no link '" + *name + "' in the URDF");
  if (link_a == link_b) return false;
  // Movable joints from each link up to the root; the path between them is the two lists up to
  // their common ancestor.
  const auto upwards = [&](const std::string& name) {
    std::vector<std::pair<std::string, int>> chain;  // (link, movable joints between it and the start)
    int moves = 0;
    for (auto l = u.getLink(name); l; l = l->parent_joint ? u.getLink(l->parent_joint->parent_link_name) : nullptr) {
      chain.push_back({l->name, moves});
      if (l->parent_joint && movable(*l->parent_joint)) ++moves;
    }
    return chain;
  };
  const auto a = upwards(link_a), b = upwards(link_b);
  for (const auto& [la, ma] : a)
    for (const auto& [lb, mb] : b)
      if (la == lb) return ma + mb <= 1;
  return false;
}

Isometry3d LegSelfCollision::linkPose(const std::string& link, const LegAngles& q) const {
  const auto it = model_->link_frames.find(link);
  if (it == model_->link_frames.end())
    throw std::invalid_argument("LegSelfCollision: link '" + link + "' is not below either leg's first joint");
  Isometry3d F[2][kJoints];
  model_->jointFrames(q, F);
  return F[it->second.side][it->second.frame] * it->second.offset;
}

LegDistance LegSelfCollision::distance(const LegAngles& q) const {
  Workspace ws(*model_);
  return distance(q, ws);
}

LegDistance LegSelfCollision::distance(const LegAngles& q, Workspace& ws) const {
  const Model& m = *model_;
  place(m, q, ws);
  ws.candidates.clear();
  for (size_t p = 0; p < m.pairs.size(); ++p)
    ws.candidates.push_back({boxGap(ws, m.pairs[p].left, m.pairs[p].right), static_cast<int>(p)});
  std::sort(ws.candidates.begin(), ws.candidates.end());
  LegDistance best;
  int best_pair = -1;
  for (const auto& [bound, p] : ws.candidates) {
    if (bound >= best.distance) break;  // no later pair can be closer
    const double d = m.pairDistance(m.pairs[p], ws.poses);
    if (d < best.distance) {
      best.distance = d;
      best_pair = p;
    }
  }
  if (best_pair >= 0) {
    best.left_link = m.linkName(m.pairs[best_pair].left);
    best.right_link = m.linkName(m.pairs[best_pair].right);
  }
  return best;
}

bool LegSelfCollision::closerThan(const LegAngles& q, double min_distance, LegDistance& closest, Workspace& ws) const {
  double clearance;
  return closerThan(q, min_distance, closest, ws, clearance);
}

bool LegSelfCollision::closerThan(const LegAngles& q, double min_distance, LegDistance& closest, Workspace& ws,
                                  double& clearance) const {
  const Model& m = *model_;
  place(m, q, ws);
  // Only pairs whose boxes come within min_distance can fail; touching boxes can always intersect.
  ws.candidates.clear();
  clearance = std::numeric_limits<double>::infinity();
  for (size_t p = 0; p < m.pairs.size(); ++p) {
    const double bound = boxGap(ws, m.pairs[p].left, m.pairs[p].right);
    if (bound < min_distance || bound <= 0) ws.candidates.push_back({bound, static_cast<int>(p)});
    else clearance = std::min(clearance, bound);
  }
  // Nearest boxes first: a colliding pair is usually among them, and the search stops there.
  std::sort(ws.candidates.begin(), ws.candidates.end());
  closest = LegDistance();
  int closest_pair = -1;
  bool collides = false;
  for (const auto& [bound, p] : ws.candidates) {
    const double d = m.pairDistance(m.pairs[p], ws.poses);
    if (d < closest.distance) {
      closest.distance = d;
      closest_pair = p;
    }
    if (d < min_distance || d <= 0) {
      collides = true;
      break;
    }
  }
  if (closest_pair >= 0) {
    closest.left_link = m.linkName(m.pairs[closest_pair].left);
    closest.right_link = m.linkName(m.pairs[closest_pair].right);
  }
  clearance = std::min(clearance, closest.distance);  // clear: every candidate was measured
  return collides;
}

double LegSelfCollision::motionBound(const LegAngles& a, const LegAngles& b) const {
  const LegAngles& reach = model_->reach;
  double moved = 0.0;
  for (size_t i = 0; i < reach.size(); ++i) moved += std::abs(b[i] - a[i]) * reach[i];
  return moved;
}

const LegAngles& LegSelfCollision::jointReach() const { return model_->reach; }

const std::vector<std::string>& LegSelfCollision::links(Side side) const { return model_->links[int(side)]; }
const std::vector<std::string>& LegSelfCollision::trunkLinks() const { return model_->links[kTrunk]; }
const std::vector<ExcludedPair>& LegSelfCollision::excludedPairs() const { return model_->excluded; }
int LegSelfCollision::checkedPairs() const { return model_->checked_link_pairs; }
const LegAngles& LegSelfCollision::standingAngles() const { return model_->standing; }

}  // namespace dynamic_kick
