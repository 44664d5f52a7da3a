// libFuzzer harness of the URDF loader (robot/urdf.h): any bytes as a robot description. A loaded
// model must write back as URDF and load again with the same bodies, joints and geoms.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "robot/urdf.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  sim::Model m;
  try {
    m = robot::load_urdf_string(xml, "fuzz.urdf");
  } catch (const robot::UrdfError&) {
    return 0;
  }
  const sim::Model back = robot::load_urdf_string(robot::write_urdf(m), "fuzz.urdf written back");
  if (back.nbody != m.nbody || back.njnt != m.njnt || back.ngeom != m.ngeom || back.nq != m.nq || back.nv != m.nv)
    std::abort();
  return 0;
}
