// pybind11 module dynamic_kick._leg_ik: the leg IK of leg_ik.h for the Python kick engine.
//
//   from dynamic_kick._leg_ik import LegIK
//   ik = LegIK(urdf_xml, "base_link", "l_sole", "r_sole", left_joints, right_joints)
//   ok, left, right, reason = ik.solve("left", trunk_in_support_4x4, flying_in_support_4x4)
//   ok, index, reason, angles, kind, collision = ik.solve_trajectory(samples, min_leg_distance=0.01)
//   ok, index, reason, angles, kind, collision = ik.check_arrays("left", trunks_Nx4x4, flying_Nx4x4, 0.01)
//   [(ok, index, reason, kind, collision), ...] = ik.check_groups("left", trunks_Kx4x4, flying_Mx4x4, 0.0)
//   distance, left_link, right_link = ik.leg_distance(joint_map_or_12_angles)
//   distances, left_links, right_links = ik.leg_distances(angles_Mx12)
//   (x, y, z), mass = ik.centre_of_mass_at("left", trunk_in_support_4x4, flying_in_support_4x4)  # or None
//
// One LegTrajectoryChecker (leg IK + the legs' collision model) per object. The trajectory check
// releases the GIL around its C++ work (a kick of ~175 samples takes about a millisecond); a mutex
// keeps two threads from sharing its warm start.
//
// Matrices go in through the buffer protocol (or any 4x4 nested sequence) and come out as numpy
// arrays filled element by element (pybind11/numpy.h's array_t, as the trajectory angles), not
// through pybind11/eigen.h: pybind11 2.10's Eigen casters crash with NumPy 2 (seen with a pyenv
// python3 + numpy 2.4 on PATH), this way works with any NumPy.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "dynamic_kick/leg_ik.h"
#include "dynamic_kick/trajectory_check.h"

namespace py = pybind11;
using dynamic_kick::LegAngles;
using dynamic_kick::LegDistance;
using dynamic_kick::LegIK;
using dynamic_kick::LegIKConfig;
using dynamic_kick::LegSelfCollision;
using dynamic_kick::LegTrajectoryChecker;
using dynamic_kick::Side;
using dynamic_kick::TrajectorySample;
using dynamic_kick::TrajectoryVerdict;

namespace {

Side side(const std::string& name) {
  try {
    return dynamic_kick::sideFromString(name);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

Eigen::Matrix4d toMatrix4(const py::handle& obj, const char* what) {
  Eigen::Matrix4d m;
  if (PyObject_CheckBuffer(obj.ptr())) {
    const py::buffer_info info = py::reinterpret_borrow<py::buffer>(obj).request();
    if (info.ndim == 2 && info.shape[0] == 4 && info.shape[1] == 4 &&
        info.itemsize == sizeof(double) && (info.format == "d" || info.format == "<d" || info.format == "=d")) {
      const char* base = static_cast<const char*>(info.ptr);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          m(i, j) = *reinterpret_cast<const double*>(base + i * info.strides[0] + j * info.strides[1]);
      return m;
    }
  }
  try {  // any other 4x4 nested sequence of numbers (lists, float32/int arrays, ...)
    const py::sequence rows = py::reinterpret_borrow<py::sequence>(obj);
    if (!PySequence_Check(obj.ptr()) || py::len(rows) != 4) throw py::value_error("");
    for (int i = 0; i < 4; ++i) {
      const py::sequence row = rows[i];
      if (py::len(row) != 4) throw py::value_error("");
      for (int j = 0; j < 4; ++j) m(i, j) = py::cast<double>(row[j]);
    }
  } catch (const py::error_already_set&) {
    throw py::value_error(std::string(what) + " must be a 4x4 matrix");
  } catch (const py::cast_error&) {
    throw py::value_error(std::string(what) + " must be a 4x4 matrix of numbers");
  } catch (const py::value_error&) {
    throw py::value_error(std::string(what) + " must be a 4x4 matrix");
  }
  return m;
}

py::object toNumpy(const Eigen::Matrix4d& m) {
  py::array_t<double> out({py::ssize_t{4}, py::ssize_t{4}});  // row-major, filled here
  double* d = out.mutable_data();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) d[4 * i + j] = m(i, j);
  return std::move(out);
}

Eigen::Isometry3d rigid(const Eigen::Matrix4d& m, const char* what) {
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0 ||
      !m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)))
    throw py::value_error(std::string(what) + " is not a rigid 4x4 homogeneous transform");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

Eigen::Isometry3d toIsometry(const py::handle& obj, const char* what) { return rigid(toMatrix4(obj, what), what); }

using Matrices = py::array_t<double, py::array::c_style | py::array::forcecast>;

// (N, 4, 4) rigid transforms from one array (row-major 4x4 each).
std::vector<Eigen::Isometry3d> toIsometries(const Matrices& a, const char* what) {
  if (a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4)
    throw py::value_error(std::string(what) + " must be an (N, 4, 4) array");
  std::vector<Eigen::Isometry3d> out(a.shape(0));
  const double* d = a.data();
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = rigid(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(d + 16 * i), what);
  return out;
}

std::vector<double> toList(const LegIK::LegJoints& q) { return std::vector<double>(q.begin(), q.end()); }

py::tuple distanceTuple(const LegDistance& d) { return py::make_tuple(d.distance, d.left_link, d.right_link); }

// Owns the solver and collision model, a separate warm-start state for trajectory checking.
struct PyLegIK {
  PyLegIK(const std::string& urdf, const LegIKConfig& c, const LegSelfCollision::Options& o)
      : checker(urdf, c, o), ik(&checker.ik()), check_state(checker.makeState()),
        workspace(checker.selfCollision().makeWorkspace()) {}  // std::runtime_error -> RuntimeError
  LegTrajectoryChecker checker;
  LegIK* ik;  // the checker's, with the live warm start
  std::shared_ptr<LegTrajectoryChecker::State> check_state;  // guarded by check_mutex
  std::mutex check_mutex;
  std::shared_ptr<LegSelfCollision::Workspace> workspace;  // leg_distance (runs with the GIL held)
  LegIK::Result result;
  LegIK::LegResult leg_result;
};

// The 12 leg angles (LegIK order) from a {joint: angle} mapping (missing joints at 0) or 12 numbers.
LegAngles legAngles(const PyLegIK& s, const py::object& joints) {
  LegAngles q{};
  if (py::isinstance<py::dict>(joints)) {
    const auto map = py::cast<std::map<std::string, double>>(joints);
    for (int leg = 0; leg < 2; ++leg) {
      const auto& names = s.ik->jointNames(leg ? Side::Right : Side::Left);
      for (int i = 0; i < LegIK::kLegJoints; ++i) {
        const auto it = map.find(names[i]);
        if (it != map.end()) q[leg * LegIK::kLegJoints + i] = it->second;
      }
    }
    return q;
  }
  std::vector<double> v;
  try {
    v = py::cast<std::vector<double>>(joints);
  } catch (const py::cast_error&) {
    throw py::value_error("joints must be a {joint name: angle} dict or 12 leg angles");
  }
  if (v.size() != q.size()) throw py::value_error("joints: 12 leg angles needed (left hip..ankle, right hip..ankle), got " +
                                                  std::to_string(v.size()));
  std::copy(v.begin(), v.end(), q.begin());
  return q;
}

// The trajectory check of solve_trajectory and check_arrays: (ok, first_bad, reason, angles, kind, collision).
py::tuple checkSamples(PyLegIK& s, const std::vector<TrajectorySample>& in, const py::object& min_leg_distance) {
  const double min_distance = min_leg_distance.is_none() ? -1.0 : py::cast<double>(min_leg_distance);
  if (!std::isfinite(min_distance)) throw py::value_error("min_leg_distance must be finite or None");
  py::array_t<double> angles({static_cast<py::ssize_t>(in.size()), py::ssize_t{12}});
  double* a = angles.mutable_data();
  TrajectoryVerdict v;
  {
    py::gil_scoped_release release;  // before the lock: a waiting thread must not hold the GIL
    std::lock_guard<std::mutex> lock(s.check_mutex);
    s.checker.check(in, min_distance, v, *s.check_state);
    std::fill(a, a + 12 * in.size(), std::numeric_limits<double>::quiet_NaN());
    for (size_t i = 0; i < v.angles.size(); ++i) std::copy(v.angles[i].begin(), v.angles[i].end(), a + 12 * i);
  }
  const py::object collision =
      v.failure == dynamic_kick::TrajectoryFailure::Collision ? py::object(distanceTuple(v.collision)) : py::none();
  return py::make_tuple(v.ok, v.first_bad, v.reason, angles, dynamic_kick::failureName(v.failure), collision);
}

}  // namespace

PYBIND11_MODULE(_leg_ik, m) {
  m.doc() = "Inverse kinematics of a humanoid's two 6-DoF legs (dynamic_kick::LegIK, KDL + closed-form seed).";
  py::class_<PyLegIK>(m, "LegIK")
      .def(py::init([](const std::string& urdf, const std::string& base, const std::string& left_sole,
                       const std::string& right_sole, const std::vector<std::string>& left_joints,
                       const std::vector<std::string>& right_joints, double position_tolerance,
                       double orientation_tolerance, const std::map<std::string, double>& standing_joints,
                       double exclusion_distance) {
             LegIKConfig c;
             c.base_link = base;
             c.left_sole = left_sole;
             c.right_sole = right_sole;
             c.left_joints = left_joints;
             c.right_joints = right_joints;
             c.position_tolerance = position_tolerance;
             c.orientation_tolerance = orientation_tolerance;
             LegSelfCollision::Options o;
             o.standing_joints = standing_joints;
             o.exclusion_distance = exclusion_distance;
             py::gil_scoped_release release;  // parsing, meshes, the standing pose's distances
             return std::make_unique<PyLegIK>(urdf, c, o);
           }),
           py::arg("urdf_xml"), py::arg("base_link"), py::arg("left_sole"), py::arg("right_sole"),
           py::arg("left_joints"), py::arg("right_joints"), py::arg("position_tolerance") = 1e-3,
           py::arg("orientation_tolerance") = 1e-2, py::arg("standing_joints") = std::map<std::string, double>(),
           py::arg("exclusion_distance") = 0.01,
           "Build from the URDF XML string; raises RuntimeError on unknown frames or joint names that do "
           "not match the chains base_link -> sole (hip to ankle). The legs' collision model comes from the "
           "URDF's <collision> elements; leg link pairs nearer than exclusion_distance (m) in the standing "
           "pose (standing_joints: {joint: angle}, missing joints at 0) are not checked.")
      .def(
          "solve",
          [](PyLegIK& s, const std::string& support, const py::object& trunk, const py::object& flying) {
            const Side sup = side(support);
            const auto T = toIsometry(trunk, "trunk_in_support"), F = toIsometry(flying, "flying_in_support");
            const bool ok = s.ik->solve(sup, T, F, s.result);
            return py::make_tuple(ok, toList(s.result.left), toList(s.result.right), s.result.reason);
          },
          py::arg("support"), py::arg("trunk_in_support"), py::arg("flying_in_support"),
          "Both legs (live warm start): trunk (base_link) and flying sole as 4x4 in the support sole frame. "
          "Returns (ok, left[6], right[6], reason); on failure the joints are the best effort.")
      .def(
          "solve_leg",
          [](PyLegIK& s, const std::string& name, const py::object& sole) {
            const bool ok = s.ik->solveLeg(side(name), toIsometry(sole, "sole_in_base"), s.leg_result);
            return py::make_tuple(ok, toList(s.leg_result.q), s.leg_result.reason);
          },
          py::arg("side"), py::arg("sole_in_base"), "One leg (live warm start) -> (ok, q[6], reason).")
      .def(
          "forward",
          [](const PyLegIK& s, const std::string& name, const std::vector<double>& q) {
            if (q.size() != LegIK::kLegJoints) throw py::value_error("forward: q needs 6 joint angles");
            LegIK::LegJoints a;
            std::copy(q.begin(), q.end(), a.begin());
            return toNumpy(s.ik->forward(side(name), a).matrix());
          },
          py::arg("side"), py::arg("q"), "The sole's pose in base_link (4x4) for the leg's 6 joint angles.")
      .def(
          "centre_of_mass",
          [](const PyLegIK& s, const std::map<std::string, double>& q) {
            const auto c = s.ik->centreOfMass(q);
            return py::make_tuple(py::make_tuple(c.position.x(), c.position.y(), c.position.z()), c.mass);
          },
          py::arg("joint_positions"),
          "((x, y, z) in base_link, total mass) over the whole URDF; missing joints stand at 0.")
      .def(
          "centre_of_mass_at",
          [](PyLegIK& s, const std::string& support, const py::object& trunk, const py::object& flying) {
            const Side sup = side(support);
            const auto T = toIsometry(trunk, "trunk_in_support"), F = toIsometry(flying, "flying_in_support");
            if (!s.ik->solve(sup, T, F, s.result)) return py::object(py::none());
            std::map<std::string, double> q;
            for (int leg = 0; leg < 2; ++leg) {
              const auto& names = s.ik->jointNames(leg ? Side::Right : Side::Left);
              const auto& angles = leg ? s.result.right : s.result.left;
              for (int i = 0; i < LegIK::kLegJoints; ++i) q[names[i]] = angles[i];
            }
            const auto c = s.ik->centreOfMass(q);
            return py::object(py::make_tuple(py::make_tuple(c.position.x(), c.position.y(), c.position.z()), c.mass));
          },
          py::arg("support"), py::arg("trunk_in_support"), py::arg("flying_in_support"),
          "solve (the live warm start) then centre_of_mass with the legs there, the other joints at 0, in one "
          "call: ((x, y, z) in base_link, total mass), or None when the legs cannot reach the poses.")
      .def(
          "solve_trajectory",
          [](PyLegIK& s, const std::vector<std::tuple<std::string, py::object, py::object>>& samples,
             const py::object& min_leg_distance) {
            std::vector<TrajectorySample> in(samples.size());
            for (size_t i = 0; i < samples.size(); ++i) {
              const auto& [sup, trunk, flying] = samples[i];
              in[i].support = side(sup);
              in[i].trunk = toIsometry(trunk, "trunk_in_support");
              in[i].flying = toIsometry(flying, "flying_in_support");
            }
            return checkSamples(s, in, min_leg_distance);
          },
          py::arg("samples"), py::arg("min_leg_distance") = 0.0,
          "Samples [(support, trunk4x4, flying4x4), ...] checked in order with their own warm start (the live "
          "one is untouched): IK and joint limits, then the legs' self-collision (the legs at least "
          "min_leg_distance m apart; 0 rejects intersecting legs only; None: IK only). Stops at the first "
          "failure. -> (ok, first_bad_index or -1, reason, angles (N, 12) left then right, hip to ankle, NaN "
          "for samples not solved, kind '' / 'ik' / 'collision', (distance, left_link, right_link) for a "
          "collision else None).")
      .def(
          "check_arrays",
          [](PyLegIK& s, const std::string& support, const Matrices& trunks, const Matrices& flying,
             const py::object& min_leg_distance) {
            const Side sup = side(support);
            const auto T = toIsometries(trunks, "trunks_in_support"), F = toIsometries(flying, "flying_in_support");
            if (T.size() != F.size()) throw py::value_error("check_arrays: as many trunk poses as flying sole poses needed");
            std::vector<TrajectorySample> in(T.size());
            for (size_t i = 0; i < in.size(); ++i) {
              in[i].support = sup;
              in[i].trunk = T[i];
              in[i].flying = F[i];
            }
            return checkSamples(s, in, min_leg_distance);
          },
          py::arg("support"), py::arg("trunks_in_support"), py::arg("flying_in_support"), py::arg("min_leg_distance") = 0.0,
          "solve_trajectory for samples of one support foot given as two (N, 4, 4) arrays (trunk, flying sole in "
          "the support sole frame): the same check and the same answer, without a Python object per sample.")
      .def(
          "check_groups",
          [](PyLegIK& s, const std::string& support, const Matrices& trunks, const Matrices& flying,
             const py::object& min_leg_distance) {
            const Side sup = side(support);
            const auto T = toIsometries(trunks, "trunks_in_support"), F = toIsometries(flying, "flying_in_support");
            const double min_distance = min_leg_distance.is_none() ? -1.0 : py::cast<double>(min_leg_distance);
            if (!std::isfinite(min_distance)) throw py::value_error("min_leg_distance must be finite or None");
            std::vector<TrajectoryVerdict> verdicts;
            verdicts.reserve(T.size());
            {
              py::gil_scoped_release release;  // before the lock: a waiting thread must not hold the GIL
              std::lock_guard<std::mutex> lock(s.check_mutex);
              std::vector<TrajectorySample> in(F.size());
              for (size_t i = 0; i < in.size(); ++i) {
                in[i].support = sup;
                in[i].flying = F[i];
              }
              for (const auto& trunk : T) {
                for (auto& sample : in) sample.trunk = trunk;
                verdicts.emplace_back();
                s.checker.check(in, min_distance, verdicts.back(), *s.check_state);
                if (verdicts.back().ok) break;
              }
            }
            py::list out;
            for (const auto& v : verdicts) {
              const py::object collision = v.failure == dynamic_kick::TrajectoryFailure::Collision
                                               ? py::object(distanceTuple(v.collision)) : py::none();
              out.append(py::make_tuple(v.ok, v.first_bad, v.reason, dynamic_kick::failureName(v.failure), collision));
            }
            return out;
          },
          py::arg("support"), py::arg("trunks_in_support"), py::arg("flying_in_support"), py::arg("min_leg_distance") = 0.0,
          "check_arrays of the same flying sole poses (M, 4, 4) held with each trunk (K, 4, 4) in turn, in "
          "order, until one passes, in one call (each group its own check, the warm start reset: the answers "
          "of K check_arrays calls): [(ok, first_bad_index or -1, reason, kind, collision), ...] for the groups "
          "checked, the last the first that passes (if any).")
      .def(
          "leg_distances",
          [](PyLegIK& s, const Matrices& angles) {
            if (angles.ndim() != 2 || angles.shape(1) != 12)
              throw py::value_error("leg_distances: an (M, 12) array of leg angles needed");
            const size_t n = angles.shape(0);
            std::vector<LegDistance> d(n);
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(s.check_mutex);
              for (size_t i = 0; i < n; ++i) {
                LegAngles q;
                std::copy(angles.data() + 12 * i, angles.data() + 12 * (i + 1), q.begin());
                d[i] = s.checker.selfCollision().distance(q, *s.check_state->collision);
              }
            }
            py::array_t<double> distance(static_cast<py::ssize_t>(n));
            py::list left, right;
            for (size_t i = 0; i < n; ++i) {
              distance.mutable_data()[i] = d[i].distance;
              left.append(d[i].left_link);
              right.append(d[i].right_link);
            }
            return py::make_tuple(distance, left, right);
          },
          py::arg("angles"),
          "leg_distance for M poses at once (an (M, 12) array of leg angles), the GIL released: (distances (M,), "
          "left links, right links).")
      .def(
          "leg_distance",
          [](PyLegIK& s, const py::object& joints) {
            return distanceTuple(s.checker.selfCollision().distance(legAngles(s, joints), *s.workspace));
          },
          py::arg("joints"),
          "The smallest distance between the legs (m; negative: intersecting by that depth) over the checked "
          "link pairs, for a {joint: angle} dict (missing leg joints at 0) or 12 leg angles (left hip..ankle, "
          "right hip..ankle) -> (distance, left_link, right_link); (inf, '', '') without pairs.")
      .def(
          "collision_links",
          [](const PyLegIK& s, const std::string& name) { return s.checker.selfCollision().links(side(name)); },
          py::arg("side"), "The leg's links with collision geometry (the subtree below its first joint).")
      .def(
          "excluded_pairs",
          [](const PyLegIK& s) {
            py::list out;
            for (const auto& e : s.checker.selfCollision().excludedPairs())
              out.append(py::make_tuple(e.left_link, e.right_link, e.reason));
            return out;
          },
          "[(left_link, right_link, reason)]: pairs not checked (adjacent, or nearer than exclusion_distance "
          "in the standing pose).")
      .def(
          "joint_limits",
          [](const PyLegIK& s, const std::string& name) {
            const Side sd = side(name);
            return py::make_tuple(toList(s.ik->lowerLimits(sd)), toList(s.ik->upperLimits(sd)));
          },
          py::arg("side"), "(lower[6], upper[6]) from the URDF, hip to ankle.")
      .def(
          "joint_names", [](const PyLegIK& s, const std::string& name) { return s.ik->jointNames(side(name)); },
          py::arg("side"))
      .def(
          "has_closed_form", [](const PyLegIK& s, const std::string& name) { return s.ik->hasClosedForm(side(name)); },
          py::arg("side"))
      .def_property_readonly("total_mass", [](const PyLegIK& s) { return s.ik->totalMass(); })
      .def_property_readonly("position_tolerance", [](const PyLegIK& s) { return s.ik->config().position_tolerance; },
                             "m: the largest sole position error a solution may have")
      .def_property_readonly("orientation_tolerance",
                             [](const PyLegIK& s) { return s.ik->config().orientation_tolerance; },
                             "rad: the largest sole orientation error a solution may have")
      .def("reset_warm_start", [](PyLegIK& s) { s.ik->resetWarmStart(); }, "Forget the live warm start.");
}
