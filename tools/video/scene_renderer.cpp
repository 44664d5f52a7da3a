#include "tools/video/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "base/format.h"
#include "robot/anymal_d.h"
#include "robot/mjcf.h"

namespace tools {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kArrowHeight = 0.5;  // m above the base
constexpr double kArrowScale = 0.5;   // m per m/s
constexpr double kCheckerPeriod = 2.0;  // m: two 1 m squares (robot/mjcf.cpp's herd_ground)

void add_arrow(mjvScene& scn, const double from[3], double dx, double dy, const float rgba[4]) {
  if (std::hypot(dx, dy) < 0.05 || scn.ngeom >= scn.maxgeom) return;  // below 5 cm/s: no arrow
  mjvGeom* g = scn.geoms + scn.ngeom++;
  mjv_initGeom(g, mjGEOM_ARROW, nullptr, nullptr, nullptr, rgba);
  mjv_makeConnector(g, mjGEOM_ARROW, 0.025, from[0], from[1], from[2], from[0] + kArrowScale * dx,
                    from[1] + kArrowScale * dy, from[2]);
  g->category = mjCAT_DECOR;
}

double yaw_of(const double* quat) {
  const double w = quat[0], x = quat[1], y = quat[2], z = quat[3];
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

}  // namespace

void check_render_options(const RenderOptions& o) {
  auto bad = [](const std::string& what, const std::string& value, const std::string& why) {
    throw std::invalid_argument("video: " + what + " " + value + " " + why);
  };
  if (o.width < 16 || o.height < 16 || o.width > 7680 || o.height > 4320 || o.width % 2 || o.height % 2)
    bad("size", std::to_string(o.width) + "x" + std::to_string(o.height), "must be even and within 16x16 .. 7680x4320");
  if (!(o.window_half >= 1.0 && o.window_half <= 100.0))
    bad("window_half", base::num_double(o.window_half), "must be in [1, 100] m");
  if (!(o.distance > 0.1 && o.distance <= 100.0)) bad("distance", base::num_double(o.distance), "must be in (0.1, 100] m");
  if (!(std::abs(o.elevation) <= 90.0)) bad("elevation", base::num_double(o.elevation), "must be in [-90, 90] deg");
  if (!std::isfinite(o.azimuth_offset)) bad("azimuth_offset", base::num_double(o.azimuth_offset), "must be finite");
}

std::array<double, 3> rotate_to_world(const double* q, const std::array<double, 3>& v) {
  // v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
  const double w = q[0], ux = q[1], uy = q[2], uz = q[3];
  const double cx = uy * v[2] - uz * v[1], cy = uz * v[0] - ux * v[2], cz = ux * v[1] - uy * v[0];
  return {v[0] + 2.0 * (w * cx + uy * cz - uz * cy), v[1] + 2.0 * (w * cy + uz * cx - ux * cz),
          v[2] + 2.0 * (w * cz + ux * cy - uy * cx)};
}

SceneRenderer::SceneRenderer(const sim::Model& m, const sim::Heightfield& field, const RenderOptions& o,
                             std::string title)
    : field_(field), opt_(o), title_(std::move(title)) {
  check_render_options(o);
  const int half = int(std::lround(o.window_half / field.res()));
  ncol_ = std::min(2 * half + 1, field.nx());
  nrow_ = std::min(2 * half + 1, field.ny());
  const int period = int(std::lround(kCheckerPeriod / field.res()));
  step_ = std::abs(period * field.res() - kCheckerPeriod) < 1e-9 ? period : 1;
  zmin_ = field.min_height();
  zrange_ = field.max_height() > zmin_ ? field.max_height() - zmin_ : 1.0f;

  robot::MjcfOptions mo;
  mo.visual = true;
  mo.heightfield_enabled = true;
  mo.heightfield.nrow = nrow_;
  mo.heightfield.ncol = ncol_;
  mo.heightfield.spacing = field.res();
  mo.heightfield.height.assign(std::size_t(nrow_) * ncol_, 0.0);
  mj_ = load_mjcf_string(robot::to_mjcf(m, mo));
  d_.reset(mj_makeData(mj_.get()));
  if (!d_) throw std::runtime_error("video: mj_makeData failed");
  terrain_geom_ = mj_name2id(mj_.get(), mjOBJ_GEOM, "terrain");
  light_ = mj_name2id(mj_.get(), mjOBJ_LIGHT, "herd_sun");
  if (terrain_geom_ < 0 || light_ < 0) throw std::runtime_error("video: the MJCF lacks the terrain geom or the light");
  mj_->hfield_size[2] = zrange_;  // whole-field scale: a moved window keeps every height

  // ANYmal's colours: a red base, dark legs, black feet
  const auto feet = robot::anymal_d_foot_geoms(m);
  for (int g = 0; g < m.ngeom; ++g) {
    const int id = mj_name2id(mj_.get(), mjOBJ_GEOM, m.geom_name[g].c_str());
    if (id < 0) continue;
    const bool foot = std::find(feet.begin(), feet.end(), g) != feet.end();
    const float base[4] = {0.78f, 0.16f, 0.14f, 1.0f}, leg[4] = {0.22f, 0.22f, 0.24f, 1.0f},
                dark[4] = {0.06f, 0.06f, 0.06f, 1.0f};
    const float* c = foot ? dark : m.geom_body[g] == 0 ? base : leg;
    std::copy(c, c + 4, mj_->geom_rgba + 4 * id);
  }

  // a robot-sized scene: clip planes, shadow box and fog in metres through stat.extent = 1
  mj_->stat.extent = 1.0;
  mj_->vis.map.znear = 0.02;
  mj_->vis.map.zfar = 200.0;
  mj_->vis.map.shadowclip = 4.0;
  mj_->vis.map.shadowscale = 0.6;
  mj_->vis.map.fogstart = float(0.6 * o.window_half);
  mj_->vis.map.fogend = float(1.1 * o.window_half);
  const float fog[4] = {0.55f, 0.62f, 0.7f, 1.0f};
  std::copy(fog, fog + 4, mj_->vis.rgba.fog);
  mj_->vis.quality.shadowsize = 2048;
  mj_->vis.global.offwidth = o.width;
  mj_->vis.global.offheight = o.height;
  mj_->vis.headlight.ambient[0] = mj_->vis.headlight.ambient[1] = mj_->vis.headlight.ambient[2] = 0.35f;
  mj_->vis.headlight.diffuse[0] = mj_->vis.headlight.diffuse[1] = mj_->vis.headlight.diffuse[2] = 0.4f;

  place_window(0.0, 0.0);
  mjv_defaultScene(&scn_);
  mjv_defaultCamera(&cam_);
  mjv_defaultOption(&vopt_);
  mjr_defaultContext(&con_);
  mjv_makeScene(mj_.get(), &scn_, 256);
  mjr_makeContext(mj_.get(), &con_, o.height >= 600 ? mjFONTSCALE_150 : mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN || con_.offWidth < o.width || con_.offHeight < o.height)
    throw std::runtime_error("video: MuJoCo's offscreen buffer is " + std::to_string(con_.offWidth) + "x" +
                             std::to_string(con_.offHeight) + ", not " + std::to_string(o.width) + "x" +
                             std::to_string(o.height));
  scn_.flags[mjRND_FOG] = 1;
  scn_.flags[mjRND_SHADOW] = 1;
  scn_.flags[mjRND_SKYBOX] = 1;
  cam_.type = mjCAMERA_FREE;
  cam_.distance = o.distance;
  cam_.elevation = o.elevation;
  rgb_.resize(std::size_t(o.width) * o.height * 3);
}

SceneRenderer::~SceneRenderer() {
  mjr_freeContext(&con_);
  mjv_freeScene(&scn_);
}

std::array<double, 2> SceneRenderer::window_center() const {
  const double half_span = 0.5 * (ncol_ - 1) * field_.res(), half_rows = 0.5 * (nrow_ - 1) * field_.res();
  return {field_.origin_x() + i0_ * field_.res() + half_span, field_.origin_y() + j0_ * field_.res() + half_rows};
}

void SceneRenderer::place_window(double x, double y) {
  auto first = [&](double c, double origin, int n, int size) {
    int i = int(std::lround((c - origin) / field_.res())) - (size - 1) / 2;
    i = int(std::floor(double(i) / step_ + 0.5)) * step_;
    return std::clamp(i, 0, n - size);
  };
  if (i0_ >= 0) {
    // move only once the robot is a third of the window away from its centre
    const std::array<double, 2> c = window_center();
    if (std::abs(x - c[0]) < opt_.window_half / 3 && std::abs(y - c[1]) < opt_.window_half / 3) return;
  }
  const int i0 = first(x, field_.origin_x(), field_.nx(), ncol_), j0 = first(y, field_.origin_y(), field_.ny(), nrow_);
  if (i0 == i0_ && j0 == j0_) return;
  const bool uploaded = i0_ >= 0;
  i0_ = i0, j0_ = j0;
  float* data = mj_->hfield_data + mj_->hfield_adr[0];
  for (int j = 0; j < nrow_; ++j)
    for (int i = 0; i < ncol_; ++i) data[std::size_t(j) * ncol_ + i] = (field_.at(i0_ + i, j0_ + j) - zmin_) / zrange_;
  const std::array<double, 2> c = window_center();
  mj_->geom_pos[3 * terrain_geom_ + 0] = c[0];
  mj_->geom_pos[3 * terrain_geom_ + 1] = c[1];
  mj_->geom_pos[3 * terrain_geom_ + 2] = zmin_;
  if (uploaded) mjr_uploadHField(mj_.get(), &con_, 0);
}

const std::vector<std::uint8_t>& SceneRenderer::render(const RenderFrame& f) {
  if (!f.q) throw std::invalid_argument("video: a frame without q");
  for (int i = 0; i < mj_->nq; ++i) d_->qpos[i] = std::isfinite(f.q[i]) ? f.q[i] : 0.0;
  const double* base = d_->qpos;
  place_window(base[0], base[1]);
  // the sun's shadow box follows the robot
  mj_->light_pos[3 * light_ + 0] = base[0];
  mj_->light_pos[3 * light_ + 1] = base[1];
  mj_->light_pos[3 * light_ + 2] = base[2] + 10.0;
  mj_kinematics(mj_.get(), d_.get());
  mj_camlight(mj_.get(), d_.get());

  const double yaw = yaw_of(base + 3);
  if (!have_azimuth_) {
    azimuth_ = yaw * 180.0 / kPi + opt_.azimuth_offset;
    have_azimuth_ = true;
  }
  cam_.azimuth = azimuth_;
  for (int k = 0; k < 3; ++k) cam_.lookat[k] = base[k];
  mjv_updateScene(mj_.get(), d_.get(), &vopt_, nullptr, &cam_, mjCAT_ALL, &scn_);

  const double from[3] = {base[0], base[1], base[2] + kArrowHeight};
  const double c = std::cos(yaw), s = std::sin(yaw);
  const float green[4] = {0.1f, 0.85f, 0.2f, 1.0f}, blue[4] = {0.15f, 0.35f, 0.95f, 1.0f};
  if (f.command) add_arrow(scn_, from, c * (*f.command)[0] - s * (*f.command)[1], s * (*f.command)[0] + c * (*f.command)[1], green);
  add_arrow(scn_, from, f.lin_vel_world[0], f.lin_vel_world[1], blue);

  const mjrRect viewport = {0, 0, opt_.width, opt_.height};
  mjr_render(viewport, &scn_, &con_);
  // the velocities in the heading frame, as the command is given
  const double vx = c * f.lin_vel_world[0] + s * f.lin_vel_world[1], vy = -s * f.lin_vel_world[0] + c * f.lin_vel_world[1];
  char values[256];
  std::string labels;
  if (f.command) {
    std::snprintf(values, sizeof values, "vx %+.2f  vy %+.2f  wz %+.2f\nvx %+.2f  vy %+.2f  wz %+.2f\n%.2f s",
                  (*f.command)[0], (*f.command)[1], (*f.command)[2], vx, vy, f.wz, f.t);
    labels = "command (green)\nvelocity (blue)\ntime";
  } else {
    std::snprintf(values, sizeof values, "vx %+.2f  vy %+.2f  wz %+.2f\n%.2f s", vx, vy, f.wz, f.t);
    labels = "velocity (blue)\ntime";
  }
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels.c_str(), values, &con_);
  if (!title_.empty()) mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, title_.c_str(), nullptr, &con_);
  mjr_readPixels(rgb_.data(), nullptr, viewport, &con_);
  return rgb_;
}

}  // namespace tools
