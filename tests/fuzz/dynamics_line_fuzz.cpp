// libFuzzer harness of `herd dynamics`' input (tools/support/dynamics_input.h) on Herd's ANYmal D:
// each line of the input as stdin's line, the dynamics of every line that parses, whose output the
// command checks as it does.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "robot/urdf.h"
#include "sim/dynamics.h"
#include "tools/support/dynamics_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const sim::Model m = robot::load_urdf(HERD_SOURCE_DIR "/robot/anymal_d.urdf");
  const std::string in(reinterpret_cast<const char*>(data), size);
  long line = 0;
  for (size_t b = 0; b <= in.size();) {
    size_t e = in.find('\n', b);
    if (e == std::string::npos) e = in.size();
    ++line;
    try {
      const std::optional<tools::DynamicsInput> d = tools::parse_dynamics_line(in.substr(b, e - b), m.nq, m.nv, line);
      if (d) {
        tools::check_dynamics_output(sim::forward_dynamics(m, d->q, d->v, d->tau), "qacc", line);
        tools::check_dynamics_output(sim::mass_matrix(m, d->q), "M", line);
      }
    } catch (const std::runtime_error&) {
      return 0;  // the command stops at the first bad line
    }
    b = e + 1;
  }
  return 0;
}
