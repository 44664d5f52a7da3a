// Run folders: logs/<experiment>/<timestamp>[_<run_name>]/ with the resolved config.yaml, the metrics
// and the checkpoints model_<iteration>.ckpt; finding a run and its checkpoint.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "rl/runner/config.h"

namespace rl {

// the local time as YYYY-MM-DD_HH-MM-SS (run and experiment folder names: they sort in time order)
std::string timestamp();

// model_<iteration>.ckpt, and the iteration of such a file name (nullopt for any other name)
std::string checkpoint_name(int64_t iteration);
std::optional<long> checkpoint_iteration(const std::string& file_name);

// logs/<experiment>/<run>/: the folder of load_run ("" or "-1": the newest that holds a checkpoint,
// so a run that failed before its first one does not shadow the good runs), and its checkpoint file
// (checkpoint -1: the highest iteration); throw naming what is missing
std::string find_run(const std::string& logs_root, const std::string& experiment, const std::string& load_run);
std::string find_checkpoint(const std::string& run_dir, int checkpoint);

// the resolved config of a run folder (its config.yaml); for inference (eval, play) without
// observation noise and pushes
TrainConfig load_run_config(const std::string& run_dir);
TrainConfig load_inference_config(const std::string& run_dir);
// writes run_dir/config.yaml (resumed_from: the checkpoint a resumed run started from, or "")
void write_run_config(const std::string& run_dir, const TrainConfig& cfg, const std::string& resumed_from = "");

}  // namespace rl
