// The defaults sweep of curriculum/README.md: LP-ACRL's open parameters (beta, floor, stage length,
// estimator, unsampled-task policy) and the baselines on the synthetic bandit (curriculum/bandit.h).
// A measurement tool, not a benchmark of speed and not a test:
//   herd_bench_curriculum_sweep [--scenario ladder|grid|grid-transfer|all] [--seeds N] [--part beta|stage|baselines|all]
//                               [--episode-iterations D]   (1: episodes end every iteration; 42: 1000-step
//                                                           episodes at 24 steps per iteration)
// prints markdown tables; every row is the mean over N seeds (curriculum seed s, bandit noise seed s).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "curriculum/bandit.h"
#include "curriculum/curriculum.h"

using namespace curriculum;

namespace {

struct Scenario {
  std::string name;
  TaskSpace space;
  BanditConfig bandit;
  int iterations;
};

struct Row {
  double t_all = 0;      // ladder: iterations to master every learnable task; grid: 90% of them
  double t_half = 0;     // iterations to master half of the learnable tasks
  int never = 0;         // seeds that never reached t_all (counted as the horizon)
  double unlearnable = 0;
  double min_mastered = 0;  // lowest probability of a mastered task, x N (1 = uniform share)
  double final_mastered = 0;
};

Scenario ladder() {
  TaskSpaceConfig c;
  c.dims.push_back({"task", DimKind::Categorical, {"easy", "medium", "slow", "gated", "unlearnable"}, 0, 0, 0});
  return {"ladder", TaskSpace(c), ladder_scenario(), 2000};
}

Scenario grid(double transfer) {
  TaskSpace s(experiment_c_config());
  return {transfer > 0.0 ? "grid-transfer" : "grid", s, grid_scenario(s, transfer), 3000};
}

int g_episode_iterations = 1;

Row run(const Scenario& sc, const CurriculumConfig& base, int seeds) {
  Row row;
  const bool is_grid = sc.name != "ladder";
  int learnable = 0;
  for (const BanditTask& t : sc.bandit.tasks) learnable += t.learnable;
  for (int s = 0; s < seeds; ++s) {
    CurriculumConfig cfg = base;
    cfg.seed = 1000 + static_cast<std::uint64_t>(s);
    Curriculum cur(sc.space, cfg);
    Bandit bandit(sc.bandit);
    BanditRunConfig rc;
    rc.iterations = sc.iterations;
    rc.episode_iterations = g_episode_iterations;
    rc.seed = 77 + static_cast<std::uint64_t>(s);
    const BanditRun r = run_bandit(cur, bandit, rc);
    int t_all = is_grid ? iteration_to_master_fraction(r, sc.bandit, 0.9) : r.all_mastered_iteration;
    if (t_all < 0) {
      row.never += 1;
      t_all = sc.iterations;
    }
    int t_half = iteration_to_master_fraction(r, sc.bandit, 0.5);
    if (t_half < 0) t_half = sc.iterations;
    row.t_all += t_all;
    row.t_half += t_half;
    row.unlearnable += r.unlearnable_share;
    row.min_mastered += r.min_mastered_prob * sc.space.num_tasks();
    int mastered = 0;
    for (std::size_t t = 0; t < r.final_competence.size(); ++t)
      mastered += sc.bandit.tasks[t].learnable && r.final_competence[t] >= sc.bandit.mastery;
    row.final_mastered += static_cast<double>(mastered) / learnable;
  }
  row.t_all /= seeds;
  row.t_half /= seeds;
  row.unlearnable /= seeds;
  row.min_mastered /= seeds;
  row.final_mastered /= seeds;
  return row;
}

void header(const Scenario& sc) {
  const char* all = sc.name != "ladder" ? "iters to 90%" : "iters to all";
  std::printf("| %-44s | %s | iters to 50%% | never | unlearnable share | min mastered p x N | mastered at end |\n",
              "config", all);
  std::printf("|---|---|---|---|---|---|---|\n");
}

void print(const std::string& label, const Row& r) {
  std::printf("| %-44s | %7.0f | %7.0f | %d | %.3f | %.2f | %.3f |\n", label.c_str(), r.t_all, r.t_half, r.never,
              r.unlearnable, r.min_mastered, r.final_mastered);
  std::fflush(stdout);
}

std::string describe(const CurriculumConfig& c) {
  char est[48], buf[160];
  if (c.estimator.kind == EstimatorKind::Ema)
    std::snprintf(est, sizeof est, "ema %.2f", c.estimator.ema_alpha);
  else if (c.estimator.kind == EstimatorKind::Window)
    std::snprintf(est, sizeof est, "window %d", c.estimator.window);
  else
    std::snprintf(est, sizeof est, "mean");
  std::snprintf(buf, sizeof buf, "%s b=%g f=%g L=%d %s %s", c.method.c_str(), c.beta, c.floor, c.stage_length, est,
                unsampled_name(c.estimator.unsampled));
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::string which = "all", part = "all";
  int seeds = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--scenario" && i + 1 < argc) which = argv[++i];
    else if (a == "--seeds" && i + 1 < argc) seeds = std::atoi(argv[++i]);
    else if (a == "--part" && i + 1 < argc) part = argv[++i];
    else if (a == "--episode-iterations" && i + 1 < argc) g_episode_iterations = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: %s [--scenario ladder|grid|grid-transfer|all] [--seeds N] [--part beta|stage|baselines|all] "
                   "[--episode-iterations D]\n",
                   argv[0]);
      return 2;
    }
  }
  if (seeds < 1 || g_episode_iterations < 1) {
    std::fprintf(stderr, "--seeds and --episode-iterations must be >= 1\n");
    return 2;
  }
  std::vector<Scenario> scenarios;
  if (which == "ladder" || which == "all") scenarios.push_back(ladder());
  if (which == "grid" || which == "all") scenarios.push_back(grid(0.0));
  if (which == "grid-transfer" || which == "all") scenarios.push_back(grid(0.2));
  const CurriculumConfig defaults;  // the README's defaults: every sweep varies one group around them
  for (const Scenario& sc : scenarios) {
    std::printf("\n### %s (%d tasks, %d iterations, 100 episodes per iteration lasting %d iterations, %d seeds)\n\n",
                sc.name.c_str(), sc.space.num_tasks(), sc.iterations, g_episode_iterations, seeds);
    header(sc);
    if (part == "beta" || part == "all") {
      for (double beta : {0.1, 0.3, 1.0, 3.0})
        for (double floor : {0.0, 0.05, 0.1, 0.2, 0.4}) {
          CurriculumConfig c = defaults;
          c.beta = beta;
          c.floor = floor;
          print(describe(c), run(sc, c, seeds));
        }
    }
    if (part == "stage" || part == "all") {
      for (int L : {1, 3, 5, 10, 25})
        for (int e = 0; e < 5; ++e)
          for (UnsampledPolicy u : {UnsampledPolicy::Carry, UnsampledPolicy::Hold}) {
            CurriculumConfig c = defaults;
            c.stage_length = L;
            c.estimator.unsampled = u;
            if (e == 0) c.estimator.kind = EstimatorKind::Mean;
            if (e == 1) c.estimator.kind = EstimatorKind::Ema, c.estimator.ema_alpha = 0.5;
            if (e == 2) c.estimator.kind = EstimatorKind::Window, c.estimator.window = 8;
            if (e == 3) c.estimator.kind = EstimatorKind::Window, c.estimator.window = 16;
            if (e == 4) c.estimator.kind = EstimatorKind::Window, c.estimator.window = 32;
            print(describe(c), run(sc, c, seeds));
          }
    }
    if (part == "baselines" || part == "all") {
      for (const char* s : {"lp", "alp", "plr", "lrpc", "uniform", "sc"}) {
        if (std::string(s) == "sc" && !sc.space.has_dim("vx")) continue;
        CurriculumConfig c = defaults;
        c.method = s;
        print(describe(c), run(sc, c, seeds));
      }
    }
  }
  return 0;
}
