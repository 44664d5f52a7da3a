// herd export: a trained policy as ONNX (IsaacLab's layout: obs -> actions, the mean action, the
// observation normalizer folded in) and the JSON a deploy reads, under the run's exported/.
//   herd export --load_run R [--checkpoint C] [--out F]
#include <climits>
#include <iostream>
#include <memory>
#include <string>

#include "rl/runner/export.h"
#include "rl/runner/run_folder.h"
#include "tools/command.h"

namespace {

struct Options {
  std::string load_run, experiment = "flat", logs = "logs", out;
  int checkpoint = -1;
};

void run(const Options& o) {
  const std::string dir = rl::find_run(o.logs, o.experiment, o.load_run);
  const rl::ExportResult r = rl::export_policy(dir, rl::find_checkpoint(dir, o.checkpoint), o.out);
  std::cout << "policy: " << r.onnx_path << " (obs [batch, " << r.num_obs << "] -> actions [batch, " << r.num_actions
            << "], normalizer " << (r.normalizer ? "folded in" : "none") << ")\n"
            << "deploy: " << r.json_path << "\n";
}

const bool registered = tools::register_command("export", "export a trained policy as ONNX with its deploy JSON", [](CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--load_run", o->load_run, "run folder under logs/<experiment>/ (default: the newest)");
  sub.add_option("--checkpoint", o->checkpoint, "iteration of model_<it>.ckpt (default: the newest)")->check(CLI::Range(0, INT_MAX));
  sub.add_option("--out", o->out, "the ONNX file (default: <run>/exported/policy.onnx); the JSON goes beside it (.json)");
  sub.add_option("--experiment", o->experiment, "experiment folder under the logs")->capture_default_str();
  sub.add_option("--logs", o->logs, "root of the run folders")->capture_default_str();
  sub.callback([o] { run(*o); });
});

}  // namespace
