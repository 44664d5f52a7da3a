#include "tools/support/mujoco_scene.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <thread>

#include "base/format.h"
#include "robot/anymal_d.h"
#include "robot/mjcf.h"

namespace tools {

namespace {

void check_options(const MujocoSceneOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0)
      throw std::invalid_argument(std::string("mujoco scene: ") + name + " = " + base::num_double(v) +
                                  " must be positive");
  };
  auto finite_nonneg = [](double v, const char* name) {
    if (!std::isfinite(v) || v < 0.0)
      throw std::invalid_argument(std::string("mujoco scene: ") + name + " = " + base::num_double(v) +
                                  " must be finite and >= 0");
  };
  positive(o.dt, "dt");
  finite_nonneg(o.mu, "mu");
  finite_nonneg(o.kp, "kp");
  finite_nonneg(o.kd, "kd");
  if (!std::isfinite(o.window_half) || !std::isfinite(o.center_x) || !std::isfinite(o.center_y))
    throw std::invalid_argument("mujoco scene: window_half/center must be finite");
}

// the field's vertices within the window as the MJCF hfield placeholder (row = y, column = x)
robot::MjcfHeightfield window_of(const sim::Heightfield& f, const MujocoSceneOptions& o) {
  int i0 = 0, j0 = 0, i1 = f.nx() - 1, j1 = f.ny() - 1;
  if (o.window_half > 0.0) {
    auto lo = [&](double c, double origin, int n) {
      return std::clamp(int(std::floor((c - o.window_half - origin) / f.res())), 0, n - 2);
    };
    auto hi = [&](double c, double origin, int n, int l) {
      return std::clamp(int(std::ceil((c + o.window_half - origin) / f.res())), l + 1, n - 1);
    };
    i0 = lo(o.center_x, f.origin_x(), f.nx());
    j0 = lo(o.center_y, f.origin_y(), f.ny());
    i1 = hi(o.center_x, f.origin_x(), f.nx(), i0);
    j1 = hi(o.center_y, f.origin_y(), f.ny(), j0);
  }
  robot::MjcfHeightfield h;
  h.ncol = i1 - i0 + 1;
  h.nrow = j1 - j0 + 1;
  h.spacing = f.res();
  h.center_x = f.origin_x() + 0.5 * (i0 + i1) * f.res();
  h.center_y = f.origin_y() + 0.5 * (j0 + j1) * f.res();
  h.height.resize(std::size_t(h.nrow) * h.ncol);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) h.height[std::size_t(j - j0) * h.ncol + (i - i0)] = f.at(i, j);
  return h;
}

}  // namespace

MjModelPtr load_mjcf_string(const std::string& xml) {
  std::string path = "/tmp/herd_scene_XXXXXX.xml";
  int fd = mkstemps(path.data(), 4);
  if (fd < 0) throw std::runtime_error("mujoco scene: cannot create a temporary file in /tmp");
  FILE* f = fdopen(fd, "w");
  const bool ok = f && std::fwrite(xml.data(), 1, xml.size(), f) == xml.size();
  if (f) std::fclose(f);
  if (!ok) {
    std::remove(path.c_str());
    throw std::runtime_error("mujoco scene: cannot write " + path);
  }
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  std::remove(path.c_str());
  if (!m) throw std::runtime_error(std::string("mujoco scene: MuJoCo rejected the MJCF: ") + error);
  return MjModelPtr(m);
}

MujocoScene::MujocoScene(const sim::Model& m, const sim::Heightfield* field, const MujocoSceneOptions& o)
    : herd_(m), opt_(o) {
  check_options(o);
  robot::MjcfOptions mo;
  mo.timestep = o.dt;
  mo.contacts = o.contacts;
  mo.self_collision = false;
  mo.floor = !field && o.plane;
  robot::MjcfHeightfield hf;
  if (field) {
    hf = window_of(*field, o);
    mo.heightfield_enabled = true;
    mo.heightfield = hf;
  }
  mj_ = load_mjcf_string(robot::to_mjcf(m, mo));
  if (field) {
    const std::vector<float> data = robot::mjcf_hfield_data(hf);
    std::copy(data.begin(), data.end(), mj_->hfield_data + mj_->hfield_adr[0]);
    terrain_geom_ = mj_name2id(mj_.get(), mjOBJ_GEOM, "terrain");
    if (terrain_geom_ < 0) throw std::runtime_error("mujoco scene: no terrain geom in the MJCF");
  } else if (mo.floor) {
    terrain_geom_ = mj_name2id(mj_.get(), mjOBJ_GEOM, "floor");
    if (terrain_geom_ < 0) throw std::runtime_error("mujoco scene: no floor geom in the MJCF");
  }
  // MuJoCo's contact friction is the max of the pair's: every geom gets mu
  for (int g = 0; g < mj_->ngeom; ++g) mj_->geom_friction[3 * g] = o.mu;
  if (mj_->nq != m.nq || mj_->nv != m.nv)
    throw std::runtime_error("mujoco scene: MuJoCo's nq/nv differ from Herd's model");
  q_default_ = robot::anymal_d_default_joint_angles(m);
  for (int g : robot::anymal_d_foot_geoms(m)) {
    const int id = mj_name2id(mj_.get(), mjOBJ_GEOM, m.geom_name[g].c_str());
    if (id < 0) throw std::runtime_error("mujoco scene: foot geom '" + m.geom_name[g] + "' missing");
    foot_geoms_.push_back(id);
  }
}

MjDataPtr MujocoScene::make_data() const {
  mjData* d = mj_makeData(mj_.get());
  if (!d) throw std::runtime_error("mujoco scene: mj_makeData failed");
  return MjDataPtr(d);
}

void MujocoScene::reset(mjData* d, double x, double y, double z) const {
  mj_resetData(mj_.get(), d);
  d->qpos[0] = x;
  d->qpos[1] = y;
  d->qpos[2] = z;
  d->qpos[3] = 1.0;
  d->qpos[4] = d->qpos[5] = d->qpos[6] = 0.0;
  for (int j = 0; j < herd_.njnt; ++j) d->qpos[7 + j] = q_default_[j];
  mj_forward(mj_.get(), d);
}

void MujocoScene::motor_torques(const mjData* d, const double* q_target, double* tau) const {
  const double* qt = q_target ? q_target : q_default_.data();
  for (int j = 0; j < herd_.njnt; ++j)
    tau[j] = sim::dc_motor_torque(opt_.motor, opt_.kp, opt_.kd, qt[j], d->qpos[7 + j], d->qvel[6 + j]);
}

void MujocoScene::step(mjData* d, const double* q_target) const {
  motor_torques(d, q_target, d->qfrc_applied + 6);
  for (int k = 0; k < 6; ++k) d->qfrc_applied[k] = 0.0;
  mj_step(mj_.get(), d);
}

int robot_terrain_contacts(const MujocoScene& scene, const mjData* d, double* normal_force_sum) {
  const mjModel* m = scene.model();
  int n = 0;
  double fsum = 0.0;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const bool terrain = con.geom1 == scene.terrain_geom() || con.geom2 == scene.terrain_geom();
    if (!terrain) continue;
    ++n;
    if (normal_force_sum) {
      mjtNum f[6];
      mj_contactForce(m, d, c, f);
      fsum += f[0];
    }
  }
  if (normal_force_sum) *normal_force_sum = fsum;
  return n;
}

MujocoBenchResult run_mujoco_bench(const MujocoScene& scene, const std::vector<terrain::Spawn>& spawns,
                                   const MujocoBenchOptions& o) {
  if (o.envs < 1) throw std::invalid_argument("mujoco bench: envs = " + std::to_string(o.envs) + " must be >= 1");
  if (o.steps < 1) throw std::invalid_argument("mujoco bench: steps = " + std::to_string(o.steps) + " must be >= 1");
  if (o.settle_steps < 0) throw std::invalid_argument("mujoco bench: settle_steps must be >= 0");
  if (o.threads < 1) throw std::invalid_argument("mujoco bench: threads = " + std::to_string(o.threads) + " must be >= 1");
  if (o.decimation < 1) throw std::invalid_argument("mujoco bench: decimation must be >= 1");
  if (!std::isfinite(o.noise) || o.noise < 0.0) throw std::invalid_argument("mujoco bench: noise must be >= 0");
  const int nj = scene.herd_model().njnt;
  const MujocoSceneOptions& so = scene.options();

  // the envs, dropped at their spawns and settled (untimed)
  std::vector<MjDataPtr> data;
  std::vector<double> ground(o.envs, 0.0);
  for (int e = 0; e < o.envs; ++e) {
    terrain::Spawn s{so.center_x, so.center_y, 0.0};
    if (!spawns.empty()) s = spawns[e % spawns.size()];
    ground[e] = s.z;
    data.push_back(scene.make_data());
    scene.reset(data.back().get(), s.x, s.y, s.z + o.drop_height);
  }
  for (int k = 0; k < o.settle_steps; ++k)
    for (auto& d : data) scene.step(d.get());

  // each thread steps envs [begin, end) with its own rng and target buffer
  std::vector<long long> contacts(o.threads, 0);
  auto work = [&](int t, int begin, int end) {
    std::mt19937_64 rng(o.seed * 1000003ULL + t);
    std::uniform_real_distribution<double> u(-o.noise, o.noise);
    std::vector<double> target(std::size_t(nj) * (end - begin));
    long long ncon = 0;
    for (int k = 0; k < o.steps; ++k) {
      if (k % o.decimation == 0)
        for (std::size_t i = 0; i < target.size(); ++i) target[i] = scene.default_angles()[i % nj] + u(rng);
      for (int e = begin; e < end; ++e) {
        scene.step(data[e].get(), target.data() + std::size_t(nj) * (e - begin));
        ncon += robot_terrain_contacts(scene, data[e].get());
      }
    }
    contacts[t] = ncon;
  };
  const int nthreads = std::min(o.threads, o.envs);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 1; t < nthreads; ++t)
    pool.emplace_back(work, t, o.envs * t / nthreads, o.envs * (t + 1) / nthreads);
  work(0, 0, o.envs / nthreads);
  for (auto& th : pool) th.join();
  const auto t1 = std::chrono::steady_clock::now();

  MujocoBenchResult r;
  r.seconds = std::chrono::duration<double>(t1 - t0).count();
  r.env_steps = (long long)o.envs * o.steps;
  r.steps_per_s = r.seconds > 0.0 ? r.env_steps / r.seconds : 0.0;
  long long total = 0;
  for (long long c : contacts) total += c;
  r.contacts_per_env = double(total) / double(r.env_steps);
  for (int e = 0; e < o.envs; ++e) r.base_z_mean += (data[e]->qpos[2] - ground[e]) / o.envs;
  return r;
}

}  // namespace tools
