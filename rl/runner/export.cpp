// A run's actor as ONNX through the ONNX project's C++ protobuf classes, and its deploy JSON (see export.h).
#include "rl/runner/export.h"

#include <onnx/checker.h>
#include <onnx/onnx_pb.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "base/thread_pool.h"
#include "rl/locomotion.h"
#include "rl/runner/run_folder.h"
#include "rl/runner/train_loop.h"
#include "robot/anymal_d.h"
#include "sim/step.h"
#include "terrain/height_scan.h"

namespace fs = std::filesystem;

namespace rl {

namespace {

// a float initializer of the given shape, values in row-major order
void add_initializer(onnx::GraphProto& g, const std::string& name, const std::vector<int64_t>& dims,
                     const std::vector<float>& values) {
  onnx::TensorProto* t = g.add_initializer();
  t->set_name(name);
  t->set_data_type(onnx::TensorProto::FLOAT);
  for (int64_t d : dims) t->add_dims(d);
  for (float v : values) t->add_float_data(v);
}

onnx::NodeProto* add_node(onnx::GraphProto& g, const std::string& op, const std::vector<std::string>& inputs,
                          const std::string& output, const std::string& name) {
  onnx::NodeProto* n = g.add_node();
  n->set_op_type(op);
  n->set_name(name);
  for (const auto& in : inputs) n->add_input(in);
  n->add_output(output);
  return n;
}

// a float tensor [batch, dim] with a symbolic batch
void set_io(onnx::ValueInfoProto* v, const std::string& name, int dim) {
  v->set_name(name);
  onnx::TypeProto_Tensor* t = v->mutable_type()->mutable_tensor_type();
  t->set_elem_type(onnx::TensorProto::FLOAT);
  t->mutable_shape()->add_dim()->set_dim_param("batch");
  t->mutable_shape()->add_dim()->set_dim_value(dim);
}

}  // namespace

std::string policy_onnx(const Ppo<float>& ppo, const std::string& doc) {
  const Mlp<float>& actor = ppo.policy().actor();
  const std::vector<int>& sizes = actor.sizes();
  onnx::ModelProto model;
  model.set_ir_version(onnx::IR_VERSION);
  model.set_producer_name("herd");
  model.set_doc_string(doc);
  onnx::OperatorSetIdProto* opset = model.add_opset_import();
  opset->set_domain("");
  opset->set_version(11);  // IsaacLab's exporter's opset
  onnx::GraphProto& g = *model.mutable_graph();
  g.set_name("policy");
  set_io(g.add_input(), "obs", sizes.front());
  set_io(g.add_output(), "actions", sizes.back());

  std::string x = "obs";
  if (const auto& norm = ppo.obs_normalizer()) {
    // rsl_rl's EmpiricalNormalization: (obs - mean) / (std + eps), std + eps rounded to float as Herd does
    const int d = norm->dim();
    std::vector<float> mean(static_cast<size_t>(d)), denom(static_cast<size_t>(d));
    for (int i = 0; i < d; ++i) mean[size_t(i)] = norm->mean()[i], denom[size_t(i)] = norm->std()[i] + float(norm->eps());
    add_initializer(g, "normalizer.mean", {d}, mean);
    add_initializer(g, "normalizer.std_plus_eps", {d}, denom);
    add_node(g, "Sub", {"obs", "normalizer.mean"}, "obs_centered", "normalizer/sub");
    add_node(g, "Div", {"obs_centered", "normalizer.std_plus_eps"}, "obs_normalized", "normalizer/div");
    x = "obs_normalized";
  }
  // layer l: Gemm(x, W_l, b_l, transB = 1) with W_l [out, in] (torch's nn.Linear weight), then ELU
  // but on the last layer
  const float* p = actor.params();
  const int layers = actor.num_layers();
  for (int l = 0; l < layers; ++l) {
    const int in = sizes[size_t(l)], out = sizes[size_t(l) + 1];
    std::vector<float> w(size_t(in) * size_t(out)), b(p + size_t(in) * size_t(out), p + size_t(in) * size_t(out) + out);
    // Herd stores W column-major: W(i, j) at j * out + i
    for (int i = 0; i < out; ++i)
      for (int j = 0; j < in; ++j) w[size_t(i) * size_t(in) + size_t(j)] = p[size_t(j) * size_t(out) + size_t(i)];
    p += size_t(in) * size_t(out) + size_t(out);
    const std::string idx = std::to_string(2 * l);  // torch's Sequential index of the Linear
    add_initializer(g, "actor." + idx + ".weight", {out, in}, w);
    add_initializer(g, "actor." + idx + ".bias", {out}, b);
    const bool last = l + 1 == layers;
    const std::string y = last ? "actions" : "actor." + idx + ".out";
    onnx::NodeProto* gemm = add_node(g, "Gemm", {x, "actor." + idx + ".weight", "actor." + idx + ".bias"}, y, "actor/gemm" + idx);
    onnx::AttributeProto* tb = gemm->add_attribute();
    tb->set_name("transB");
    tb->set_type(onnx::AttributeProto::INT);
    tb->set_i(1);
    x = y;
    if (!last) {
      const std::string act = "actor." + std::to_string(2 * l + 1) + ".out";
      onnx::NodeProto* elu = add_node(g, "Elu", {x}, act, "actor/elu" + std::to_string(2 * l + 1));
      onnx::AttributeProto* alpha = elu->add_attribute();
      alpha->set_name("alpha");
      alpha->set_type(onnx::AttributeProto::FLOAT);
      alpha->set_f(1.0f);
      x = act;
    }
  }
  try {
    onnx::checker::check_model(model);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("the exported ONNX model fails onnx's checker: ") + e.what());
  }
  std::string bytes;
  if (!model.SerializeToString(&bytes)) throw std::runtime_error("cannot serialize the exported ONNX model");
  return bytes;
}

nlohmann::json deploy_info(const TrainConfig& cfg, const sim::Model& m, const Ppo<float>& ppo) {
  using nlohmann::json;
  const LocomotionConfig& e = cfg.env;
  // SPEC §4's order (rl::write_observation), IsaacLab's term names; Herd scales no observation
  struct Term {
    const char* name;
    int size;
    const char* meaning;
  };
  std::vector<Term> terms = {
      {"base_lin_vel", 3, "base linear velocity in the base frame, m/s"},
      {"base_ang_vel", 3, "base angular velocity in the base frame, rad/s"},
      {"projected_gravity", 3, "unit gravity vector in the base frame"},
      {"velocity_commands", 3, "command v_x, v_y (m/s, base frame), w_z (rad/s)"},
      {"joint_pos", kNumActions, "joint angle - default joint angle, rad, joint_names order"},
      {"joint_vel", kNumActions, "joint velocity, rad/s, joint_names order"},
      {"actions", kNumActions, "the previous policy output (raw, before action scale)"},
  };
  const terrain::HeightScanParams hs;
  if (e.height_scan) terms.push_back({"height_scan", 275, "base z - ground z - offset, clipped, at the height_scan grid"});
  json obs = json::array();
  int start = 0;
  for (const Term& t : terms) {
    obs.push_back({{"name", t.name}, {"start", start}, {"size", t.size}, {"scale", 1.0}, {"meaning", t.meaning}});
    start += t.size;
  }
  const std::vector<double> q0 = robot::anymal_d_default_joint_angles(m);
  const sim::DcMotorParams motor = sim::SimParams{}.motor;
  json j = {
      {"format", "herd policy 1"},
      {"onnx", {{"input", "obs"}, {"input_shape", {"batch", start}}, {"output", "actions"},
                {"output_shape", {"batch", kNumActions}}, {"opset", 11},
                {"normalizer_folded", bool(ppo.obs_normalizer())}}},
      {"observation", {{"size", start}, {"terms", obs}, {"noise", "none (training adds IsaacLab's uniform noise)"}}},
      {"action", {{"size", kNumActions}, {"scale", e.action_scale},
                  {"target", "joint_pos_target = default_joint_pos + scale * actions"}, {"clip", nullptr}}},
      {"joint_names", std::vector<std::string>(m.jnt_name.begin(), m.jnt_name.end())},
      {"default_joint_pos", q0},
      {"gains", {{"kp", e.kp}, {"kd", e.kd}}},
      {"motor", {{"model", "dc_motor"}, {"saturation", motor.saturation}, {"effort_limit", motor.effort},
                 {"velocity_limit", motor.vmax}}},
      {"control", {{"physics_dt", e.physics_dt}, {"decimation", e.decimation}, {"period", e.physics_dt * e.decimation}}},
  };
  if (e.height_scan)
    j["height_scan"] = {{"size", {hs.size_x, hs.size_y}}, {"resolution", hs.resolution}, {"offset", hs.offset},
                        {"clip", hs.clip}, {"alignment", "yaw"}, {"ordering", "xy (x fastest)"}};
  return j;
}

ExportResult export_policy(const std::string& run_dir, const std::string& ckpt, const std::string& out_onnx) {
  const TrainConfig cfg = load_inference_config(run_dir);
  const fs::path onnx_path = out_onnx.empty() ? fs::path(run_dir) / "exported" / "policy.onnx" : fs::path(out_onnx);
  fs::path json_path = onnx_path;
  json_path.replace_extension(".json");
  if (json_path == onnx_path) throw std::invalid_argument("--out " + onnx_path.string() + ": the JSON would overwrite the model");
  const sim::Model m = robot::load_anymal_d();
  const int num_obs = num_observations(cfg.env);
  base::ThreadPool pool(1);
  const auto ppo = load_policy(cfg, 1, num_obs, ckpt, pool);
  const std::string bytes = policy_onnx(*ppo, "herd policy from " + ckpt);
  nlohmann::json info = deploy_info(cfg, m, *ppo);
  info["checkpoint"] = ckpt;
  info["onnx"]["file"] = onnx_path.filename().string();
  if (onnx_path.has_parent_path()) fs::create_directories(onnx_path.parent_path());
  auto write = [](const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + p.string());
  };
  write(onnx_path, bytes);
  write(json_path, info.dump(2) + "\n");
  return {onnx_path.string(), json_path.string(), num_obs, kNumActions, bool(ppo->obs_normalizer())};
}

}  // namespace rl
