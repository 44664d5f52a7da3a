// Trains the flat task from C++ through herd_runner: config, trainer, checkpoint, evaluation.
//   train_flat [RUN_DIR] [key.path=value ...]
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "rl/runner/config.h"
#include "rl/runner/evaluate.h"
#include "rl/runner/run_folder.h"
#include "rl/runner/train_loop.h"

int main(int argc, char** argv) try {
  const std::string dir = argc > 1 ? argv[1] : "train_flat_run";
  // rl/tasks/flat.yaml, then a short run's overrides, then those of the command line
  std::vector<std::string> overrides = {"num_envs=256", "max_iterations=10", "run_name=example"};
  for (int i = 2; i < argc; ++i) overrides.push_back(argv[i]);
  const rl::TrainConfig cfg = rl::load_train_config(rl::task_config_path("flat"), overrides);

  rl::Trainer trainer(cfg);
  while (trainer.iteration() < cfg.max_iterations) {
    const rl::IterationStats s = trainer.iterate();
    std::printf("iteration %lld: %d episodes, mean reward %.3f\n", (long long)s.iteration, s.episodes, s.mean_reward);
  }

  // a run folder as herd train writes it: the resolved config beside the checkpoint
  std::filesystem::create_directories(dir);
  rl::write_run_config(dir, cfg);
  const std::string ckpt = dir + "/" + rl::checkpoint_name(trainer.iteration());
  trainer.save(ckpt);

  rl::EvalOptions eval;
  eval.episodes = 2;  // per task, with the mean action
  const rl::EvalReport report = rl::evaluate_run(dir, ckpt, eval);
  std::printf("success rate %.3f, mean EPTE-SP of v_x %.3f: %s\n", report.success_rate, report.mean_epte_vx,
              report.csv_path.c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "train_flat: %s\n", e.what());
  return 1;
}
