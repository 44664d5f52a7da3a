#include "curriculum/bandit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace curriculum {

namespace {
// standard normal by Box-Muller (one of the pair; reproducible across platforms)
double normal(Pcg32& rng) {
  const double u1 = 1.0 - rng.uniform();  // (0, 1]
  const double u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}
}  // namespace

Bandit::Bandit(BanditConfig config) : config_(std::move(config)) {
  const int n = num_tasks();
  if (n < 1) throw std::invalid_argument("bandit: no tasks");
  if (!(config_.transfer >= 0.0 && config_.transfer <= 1.0))
    throw std::invalid_argument("bandit: transfer = " + std::to_string(config_.transfer) + ", needs [0, 1]");
  for (int t = 0; t < n; ++t) {
    const BanditTask& b = config_.tasks[t];
    if (!(b.width > 0.0) || !std::isfinite(b.onset) || !(b.r_max > b.r_min))
      throw std::invalid_argument("bandit task " + std::to_string(t) + " ('" + b.name + "'): needs width > 0, r_max > r_min");
    if (b.prerequisite >= n || b.prerequisite == t || b.prerequisite < -1)
      throw std::invalid_argument("bandit task " + std::to_string(t) + ": bad prerequisite " + std::to_string(b.prerequisite));
    for (int m : b.neighbours)
      if (m < 0 || m >= n || m == t)
        throw std::invalid_argument("bandit task " + std::to_string(t) + ": bad neighbour " + std::to_string(m));
  }
  units_.assign(static_cast<std::size_t>(n), 0.0);
  unlocked_.assign(static_cast<std::size_t>(n), 0);
  for (int t = 0; t < n; ++t) unlocked_[t] = config_.tasks[t].prerequisite < 0;
}

double Bandit::competence_at(int t, double n) const {
  const BanditTask& b = config_.tasks[t];
  if (!b.learnable || !unlocked_[t]) return 0.0;
  return 1.0 / (1.0 + std::exp(-(n - b.onset) / b.width));
}

double Bandit::competence(int t) const { return competence_at(t, units_[t]); }

double Bandit::reward(int t, Pcg32& rng) const {
  const BanditTask& b = config_.tasks[t];
  return b.r_min + (b.r_max - b.r_min) * competence(t) + config_.noise_sd * normal(rng);
}

double Bandit::mean_abs_gae(int t, Pcg32& rng) const {
  const BanditTask& b = config_.tasks[t];
  const double lagged = competence_at(t, std::max(0.0, units_[t] - config_.gae_lag));
  return (b.r_max - b.r_min) * std::abs(competence(t) - lagged) + std::abs(config_.noise_sd * normal(rng)) / 10.0;
}

void Bandit::train(const std::vector<double>& units) {
  const int n = num_tasks();
  if (static_cast<int>(units.size()) != n)
    throw std::invalid_argument("bandit: train() with " + std::to_string(units.size()) + " tasks, expected " + std::to_string(n));
  for (int t = 0; t < n; ++t) {
    double gained = units[t];
    for (int m : config_.tasks[t].neighbours) gained += config_.transfer * units[m];
    if (unlocked_[t]) units_[t] += gained;
    units_[t] = std::max(0.0, units_[t] - config_.forget);
  }
  for (int t = 0; t < n; ++t) {
    const int pre = config_.tasks[t].prerequisite;
    if (!unlocked_[t] && pre >= 0 && mastered(pre)) unlocked_[t] = 1;
  }
}

BanditRun run_bandit(Curriculum& cur, Bandit& bandit, const BanditRunConfig& rc) {
  const int n = bandit.num_tasks();
  if (cur.space().num_tasks() != n)
    throw std::invalid_argument("run_bandit: the curriculum has " + std::to_string(cur.space().num_tasks()) +
                                " tasks, the bandit " + std::to_string(n));
  if (rc.episodes_per_iteration < 1 || rc.episode_iterations < 1 || rc.iterations < 0)
    throw std::invalid_argument("run_bandit: needs episodes_per_iteration >= 1, episode_iterations >= 1");
  Pcg32 rng(rc.seed, 0x5eed);
  BanditRun run;
  run.master_iteration.assign(static_cast<std::size_t>(n), -1);
  run.episodes.assign(static_cast<std::size_t>(n), 0);
  const bool plr = cur.strategy() == StrategyKind::Plr;
  // envs with staggered episode ends: env i first finishes after 1 + i % D iterations
  const int D = rc.episode_iterations;
  const int envs = rc.episodes_per_iteration * D;
  std::vector<int> task(static_cast<std::size_t>(envs)), left(static_cast<std::size_t>(envs));
  for (int i = 0; i < envs; ++i) {
    task[i] = cur.sample_task();
    left[i] = 1 + i % D;
  }
  std::vector<double> units(static_cast<std::size_t>(n));
  double total = 0.0, unlearnable = 0.0;
  for (int k = 0; k < rc.iterations; ++k) {
    if (rc.record) run.history.push_back(cur.distribution());
    for (int t = 0; t < n; ++t)
      if (run.master_iteration[t] >= 0) run.min_mastered_prob = std::min(run.min_mastered_prob, cur.distribution()[t]);
    // the rollout: every env collects 1 / D units on its task; finished episodes report at the
    // competence before this iteration's update, then their envs reset onto a freshly drawn task
    std::fill(units.begin(), units.end(), 0.0);
    for (int i = 0; i < envs; ++i) {
      const int t = task[i];
      units[t] += 1.0 / D;
      total += 1.0 / D;
      if (!bandit.config().tasks[t].learnable) unlearnable += 1.0 / D;
      if (--left[i] > 0) continue;
      const double r = bandit.reward(t, rng);
      if (plr)
        cur.add_episode(t, r, bandit.mean_abs_gae(t, rng));
      else
        cur.add_episode(t, r);
      run.episodes[t] += 1;
      task[i] = cur.sample_task();
      left[i] = D;
    }
    bandit.train(units);
    cur.end_iteration();
    bool all = true;
    for (int t = 0; t < n; ++t) {
      if (bandit.mastered(t) && run.master_iteration[t] < 0) run.master_iteration[t] = k;
      if (bandit.config().tasks[t].learnable && run.master_iteration[t] < 0) all = false;
    }
    if (all && run.all_mastered_iteration < 0) run.all_mastered_iteration = k;
  }
  run.unlearnable_share = total > 0.0 ? unlearnable / total : 0.0;
  for (int t = 0; t < n; ++t) run.final_competence.push_back(bandit.competence(t));
  return run;
}

int iteration_to_master_fraction(const BanditRun& run, const BanditConfig& bandit, double fraction) {
  std::vector<int> its;
  int learnable = 0;
  for (std::size_t t = 0; t < bandit.tasks.size(); ++t) {
    if (!bandit.tasks[t].learnable) continue;
    ++learnable;
    if (run.master_iteration[t] >= 0) its.push_back(run.master_iteration[t]);
  }
  const auto need = static_cast<std::size_t>(std::ceil(fraction * learnable - 1e-9));
  if (need == 0) return 0;
  if (its.size() < need) return -1;
  std::sort(its.begin(), its.end());
  return its[need - 1];
}

BanditConfig ladder_scenario() {
  BanditConfig c;
  c.tasks = {
      {"easy", 1500.0, 300.0, true, -1},
      {"medium", 6000.0, 1000.0, true, -1},
      {"slow", 15000.0, 3000.0, true, -1},
      {"gated", 4000.0, 800.0, true, 1},  // learnable only once "medium" is mastered
      {"unlearnable", 0.0, 1.0, false, -1},
  };
  return c;
}

BanditConfig grid_scenario(const TaskSpace& s, double transfer) {
  const int vx = s.dim_index("vx"), wz = s.dim_index("wz"), terrain = s.dim_index("terrain"),
            level = s.dim_index("level");
  const int nvx = s.dim_size(vx), nwz = s.dim_size(wz), nl = s.dim_size(level);
  // per terrain type: how much its level adds to the difficulty (no ordering is implied by the index)
  const double terrain_weight[] = {1.2, 1.0, 0.6, 0.8, 0.4};
  const int nterrain = s.dim_size(terrain);
  BanditConfig c;
  c.transfer = transfer;
  std::vector<double> difficulty(static_cast<std::size_t>(s.num_tasks()));
  for (int t = 0; t < s.num_tasks(); ++t) {
    const double dv = static_cast<double>(s.coordinate(t, vx)) / std::max(1, nvx - 1);
    const double dw = static_cast<double>(s.coordinate(t, wz)) / std::max(1, nwz - 1);
    const double dl = static_cast<double>(s.coordinate(t, level)) / std::max(1, nl - 1);
    const double wt = terrain_weight[s.coordinate(t, terrain) % nterrain % 5];
    difficulty[t] = dv + 0.8 * dw + wt * dl;
  }
  std::vector<double> sorted = difficulty;
  std::sort(sorted.begin(), sorted.end());
  const double cut = sorted[static_cast<std::size_t>(0.8 * static_cast<double>(sorted.size()))];
  for (int t = 0; t < s.num_tasks(); ++t) {
    BanditTask b;
    b.name = s.task_name(t);
    b.onset = 20.0 + 40.0 * difficulty[t];
    b.width = b.onset / 5.0;
    b.learnable = difficulty[t] < cut;
    std::vector<int> cell = s.cell(t);
    if (cell[vx] >= 3) {
      cell[vx] -= 1;
      b.prerequisite = s.task_id(cell);
      cell[vx] += 1;
    }
    // neighbours: one step along vx, wz or level, same terrain
    for (int d : {vx, wz, level})
      for (int step : {-1, 1}) {
        std::vector<int> m = cell;
        m[d] += step;
        if (m[d] >= 0 && m[d] < s.dim_size(d)) b.neighbours.push_back(s.task_id(m));
      }
    c.tasks.push_back(b);
  }
  return c;
}

}  // namespace curriculum
