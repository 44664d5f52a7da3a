// ANYmal D as Herd uses it: the shipped lumped description and the task's robot constants (SPEC §1).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "sim/model.h"

namespace robot {

// robot/anymal_d.urdf in the source tree: 13 links, 12 revolute joints, collision primitives only
std::string anymal_d_urdf_path();

// the upstream description's inspection payload joints, held at 0 for locomotion
const std::vector<std::string>& anymal_d_frozen_joints();

// the shipped description (no freeze needed: it has no payload joints)
sim::Model load_anymal_d();

// the header comment of robot/anymal_d.urdf: credit to ANYbotics and the BSD-3-Clause notice
const std::string& anymal_d_header();

// default joint angle by joint name: HAA 0; HFE +0.4 front / -0.4 hind; KFE -0.8 front / +0.8 hind.
// Throws std::invalid_argument on a name that is not one of the 12 leg joints.
double anymal_d_default_angle(const std::string& joint_name);

// the default angles in the model's joint order
std::vector<double> anymal_d_default_joint_angles(const sim::Model& m);

// the leg prefixes in the model's order
inline constexpr std::array<const char*, 4> anymal_d_legs = {"LF", "RF", "LH", "RH"};

// the foot sphere of each leg (LF, RF, LH, RH): the one sphere geom on "<leg>_SHANK".
// Throws std::invalid_argument when a shank body is missing or has not exactly one sphere.
std::array<int, 4> anymal_d_foot_geoms(const sim::Model& m);

inline constexpr double anymal_d_spawn_height = 0.6;   // base height at spawn, m
inline constexpr double anymal_d_foot_radius = 0.031455;  // foot sphere radius, m
inline constexpr double anymal_d_kp = 80.0;            // default PD stiffness, N m / rad
inline constexpr double anymal_d_kd = 2.0;             // default PD damping, N m s / rad

}  // namespace robot
