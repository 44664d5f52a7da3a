// Test helpers around MuJoCo, the reference: loading MJCF text and owning mjModel / mjData.
#pragma once
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

namespace test_support {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// loads XML text (MJCF, or URDF when suffix is ".urdf") through a temporary file; throws with
// MuJoCo's message when the compiler rejects it; MuJoCo's warnings land in *warning if given
inline MjModelPtr load_xml_string(const std::string& xml, const std::string& suffix = ".xml",
                                  std::string* warning = nullptr) {
  std::string path = "/tmp/herd_mujoco_XXXXXX" + suffix;
  int fd = mkstemps(path.data(), static_cast<int>(suffix.size()));
  if (fd < 0) throw std::runtime_error("cannot create a temporary file for MuJoCo");
  FILE* f = fdopen(fd, "w");
  bool ok = f && std::fwrite(xml.data(), 1, xml.size(), f) == xml.size();
  if (f) std::fclose(f);
  if (!ok) {
    std::remove(path.c_str());
    throw std::runtime_error("cannot write " + path);
  }
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  std::remove(path.c_str());
  if (!m) throw std::runtime_error(std::string("MuJoCo rejected the XML: ") + error);
  if (warning) *warning = error;
  return MjModelPtr(m);
}

// the full 3x3 inertia (row-major) MuJoCo holds as principal moments + iquat, in body axes
inline std::array<double, 9> mujoco_body_inertia(const mjModel* m, int body) {
  mjtNum r[9];
  mju_quat2Mat(r, m->body_iquat + 4 * body);
  std::array<double, 9> out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) out[3 * i + j] += r[3 * i + k] * m->body_inertia[3 * body + k] * r[3 * j + k];
  return out;
}

}  // namespace test_support
