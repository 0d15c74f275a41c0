// A plant from a URDF (the robot's kinematics and inertias) and a pbtune YAML overlay (what a
// URDF does not say: which joints are flexible, drive inertias, springs, damping, friction,
// actuators, encoders, gravity). The schema is in docs/robots.md.
//
// The URDF must describe a fixed-base serial chain: one root link, every link the child of at
// most one joint and the parent of at most one joint, joints revolute, continuous, prismatic or
// fixed (no floating or planar joint, no mimic). Fixed joints are lumped: the body behind a fixed
// joint becomes part of the moving body before it (links before the first moving joint belong to
// the base and are ignored). Every link moved by a joint needs an <inertial> with mass > 0 and a
// positive semidefinite inertia tensor; a massless frame (e.g. tool0) may hang on a fixed joint.
//
// Every error is an InputError of one line naming the file and the element:
//   "<file>:<line>: joint 'j3': ..." for the URDF, "<file>:<line>:<column>: joints.j3.stiffness:
//   ..." for the overlay (as every pbtune loader).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pbtune/model/chain_plant.hpp"

namespace pbtune {

// The chain of a URDF file, fixed joints lumped, with the URDF line of every moving joint.
struct UrdfChain {
  SerialChain<double> chain;    // gravity left at its default; the overlay sets it
  std::vector<int> joint_line;  // line of each moving joint's <joint> element
  std::vector<double> effort;   // URDF <limit effort> of each joint, N m (N); 0 = none given
  std::string root_link, tip_link;
};

// Throws InputError (one line, file and element) when the file is not such a chain.
UrdfChain LoadUrdfChain(const std::string& urdf_path);

struct UrdfPlant {
  std::string name;
  std::string urdf_path;  // as resolved from the overlay
  ChainPlantParams<double> params;
  std::vector<std::string> coordinates;  // n names: a joint's link coordinate is the joint's
                                         // name, a flexible joint's motor is "<joint>_motor"
  Eigen::VectorXd actuator_limit;        // m entries, generalized force (N m or N); +inf = none
  Eigen::VectorXd force_per_amp;         // m entries, N m/A (N/A); 1 when not given
  bool force_per_amp_given{false};       // every joint's actuator states force_per_amp
  Eigen::VectorXd encoder_resolution;  // n entries, rad (m) per count on the coordinate; 0 = exact
};

// Loads the overlay at `overlay_path` and the URDF it names (relative to the overlay).
// Throws InputError naming the file, line and key or element.
UrdfPlant LoadUrdfPlant(const std::string& overlay_path);

}  // namespace pbtune
