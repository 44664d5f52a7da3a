#include "robot/anymal_d.h"

#include <stdexcept>

#include "robot/urdf.h"

namespace robot {

std::string anymal_d_urdf_path() { return std::string(HERD_SOURCE_DIR) + "/robot/anymal_d.urdf"; }

const std::vector<std::string>& anymal_d_frozen_joints() {
  static const std::vector<std::string> j = {"inspection_payload_mount_to_pan", "inspection_payload_pan_to_tilt"};
  return j;
}

sim::Model load_anymal_d() { return load_urdf(anymal_d_urdf_path()); }

const std::string& anymal_d_header() {
  static const std::string h =
      "Herd's lumped description of ANYmal D, written by the herd model command (write-urdf option)\n"
      "from the upstream anymal.urdf with the joints inspection_payload_mount_to_pan and\n"
      "inspection_payload_pan_to_tilt frozen: one link per moving body (its fixed links and the frozen\n"
      "inspection payload lumped into it: mass, centre of mass, inertia, collision primitives), the\n"
      "upstream joint limits, no visuals, no meshes. Regenerate it rather than edit it by hand.\n"
      "\n"
      "Its figures are derived from anymal_d_simple_description by ANYbotics\n"
      "(https://github.com/ANYbotics/anymal_d_simple_description), used under this licence:\n"
      "\n"
      "Copyright 2023, ANYbotics AG.\n"
      "\n"
      "Redistribution and use in source and binary forms, with or without\n"
      "modification, are permitted provided that the following conditions\n"
      "are met:\n"
      "\n"
      "1. Redistributions of source code must retain the above copyright\n"
      "   notice, this list of conditions and the following disclaimer.\n"
      "\n"
      "2. Redistributions in binary form must reproduce the above copyright\n"
      "   notice, this list of conditions and the following disclaimer in\n"
      "   the documentation and/or other materials provided with the\n"
      "   distribution.\n"
      "\n"
      "3. Neither the name of the copyright holder nor the names of its\n"
      "   contributors may be used to endorse or promote products derived\n"
      "   from this software without specific prior written permission.\n"
      "\n"
      "THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS\n"
      "\"AS IS\" AND ANY EXPRESS OR IMPLIED WARRANTIES, INCLUDING, BUT NOT\n"
      "LIMITED TO, THE IMPLIED WARRANTIES OF MERCHANTABILITY AND FITNESS FOR\n"
      "A PARTICULAR PURPOSE ARE DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT\n"
      "HOLDER OR CONTRIBUTORS BE LIABLE FOR ANY DIRECT, INDIRECT, INCIDENTAL,\n"
      "SPECIAL, EXEMPLARY, OR CONSEQUENTIAL DAMAGES (INCLUDING, BUT NOT\n"
      "LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR SERVICES; LOSS OF USE,\n"
      "DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED AND ON ANY\n"
      "THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT\n"
      "(INCLUDING NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE\n"
      "OF THIS SOFTWARE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE.\n";
  return h;
}

double anymal_d_default_angle(const std::string& name) {
  // "<LF|RF|LH|RH>_<HAA|HFE|KFE>"
  const bool leg = name.size() == 6 && name[2] == '_' && (name[0] == 'L' || name[0] == 'R') &&
                   (name[1] == 'F' || name[1] == 'H');
  const std::string j = leg ? name.substr(3) : "";
  if (j != "HAA" && j != "HFE" && j != "KFE")
    throw std::invalid_argument("anymal_d_default_angle: '" + name + "' is not an ANYmal D leg joint");
  const bool front = name[1] == 'F';
  if (j == "HAA") return 0.0;
  if (j == "HFE") return front ? 0.4 : -0.4;
  return front ? -0.8 : 0.8;
}

std::array<int, 4> anymal_d_foot_geoms(const sim::Model& m) {
  std::array<int, 4> feet{};
  for (int leg = 0; leg < 4; ++leg) {
    const std::string shank = std::string(anymal_d_legs[leg]) + "_SHANK";
    const int b = m.body_id(shank);
    if (b < 0) throw std::invalid_argument("anymal_d_foot_geoms: model '" + m.name + "' has no body '" + shank + "'");
    int found = 0;
    for (int g = 0; g < m.ngeom; ++g)
      if (m.geom_body[g] == b && m.geom_type[g] == sim::GeomType::Sphere) feet[leg] = g, ++found;
    if (found != 1)
      throw std::invalid_argument("anymal_d_foot_geoms: body '" + shank + "' has " + std::to_string(found) +
                                  " sphere geoms, not 1");
  }
  return feet;
}

std::vector<double> anymal_d_default_joint_angles(const sim::Model& m) {
  std::vector<double> q(m.njnt);
  for (int j = 0; j < m.njnt; ++j) q[j] = anymal_d_default_angle(m.jnt_name[j]);
  return q;
}

}  // namespace robot
