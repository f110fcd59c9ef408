// The gtests' fixture robot: urdf/kid_humanoid.urdf (DYNAMIC_KICK_URDF, set by CMakeLists.txt) and its
// legs' frames and joints, hip to ankle.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include "dynamic_kick/leg_ik.h"

namespace kid_robot {

inline std::string readFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) return "";
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline const std::string& kidUrdf() {
  static const std::string xml = readFile(DYNAMIC_KICK_URDF);
  return xml;
}

inline dynamic_kick::LegIKConfig kidConfig() {
  dynamic_kick::LegIKConfig c;
  c.base_link = "base_link";
  c.left_sole = "l_sole";
  c.right_sole = "r_sole";
  c.left_joints = {"LHipYaw", "LHipRoll", "LHipPitch", "LKnee", "LAnklePitch", "LAnkleRoll"};
  c.right_joints = {"RHipYaw", "RHipRoll", "RHipPitch", "RKnee", "RAnklePitch", "RAnkleRoll"};
  return c;
}

}  // namespace kid_robot
