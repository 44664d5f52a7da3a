// The training loop: resume at iteration k equals an uninterrupted run to k + m; the run folder's
// contents; find_run / find_checkpoint.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <tuple>

#include "rl/runner/run_folder.h"
#include "rl/runner/train_loop.h"
#include "tests/support/sections_edit.h"

namespace fs = std::filesystem;

namespace {

// the bytes of a file
std::string file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// the recipe's flat task (empirical normalization, [128, 128, 128], 24 steps, 4 minibatches, 5 epochs)
// on few envs, a pool of 2 threads
rl::TrainConfig recipe(const std::vector<std::string>& extra) {
  std::vector<std::string> o = {"num_envs=16", "num_threads=2"};
  o.insert(o.end(), extra.begin(), extra.end());
  return rl::load_train_config(rl::task_config_path("flat"), o);
}

// few envs, few steps, small networks
rl::TrainConfig tiny() {
  return rl::parse_train_config("", "tiny",
                                {"num_envs=4", "num_threads=1", "max_iterations=2", "save_interval=1",
                                 "env.episode_length_s=0.3", "ppo.num_steps_per_env=8", "ppo.num_mini_batches=2",
                                 "ppo.num_learning_epochs=2", "ppo.actor_hidden=[16,16]", "ppo.critic_hidden=[16,16]",
                                 "curriculum.method=lp", "curriculum.stage_length=1",
                                 "init_at_random_ep_len=false"});
}

TEST(TrainLoop, ResumeEqualsAnUninterruptedRun) {
  const std::string ckpt = testing::TempDir() + "/herd_resume_k.ckpt";
  rl::Trainer a(tiny());
  for (int i = 0; i < 2; ++i) a.iterate();
  a.save(ckpt);
  for (int i = 0; i < 3; ++i) a.iterate();

  rl::Trainer b(tiny());
  b.load(ckpt);
  EXPECT_EQ(b.iteration(), 2);
  for (int i = 0; i < 3; ++i) b.iterate();
  EXPECT_EQ(b.iteration(), 5);
  const auto& pa = a.ppo().policy().params();
  const auto& pb = b.ppo().policy().params();
  ASSERT_EQ(pa.size(), pb.size());
  for (Eigen::Index i = 0; i < pa.size(); ++i) ASSERT_EQ(pa[i], pb[i]) << "parameter " << i;
  EXPECT_EQ(a.ppo().learning_rate(), b.ppo().learning_rate());
  EXPECT_EQ(a.curriculum().save_state(), b.curriculum().save_state());
  EXPECT_EQ(a.env().save_state(), b.env().save_state());
  // a run that differs (another seed) does differ: the comparison can fail
  rl::TrainConfig other = tiny();
  other.seed = 2;
  rl::Trainer c(other);
  for (int i = 0; i < 5; ++i) c.iterate();
  EXPECT_NE(c.ppo().policy().params()[0], pa[0]);
}

// the recipe's settings: 3 iterations with 1 and 2 PPO threads (and a pool of 1) write the same
// checkpoint bytes and log the same losses and means
TEST(TrainLoop, PpoThreadCountDoesNotChangeTraining) {
  auto run = [](const std::vector<std::string>& extra, std::vector<rl::IterationStats>& stats) {
    const rl::TrainConfig cfg = recipe(extra);
    EXPECT_TRUE(cfg.ppo.empirical_normalization);
    rl::Trainer t(cfg);
    stats.clear();
    for (int i = 0; i < 3; ++i) stats.push_back(t.iterate());
    const std::string ckpt = testing::TempDir() + "/herd_threads.ckpt";
    t.save(ckpt);
    return file_bytes(ckpt);
  };
  std::vector<rl::IterationStats> s1, s2, s_pool1, s_chunks;
  const std::string one = run({"ppo.num_threads=1"}, s1);
  const std::string two = run({"ppo.num_threads=2"}, s2);
  const std::string pool1 = run({"num_threads=1", "ppo.num_threads=2"}, s_pool1);
  ASSERT_FALSE(one.empty());
  EXPECT_TRUE(one == two) << "checkpoints of 1 and 2 PPO threads differ";
  EXPECT_TRUE(one == pool1) << "checkpoints of pools of 2 and 1 threads differ";
  for (int i = 0; i < 3; ++i)
    for (const auto* s : {&s2, &s_pool1}) {
      EXPECT_EQ((*s)[i].ppo.value_loss, s1[i].ppo.value_loss) << i;
      EXPECT_EQ((*s)[i].ppo.surrogate_loss, s1[i].ppo.surrogate_loss) << i;
      EXPECT_EQ((*s)[i].ppo.kl, s1[i].ppo.kl) << i;
      EXPECT_EQ((*s)[i].ppo.learning_rate, s1[i].ppo.learning_rate) << i;
      EXPECT_EQ((*s)[i].ppo.grad_norm, s1[i].ppo.grad_norm) << i;
      EXPECT_EQ((*s)[i].mean_reward, s1[i].mean_reward) << i;
      EXPECT_EQ((*s)[i].episode_terms, s1[i].episode_terms) << i;
    }
  // the comparison can fail: another chunk count sums in another order
  const std::string chunks = run({"ppo.num_chunks=4", "ppo.num_threads=2"}, s_chunks);
  EXPECT_FALSE(chunks == one);
}

// the recipe's settings: a run resumed at iteration 2 writes, at 4, the checkpoint of the
// uninterrupted run, byte for byte
TEST(TrainLoop, RecipeResumeEqualsAnUninterruptedRun) {
  const std::string k = testing::TempDir() + "/herd_recipe_2.ckpt", a4 = testing::TempDir() + "/herd_recipe_a4.ckpt",
                    b4 = testing::TempDir() + "/herd_recipe_b4.ckpt";
  const rl::TrainConfig cfg = recipe({"ppo.num_threads=2"});
  rl::Trainer a(cfg);
  for (int i = 0; i < 2; ++i) a.iterate();
  a.save(k);
  for (int i = 0; i < 2; ++i) a.iterate();
  a.save(a4);
  rl::Trainer b(cfg);
  b.load(k);
  for (int i = 0; i < 2; ++i) b.iterate();
  b.save(b4);
  EXPECT_EQ(b.iteration(), 4);
  EXPECT_TRUE(file_bytes(a4) == file_bytes(b4)) << "the resumed run's checkpoint differs";
  EXPECT_FALSE(file_bytes(k) == file_bytes(a4));
}

// the recipe on each backend: 2 iterations train with finite losses, and the first iteration's losses
// agree (the products differ by rounding only); the config names the backend
TEST(TrainLoop, RecipeTrainsOnEachBackend) {
  std::vector<rl::IterationStats> eigen, dnnl;
  for (const char* b : {"eigen", "onednn"}) {
    const rl::TrainConfig cfg = recipe({"ppo.num_threads=2", std::string("ppo.backend=") + b});
    EXPECT_NE(rl::to_yaml(cfg).find(std::string("backend: ") + b), std::string::npos);
    rl::Trainer t(cfg);
    auto& out = std::string(b) == "eigen" ? eigen : dnnl;
    for (int i = 0; i < 2; ++i) out.push_back(t.iterate());
  }
  for (const auto* s : {&eigen, &dnnl})
    for (const rl::IterationStats& st : *s) {
      EXPECT_TRUE(std::isfinite(st.ppo.value_loss) && std::isfinite(st.ppo.surrogate_loss) && std::isfinite(st.ppo.kl));
      EXPECT_GT(st.ppo.value_loss, 0);
    }
  EXPECT_NEAR(dnnl[0].ppo.value_loss, eigen[0].ppo.value_loss, 1e-3 * eigen[0].ppo.value_loss);
  EXPECT_NEAR(dnnl[0].ppo.entropy, eigen[0].ppo.entropy, 1e-4 * std::abs(eigen[0].ppo.entropy));
}

// the cost terms' curriculum factor follows the PPO iteration counter, so a resumed run sets it too
TEST(TrainLoop, PenaltyScaleFollowsTheIterationAcrossAResume) {
  const std::string ckpt = testing::TempDir() + "/herd_resume_penalty.ckpt";
  rl::TrainConfig cfg = tiny();
  cfg.env.penalty_scale_start = 0.1;
  cfg.env.penalty_scale_rate = 0.9;
  rl::Trainer a(cfg);
  for (int i = 0; i < 3; ++i) {
    const rl::IterationStats st = a.iterate();
    EXPECT_DOUBLE_EQ(st.penalty_scale, std::pow(0.1, std::pow(0.9, i))) << "iteration " << i;
    EXPECT_DOUBLE_EQ(a.env().penalty_scale(), st.penalty_scale);
  }
  a.save(ckpt);
  const rl::IterationStats next_a = a.iterate();
  rl::Trainer b(cfg);
  b.load(ckpt);
  const rl::IterationStats next_b = b.iterate();
  EXPECT_DOUBLE_EQ(next_b.penalty_scale, std::pow(0.1, std::pow(0.9, 3)));
  EXPECT_EQ(next_a.penalty_scale, next_b.penalty_scale);
  EXPECT_EQ(a.env().save_state(), b.env().save_state());
  // off by default
  rl::Trainer c(tiny());
  EXPECT_EQ(c.iterate().penalty_scale, 1.0);
}

TEST(TrainLoop, RunFolderContents) {
  const std::string logs = testing::TempDir() + "/herd_logs_run_folder";
  fs::remove_all(logs);
  rl::TrainOptions opt;
  opt.cfg = tiny();
  opt.cfg.run_name = "tiny";
  opt.logs_root = logs;
  std::ostringstream console;
  opt.out = &console;
  const std::string dir = rl::train(opt);
  EXPECT_EQ(fs::path(dir).parent_path(), fs::path(logs) / "flat");
  EXPECT_NE(fs::path(dir).filename().string().find("_tiny"), std::string::npos);
  for (const char* f : {"config.yaml", "metrics.csv", "metrics.jsonl", "model_1.ckpt", "model_2.ckpt"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  EXPECT_FALSE(fs::exists(fs::path(dir) / "model_2.ckpt.tmp"));
  // the resolved config reads back to the run's config
  const rl::TrainConfig back = rl::load_run_config(dir);
  EXPECT_EQ(rl::to_yaml(back), rl::to_yaml(opt.cfg));
  // metrics: a header of rsl_rl tags and one row per iteration
  std::ifstream csv(fs::path(dir) / "metrics.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("iteration,Loss/value_function,Loss/surrogate,Loss/entropy,Loss/learning_rate,", 0), 0u) << header;
  EXPECT_NE(header.find("Perf/collection time"), std::string::npos);
  EXPECT_NE(header.find("Episode_Reward/track_lin_vel_xy_exp"), std::string::npos);
  int rows = 0;
  while (std::getline(csv, row)) ++rows;
  EXPECT_EQ(rows, 2);
  std::ifstream jl(fs::path(dir) / "metrics.jsonl");
  int lines = 0;
  for (std::string l; std::getline(jl, l);) {
    ++lines;
    EXPECT_NE(l.find("\"Train/mean_reward\""), std::string::npos) << l;
  }
  EXPECT_EQ(lines, 2);
  // the console block and the progress bar
  const std::string out = console.str();
  EXPECT_NE(out.find("Learning iteration 2/2"), std::string::npos) << out;
  EXPECT_NE(out.find("steps/s (collection:"), std::string::npos);
  EXPECT_NE(out.find("ETA"), std::string::npos);
  // find_run / find_checkpoint pick the newest
  EXPECT_EQ(rl::find_run(logs, "flat", ""), dir);
  EXPECT_EQ(rl::find_checkpoint(dir, -1), (fs::path(dir) / "model_2.ckpt").string());
  EXPECT_THROW(rl::find_checkpoint(dir, 7), std::invalid_argument);
  EXPECT_THROW(rl::find_run(logs, "nope", ""), std::invalid_argument);
  // resume: a new folder whose iterations continue at 3
  opt.resume = true;
  opt.checkpoint = 1;
  opt.cfg.max_iterations = 1;
  const std::string dir2 = rl::train(opt);
  EXPECT_NE(dir2, dir);
  EXPECT_TRUE(fs::exists(fs::path(dir2) / "model_2.ckpt"));
}

// PLR gets each finished episode's mean |GAE|: after a stage with episodes the |GAE| statistics have
// estimates for exactly the tasks that finished episodes, positive and finite, and the distribution
// follows them (softmax of S / beta with the floor)
TEST(TrainLoop, PlrReceivesAbsGaeScores) {
  rl::TrainConfig cfg = tiny();
  cfg.curriculum.method = "plr";
  cfg.curriculum.floor = 0.0;
  cfg.curriculum.plr.prioritization = "softmax";  // the paper's form, checked below
  rl::Trainer tr(cfg);
  // 0.3 s episodes are 15 steps: every env finishes one within 2 iterations of 8 steps
  for (int i = 0; i < 2; ++i) tr.iterate();
  const curriculum::Curriculum& cur = tr.curriculum();
  const curriculum::TaskStats& g = cur.gae_scores();
  const curriculum::TaskStats& r = cur.rewards();
  int seen = 0;
  for (int t = 0; t < cur.space().num_tasks(); ++t) {
    EXPECT_EQ(g.has_estimate(t), r.has_estimate(t)) << t;
    EXPECT_EQ(g.total_count(t), r.total_count(t)) << t;
    if (!g.has_estimate(t)) continue;
    ++seen;
    EXPECT_TRUE(std::isfinite(g.estimate(t)));
    EXPECT_GT(g.estimate(t), 0.0) << t;
  }
  EXPECT_GT(seen, 0);
  // the distribution is the softmax of the scores (beta 1, no floor), so it is not uniform
  const std::vector<double> s = cur.scores();
  double z = 0.0, mx = *std::max_element(s.begin(), s.end());
  for (double x : s) z += std::exp(x - mx);
  for (int t = 0; t < cur.space().num_tasks(); ++t) EXPECT_NEAR(cur.distribution()[t], std::exp(s[t] - mx) / z, 1e-12) << t;
}

// the curricula read the full-weight reward: the cost curriculum's factor alone moves no estimate,
// while PPO's reward (the same episodes at another factor) does
TEST(TrainLoop, CurriculumSignalDoesNotMoveWithThePenaltyScale) {
  // k_i = start^(rate^i): 0.05, 0.22, 0.47, 0.69 against 1 throughout
  auto run = [](double start, double rate) {
    rl::TrainConfig cfg = tiny();
    cfg.env.penalty_scale_start = start;
    cfg.env.penalty_scale_rate = rate;
    cfg.ppo.schedule = rl::LrSchedule::Fixed;
    rl::Trainer tr(cfg);
    tr.ppo().set_learning_rate(0.0);  // the same policy, so the same episodes at either factor
    double ppo_reward = 0.0;
    for (int i = 0; i < 4; ++i) ppo_reward += tr.iterate().mean_reward;  // over PPO's episode rewards
    const curriculum::TaskStats& r = tr.curriculum().rewards();
    std::vector<double> est, prog;
    for (int t = 0; t < r.num_tasks(); ++t) est.push_back(r.estimate(t)), prog.push_back(r.progress(t));
    return std::tuple{est, prog, tr.curriculum().distribution(), ppo_reward};
  };
  const auto [a, pa, da, ra] = run(0.05, 0.5);
  const auto [b, pb, db, rb] = run(1.0, 1.0);
  EXPECT_NE(ra, rb);  // PPO's reward does move with the factor
  ASSERT_EQ(a.size(), b.size());
  int seen = 0;
  for (size_t t = 0; t < a.size(); ++t) {
    EXPECT_EQ(a[t], b[t]) << "task " << t;
    seen += a[t] != 0.0;
  }
  EXPECT_GT(seen, 0);
  EXPECT_EQ(pa, pb);  // learning progress R_j - R_{j-1}: bit for bit
  EXPECT_EQ(da, db);  // and so LP-ACRL's distribution
}

// partial first episodes (init_at_random_ep_len) reach neither the curriculum nor the stage log
TEST(TrainLoop, PartialFirstEpisodesAreNotFedToTheCurriculum) {
  rl::TrainConfig cfg = tiny();
  cfg.init_at_random_ep_len = true;
  cfg.num_envs = 64;
  cfg.env.episode_length_s = 2.0;  // 100 steps: no env finishes a full episode in 2 x 8 steps
  cfg.env.base_contact_threshold = 1e9;  // no falls
  rl::Trainer tr(cfg);
  int64_t episodes = 0;
  for (int i = 0; i < 2; ++i) episodes += tr.iterate().episodes;
  EXPECT_GT(episodes, 0);  // the partial first episodes did end
  long fed = 0;
  for (int t = 0; t < tr.curriculum().space().num_tasks(); ++t) fed += tr.curriculum().rewards().total_count(t);
  EXPECT_EQ(fed, 0);
  // with 15-step episodes every env starts a full one within 15 steps and ends it within 30
  rl::TrainConfig short_cfg = cfg;
  short_cfg.env.episode_length_s = 0.3;
  rl::Trainer s(short_cfg);
  for (int i = 0; i < 4; ++i) s.iterate();
  long fed_short = 0;
  for (int t = 0; t < s.curriculum().space().num_tasks(); ++t) fed_short += s.curriculum().rewards().total_count(t);
  EXPECT_GT(fed_short, 0);  // the full episodes after the partial ones are fed
}

// init_at_random_ep_len: the trainer starts every env's episode counter uniform in [0, 100), so the
// first time-outs come in the first iterations; the mean episode length it logs is of the steps the
// episodes lived (rsl_rl's), at most the 8 steps of the iteration. Without it every counter is 0
// and no episode ends in 8 steps
TEST(TrainLoop, InitAtRandomEpisodeLengthSpreadsTheFirstEpisodes) {
  for (const bool randomize : {true, false}) {
    SCOPED_TRACE(randomize);
    rl::TrainConfig cfg = tiny();
    cfg.init_at_random_ep_len = randomize;
    cfg.num_envs = 64;
    cfg.env.episode_length_s = 2.0;        // 100 steps
    cfg.env.base_contact_threshold = 1e9;  // no falls
    rl::Trainer tr(cfg);
    std::vector<int> start;
    for (int e = 0; e < cfg.num_envs; ++e) start.push_back(tr.env().episode_length(e));
    const rl::IterationStats st = tr.iterate();
    std::sort(start.begin(), start.end());
    if (!randomize) {
      EXPECT_EQ(start.back(), 0);
      EXPECT_EQ(st.episodes, 0);
      continue;
    }
    EXPECT_GE(start.front(), 0);
    EXPECT_LT(start.back(), 100);
    EXPECT_LT(start.front(), 15);
    EXPECT_GT(start.back(), 85);
    // the envs whose counter started at 92 or more timed out within the iteration's 8 steps
    const long due = std::count_if(start.begin(), start.end(), [](int k) { return k >= 92; });
    EXPECT_GE(std::unique(start.begin(), start.end()) - start.begin(), 30);
    EXPECT_EQ(st.episodes, due);
    ASSERT_GT(due, 0);
    EXPECT_GE(st.mean_episode_length, 1.0);
    EXPECT_LE(st.mean_episode_length, 8.0);
  }
}

// a PLR run resumed from a checkpoint equals the uninterrupted one, open episodes' |GAE| sums and
// the stage log included
TEST(TrainLoop, PlrResumeEqualsAnUninterruptedRun) {
  rl::TrainConfig cfg = tiny();
  cfg.curriculum.method = "plr";
  const std::string ckpt = testing::TempDir() + "/herd_resume_plr.ckpt";
  rl::Trainer a(cfg);
  a.iterate();  // mid-episode: the |GAE| sums and trackers are open
  a.save(ckpt);
  for (int i = 0; i < 3; ++i) a.iterate();
  rl::Trainer b(cfg);
  b.load(ckpt);
  for (int i = 0; i < 3; ++i) b.iterate();
  EXPECT_EQ(a.curriculum().save_state(), b.curriculum().save_state());
  EXPECT_EQ(a.stage_log().save_state(), b.stage_log().save_state());
  // the comparison can fail: another seed's curriculum differs
  rl::TrainConfig other = cfg;
  other.seed = 5;
  rl::Trainer d(other);
  for (int i = 0; i < 4; ++i) d.iterate();
  EXPECT_NE(d.curriculum().save_state(), a.curriculum().save_state());
}

// the run folder's per-stage logs: a header and one row per task and stage
TEST(TrainLoop, StageLogFiles) {
  const std::string logs = testing::TempDir() + "/herd_logs_stage_files";
  fs::remove_all(logs);
  rl::TrainOptions opt;
  opt.cfg = tiny();
  opt.cfg.max_iterations = 3;
  opt.logs_root = logs;
  opt.run_dir = logs + "/exact_folder";
  const std::string dir = rl::train(opt);
  EXPECT_EQ(dir, opt.run_dir);
  std::ifstream f(fs::path(dir) / "curriculum.csv");
  std::string l;
  int rows = 0;
  std::getline(f, l);
  EXPECT_EQ(l.rfind("iteration,stage,task,probability,", 0), 0u) << l;
  while (std::getline(f, l)) ++rows;
  EXPECT_EQ(rows, 3 * 8);  // stage_length 1, 8 tasks
  std::ifstream st(fs::path(dir) / "stages.csv");
  rows = 0;
  std::getline(st, l);
  EXPECT_EQ(l, "iteration,stage,episodes,tasks_seen,success_rate,success_rate_seen,mean_reward");
  while (std::getline(st, l)) ++rows;
  EXPECT_EQ(rows, 3);
  // a non-empty run folder is refused
  EXPECT_THROW(rl::train(opt), std::invalid_argument);
}

}  // namespace

// a blown-up env is reset alone, its step bootstrapped as a time-out and masked out of PPO's batch
// (advantage 0, value target its own value), counted; training goes on under the share limit
TEST(TrainLoop, ABlowUpIsMaskedAndCounted) {
  rl::TrainConfig cfg = tiny();
  cfg.max_blown_up_share = 0.5;
  rl::Trainer tr(cfg);
  tr.env().set_base_velocity(1, {1e5, 0.0, 0.0});
  const rl::IterationStats s = tr.iterate();
  EXPECT_EQ(s.blown_up, 1);
  EXPECT_EQ(s.first_blow_up.rfind("env 1 at step 0: v[", 0), 0u) << s.first_blow_up;
  const rl::RolloutStorage<float>& rs = tr.ppo().storage();  // its data stays after the update
  EXPECT_EQ(rs.time_outs[1], 1.0f);
  EXPECT_EQ(rs.advantages[1], 0.0f);
  EXPECT_EQ(rs.returns[1], rs.values[1]);
  for (int e : {0, 2, 3}) EXPECT_NE(rs.advantages[e], 0.0f) << e;
  EXPECT_TRUE(std::isfinite(s.ppo.value_loss));
  EXPECT_EQ(tr.ppo().non_finite(), "");
  EXPECT_EQ(tr.iterate().blown_up, 0);
}

namespace {

// the message of what f throws ("" when it returns)
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// more than max_blown_up_share (1%) of the envs blowing up in one iteration stops training, naming
// the iteration, the share and the first env with its cause
TEST(TrainLoop, TooManyBlowUpsStopTraining) {
  rl::Trainer tr(tiny());
  tr.iterate();
  tr.env().set_base_velocity(2, {3e38, 0.0, 0.0});
  const std::string m = message_of([&] { tr.iterate(); });
  EXPECT_NE(m.find("iteration 2: 1 of 4 envs (25%) blew up, more than max_blown_up_share = 1%"), std::string::npos) << m;
  EXPECT_NE(m.find("the first: env 2 at step 0: "), std::string::npos) << m;
}

// a critic gone NaN stops training at the rollout's values, naming the first and the parameter
TEST(TrainLoop, ANonFiniteValueStopsTraining) {
  rl::Trainer tr(tiny());
  tr.iterate();
  auto& p = tr.ppo().policy();
  p.params()[p.critic_offset() + 3] = std::nanf("");
  const std::string m = message_of([&] { tr.iterate(); });
  EXPECT_NE(m.find("iteration 2: the value of env 0 at step 0 is nan (critic parameter 3 = nan)"), std::string::npos) << m;
}

// an update that diverges (a learning rate of 1e30) stops training naming the quantities; the save
// refuses and writes nothing
TEST(TrainLoop, ANonFiniteUpdateStopsTrainingAndIsNeverSaved) {
  rl::TrainConfig cfg = tiny();
  cfg.ppo.schedule = rl::LrSchedule::Fixed;  // the adaptive one would clamp the rate
  rl::Trainer tr(cfg);
  tr.iterate();
  tr.ppo().set_learning_rate(1e30);
  const std::string m = message_of([&] { tr.iterate(); });
  EXPECT_NE(m.find("iteration 2: the PPO update is not finite: "), std::string::npos) << m;
  EXPECT_NE(m.find("loss = "), std::string::npos) << m;
  EXPECT_NE(m.find(" parameter "), std::string::npos) << m;
  const std::string ckpt = testing::TempDir() + "/herd_non_finite.ckpt";
  fs::remove(ckpt);
  const std::string w = message_of([&] { tr.save(ckpt); });
  EXPECT_NE(w.find("not written"), std::string::npos) << w;
  EXPECT_NE(w.find("is not finite"), std::string::npos) << w;
  EXPECT_FALSE(fs::exists(ckpt));
  EXPECT_FALSE(fs::exists(ckpt + ".tmp"));
}

// the case 2: a checkpoint with valid checksums but a NaN actor weight, or a NaN in the
// trainer's own state, is refused naming the file and the section
TEST(TrainLoop, ACheckpointWithANonFiniteNumberIsRefused) {
  const std::string ckpt = testing::TempDir() + "/herd_nan.ckpt";
  rl::Trainer a(tiny());
  for (int i = 0; i < 2; ++i) a.iterate();
  a.save(ckpt);
  std::ifstream in(ckpt, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string actor = test_support::poke(good, "actor", 4 * 7, std::nanf(""));
  // the user section is the trainer's blob; its "episodes" hold a count, then the rewards
  const std::string episodes = test_support::edit_section(
      good, "user", [](std::string& p) { p = test_support::poke(p, "episodes", 8, std::nan("")); });
  for (const auto& [bytes, why] : {std::pair{actor, "section 'actor': value 7 = nan is not finite"},
                                   {episodes, "section 'episodes': episode reward 0 = nan is not finite"}}) {
    std::ofstream(ckpt, std::ios::binary | std::ios::trunc) << bytes;
    rl::Trainer b(tiny());
    const std::string m = message_of([&] { b.load(ckpt); });
    EXPECT_NE(m.find(ckpt), std::string::npos) << m;
    EXPECT_NE(m.find(why), std::string::npos) << m;
  }
}
