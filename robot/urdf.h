// URDF -> sim::Model: a floating base and a tree of 1-DoF joints, fixed links lumped into their
// moving parent (urdfdom parses; Herd checks and lumps). And back: a lumped model written as URDF.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/model.h"

namespace robot {

// bad input in a robot description; the message names the file, the element and the value
struct UrdfError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The root link is the floating base (body 0). Revolute, continuous (-> Revolute, unlimited) and
// prismatic joints make moving bodies; fixed joints and the joints named in `freeze` (held at 0)
// lump their child link into the moving parent: mass, centre of mass, inertia (rotated, parallel
// axis), collision primitives. Visuals are ignored. Bodies are numbered depth first, children in the
// order their joints appear in the file. geom_name is the <collision name="..."> when given, else
// "<urdf link>/<index in that link's collision list>".
sim::Model load_urdf(const std::string& path, const std::vector<std::string>& freeze = {});
sim::Model load_urdf_string(const std::string& xml, const std::string& source_name,
                            const std::vector<std::string>& freeze = {});

// A URDF with one link per moving body (its lumped inertial and collision primitives, each
// <collision> named by its geom_name) and one joint per model joint; numbers with 17 significant
// digits so that load_urdf_string(write_urdf(m)) gives m back. `header` (plain text, no "--")
// goes into an XML comment at the top.
std::string write_urdf(const sim::Model& m, const std::string& header = "");

}  // namespace robot
