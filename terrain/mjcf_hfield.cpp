#include "terrain/mjcf_hfield.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "base/format.h"

namespace terrain {

MjcfHfield write_mjcf_hfield(const sim::Heightfield& f, const std::string& bin_path,
                             const std::string& file_ref, const std::string& name, double base) {
  if (!(base > 0.0)) throw std::invalid_argument("mjcf hfield: base must be > 0, got " + base::num_double(base));
  const double zmin = f.min_height(), span = double(f.max_height()) - zmin;
  const double elevation = span > 0.0 ? span : 1.0;  // MuJoCo needs size[2] > 0
  std::vector<float> data(f.heights().size());
  for (std::size_t k = 0; k < data.size(); ++k)
    data[k] = span > 0.0 ? float((double(f.heights()[k]) - zmin) / span) : 0.0f;
  std::ofstream out(bin_path, std::ios::binary);
  if (!out) throw std::runtime_error("mjcf hfield: cannot open '" + bin_path + "' for writing");
  const std::int32_t dims[2] = {f.ny(), f.nx()};  // nrow (y), ncol (x)
  out.write(reinterpret_cast<const char*>(dims), sizeof dims);
  out.write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size() * sizeof(float)));
  if (!out) throw std::runtime_error("mjcf hfield: cannot write '" + bin_path + "'");
  MjcfHfield m;
  m.asset = "<hfield name=\"" + name + "\" file=\"" + file_ref + "\" size=\"" + base::num_double(f.size_x() / 2) + " " +
            base::num_double(f.size_y() / 2) + " " + base::num_double(elevation) + " " + base::num_double(base) +
            "\"/>";
  m.geom = "<geom name=\"" + name + "\" type=\"hfield\" hfield=\"" + name + "\" pos=\"" +
           base::num_double(f.origin_x() + f.size_x() / 2) + " " + base::num_double(f.origin_y() + f.size_y() / 2) +
           " " + base::num_double(zmin) + "\"/>";
  return m;
}

void write_mjcf_scene(const sim::Heightfield& f, const std::string& xml_path) {
  const std::filesystem::path xml(xml_path);
  std::filesystem::path bin = xml;
  bin.replace_extension(".bin");
  const MjcfHfield h = write_mjcf_hfield(f, bin.string(), bin.filename().string());
  std::ofstream out(xml_path);
  if (!out) throw std::runtime_error("mjcf hfield: cannot open '" + xml_path + "' for writing");
  out << "<mujoco model=\"herd_terrain\">\n"
      << "  <asset>\n    " << h.asset << "\n  </asset>\n"
      << "  <worldbody>\n    " << h.geom << "\n  </worldbody>\n"
      << "</mujoco>\n";
  if (!out) throw std::runtime_error("mjcf hfield: cannot write '" + xml_path + "'");
}

}  // namespace terrain
