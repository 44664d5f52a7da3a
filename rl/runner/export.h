// `herd export`: a run's actor as ONNX in IsaacLab's layout (its rsl_rl exporter: input "obs"
// [batch, num_obs] float, output "actions" [batch, 12], the mean action, the empirical observation
// normalizer folded in as (obs - mean) / (std + eps)) and, beside it, the JSON a deploy reads:
// observation layout and scales, action scale, default joint positions, gains, control period.
#pragma once
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "rl/ppo/ppo.h"
#include "rl/runner/config.h"
#include "sim/model.h"

namespace rl {

struct ExportResult {
  std::string onnx_path, json_path;
  int num_obs = 0, num_actions = 0;
  bool normalizer = false;  // the empirical normalizer is folded into the graph
};

// the ONNX model (opset 11, serialized ModelProto) of ppo's deterministic actor; checked with onnx's
// checker (std::runtime_error naming what it rejects)
std::string policy_onnx(const Ppo<float>& ppo, const std::string& doc);

// what a deploy needs besides the graph, for a policy trained with cfg on model m
nlohmann::json deploy_info(const TrainConfig& cfg, const sim::Model& m, const Ppo<float>& ppo);

// writes checkpoint ckpt of the run in run_dir as out_onnx ("": run_dir/exported/policy.onnx) and
// its JSON beside it (the same name with .json); folders are created
ExportResult export_policy(const std::string& run_dir, const std::string& ckpt, const std::string& out_onnx = "");

}  // namespace rl
