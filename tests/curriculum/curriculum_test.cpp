#include "curriculum/curriculum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "tests/support/sections_edit.h"

using namespace curriculum;

namespace {
CurriculumConfig config(const std::string& strategy, int stage_length = 2) {
  CurriculumConfig c;
  c.method = strategy;
  c.beta = 0.5;
  c.floor = 0.1;
  c.stage_length = stage_length;
  c.estimator.kind = EstimatorKind::Window;
  c.estimator.window = 4;
  c.seed = 1234;
  return c;
}

std::string load_error(Curriculum& c, const std::vector<std::uint8_t>& blob) {
  try {
    c.load_state(blob);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string as_string(const std::vector<std::uint8_t>& b) { return std::string(b.begin(), b.end()); }
std::vector<std::uint8_t> as_bytes(const std::string& s) { return std::vector<std::uint8_t>(s.begin(), s.end()); }

// feed a few stages of rewards where task t improves by t per stage
void feed(Curriculum& c, int iterations) {
  for (int k = 0; k < iterations; ++k) {
    for (int e = 0; e < 20; ++e) {
      const int t = c.sample_task();
      c.add_episode(t, 1.0 + t * static_cast<double>(c.stage()) + 0.01 * e, 0.1 * t);
    }
    c.end_iteration();
  }
}
}  // namespace

// the stage closes every stage_length iterations and only then does the distribution change
TEST(Curriculum, StageCounterAndDistributionUpdates) {
  Curriculum c(TaskSpace(experiment_a_config()), config("lp", 3));
  const std::vector<double> c0 = c.distribution();
  for (double p : c0) EXPECT_DOUBLE_EQ(p, 1.0 / 8.0);
  for (int k = 1; k <= 9; ++k) {
    for (int t = 0; t < 8; ++t) c.add_episode(t, t * c.stage() * 1.0);
    const bool closed = c.end_iteration();
    EXPECT_EQ(closed, k % 3 == 0) << "iteration " << k;
    EXPECT_EQ(c.iteration(), k);
    EXPECT_EQ(c.stage(), k / 3);
  }
  // after stage 2 the LP of task t is t: the distribution increases with t
  for (int t = 1; t < 8; ++t) EXPECT_GT(c.distribution()[t], c.distribution()[t - 1]);
  double sum = 0.0;
  for (double p : c.distribution()) {
    sum += p;
    EXPECT_GE(p, 0.1 / 8.0 - 1e-15);
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

// sampled frequencies converge to the distribution: Pearson's chi-square below a loose bound
TEST(Curriculum, SamplingFrequenciesMatchDistribution) {
  Curriculum c(TaskSpace(experiment_a_config()), config("lp", 1));
  for (int t = 0; t < 8; ++t) c.add_episode(t, 0.0);
  c.end_iteration();
  for (int t = 0; t < 8; ++t) c.add_episode(t, 0.3 * t);
  c.end_iteration();
  const std::vector<double>& p = c.distribution();
  ASSERT_GT(p[7] / p[0], 5.0);  // far from uniform, so the test can tell
  const int n = 200000;
  std::vector<long> count(8, 0);
  for (int i = 0; i < n; ++i) count[c.sample_task()] += 1;
  double chi2 = 0.0;
  for (int t = 0; t < 8; ++t) chi2 += std::pow(count[t] - n * p[t], 2) / (n * p[t]);
  // 7 degrees of freedom: P(chi2 > 24.3) = 0.001
  EXPECT_LT(chi2, 24.3);
}

// a zero-mass task is never drawn (SC at k = 0 covers cells 0..2 of experiment A only)
TEST(Curriculum, ZeroMassTasksNeverSampled) {
  Curriculum c(TaskSpace(experiment_a_config()), config("sc"));
  for (int i = 0; i < 20000; ++i) EXPECT_LE(c.sample_task(), 2);
}

// the same seed gives the same tasks; an explicit RNG leaves the curriculum's own untouched
TEST(Curriculum, SamplingIsReproducible) {
  Curriculum a(TaskSpace(experiment_c_config()), config("uniform"));
  Curriculum b(TaskSpace(experiment_c_config()), config("uniform"));
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(a.sample_task(), b.sample_task());
  Pcg32 mine(5u);
  Pcg32 copy = mine;
  const Pcg32 before = a.rng();
  EXPECT_EQ(a.sample_task(mine), a.sample_task(copy));
  EXPECT_TRUE(a.rng() == before);
}

// SC clips its dimension's interval to the current range; other strategies give the cell
TEST(Curriculum, CommandIntervals) {
  Curriculum sc(TaskSpace(experiment_a_config()), config("sc"));
  const double vmax = sc_max(ScConfig{}, 0);
  EXPECT_DOUBLE_EQ(sc.command_interval(2, 0).a, 1.0);
  EXPECT_DOUBLE_EQ(sc.command_interval(2, 0).b, vmax);
  EXPECT_DOUBLE_EQ(sc.command_interval(1, 0).b, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const int t = sc.sample_task();
    EXPECT_LT(std::abs(sc.draw_command(t, 0)), vmax);
  }
  Curriculum lp(TaskSpace(experiment_a_config()), config("lp"));
  EXPECT_DOUBLE_EQ(lp.command_interval(7, 0).a, 3.5);
  EXPECT_DOUBLE_EQ(lp.command_interval(7, 0).b, 4.0);
  // SC's distribution follows the iteration: at k = 1000 cells 0..4
  for (int k = 0; k < 1000; ++k) sc.end_iteration();
  EXPECT_NEAR(sc.distribution()[4], 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(sc.command_interval(4, 0).b, 2.5);
}

// PLR needs the |GAE| score; bad episodes are refused
TEST(Curriculum, EpisodeValidation) {
  Curriculum plr(TaskSpace(experiment_a_config()), config("plr"));
  EXPECT_THROW(plr.add_episode(0, 1.0), std::invalid_argument);
  EXPECT_THROW(plr.add_episode(0, 1.0, NAN), std::invalid_argument);
  EXPECT_THROW(plr.add_episode(0, 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(plr.add_episode(8, 1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(plr.add_episode(0, NAN, 0.5), std::invalid_argument);
  plr.add_episode(0, 1.0, 0.5);
  EXPECT_EQ(plr.rewards().open_count(0), 1);
  EXPECT_EQ(plr.gae_scores().open_count(0), 1);
}

// config errors name the key and value
TEST(Curriculum, ConfigValidation) {
  auto message = [](CurriculumConfig c) {
    try {
      Curriculum cur(TaskSpace(experiment_a_config()), c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CurriculumConfig c = config("lp");
  c.stage_length = 0;
  EXPECT_NE(message(c).find("stage_length = 0"), std::string::npos);
  c = config("bogus");
  EXPECT_NE(message(c).find("'bogus'"), std::string::npos);
  c = config("lp");
  c.estimator.window = -3;
  EXPECT_NE(message(c).find("curriculum.estimator.window = -3"), std::string::npos);
  c = config("lp");
  c.beta = -1;
  EXPECT_NE(message(c).find("beta = -1"), std::string::npos);
}

// save -> load -> the restored curriculum continues exactly like the original
TEST(Curriculum, StateRoundTrip) {
  for (const char* s : {"lp", "plr", "sc", "lrpc"}) {
    Curriculum a(TaskSpace(experiment_c_config()), config(s, 3));
    feed(a, 7);  // mid-stage: open-stage sums must survive too
    const std::vector<std::uint8_t> blob = a.save_state();
    Curriculum b(TaskSpace(experiment_c_config()), config(s, 3));
    b.load_state(blob);
    EXPECT_EQ(b.iteration(), 7);
    EXPECT_EQ(b.stage(), 2);
    EXPECT_EQ(b.distribution(), a.distribution()) << s;
    EXPECT_EQ(b.save_state(), blob) << s;
    feed(a, 5);
    feed(b, 5);
    EXPECT_EQ(b.distribution(), a.distribution()) << s;
    EXPECT_EQ(b.save_state(), a.save_state()) << s;
    for (int i = 0; i < 100; ++i) EXPECT_EQ(a.sample_task(), b.sample_task());
  }
}

// corrupt, truncated, foreign or mismatched blobs: clear errors, and the curriculum is unchanged
TEST(Curriculum, CorruptStateErrors) {
  Curriculum a(TaskSpace(experiment_a_config()), config("lp"));
  feed(a, 5);
  const std::vector<std::uint8_t> good = a.save_state();
  Curriculum b(TaskSpace(experiment_a_config()), config("lp"));
  const std::vector<std::uint8_t> fresh = b.save_state();

  std::vector<std::uint8_t> blob = good;
  blob.resize(blob.size() / 2);
  EXPECT_NE(load_error(b, blob).find("truncated in section '"), std::string::npos);
  blob = {good.begin(), good.begin() + 12};
  EXPECT_NE(load_error(b, blob).find("truncated in section 'header'"), std::string::npos);
  EXPECT_NE(load_error(b, {}).find("truncated in section 'header'"), std::string::npos);
  blob = good;
  blob[0] = 'X';
  EXPECT_NE(load_error(b, blob).find("magic"), std::string::npos);
  blob = good;
  blob[blob.size() - 6] ^= 0x10;  // inside the last section's payload
  EXPECT_NE(load_error(b, blob).find("section 'gae_scores': checksum mismatch"), std::string::npos);
  blob = as_bytes(test_support::set_version(as_string(good), 9));
  EXPECT_NE(load_error(b, blob).find("version 9 is not supported"), std::string::npos);
  blob = as_bytes("HERDCUR1" + std::string(40, '\0'));  // the layout before the sections
  EXPECT_NE(load_error(b, blob).find("version 1 is not supported (this build reads version 2)"), std::string::npos);
  // a truncated field behind a valid checksum names the section
  blob = as_bytes(test_support::edit_section(as_string(good), "config", [](std::string& p) { p.resize(10); }));
  const std::string e = load_error(b, blob);
  EXPECT_NE(e.find("curriculum state: section 'config': truncated"), std::string::npos) << e;
  // another distribution, resealed: its values are checked too
  blob = as_bytes(test_support::poke(as_string(good), "distribution", 8, -0.5));
  EXPECT_NE(load_error(b, blob).find("section 'distribution': entry 0 = -0.5"), std::string::npos) << load_error(b, blob);
  // a valid blob of another config
  Curriculum alp(TaskSpace(experiment_a_config()), config("alp"));
  EXPECT_NE(load_error(alp, good).find("strategy 'lp'"), std::string::npos);
  Curriculum other(TaskSpace(experiment_c_config()), config("lp"));
  EXPECT_NE(load_error(other, good).find("saved for 8 tasks"), std::string::npos);
  TaskSpaceConfig shifted = experiment_a_config();
  shifted.dims[0].hi = 3.0;
  Curriculum moved(TaskSpace(shifted), config("lp"));
  EXPECT_NE(load_error(moved, good).find("another task space"), std::string::npos);
  CurriculumConfig w = config("lp");
  w.estimator.window = 5;
  Curriculum win(TaskSpace(experiment_a_config()), w);
  EXPECT_NE(load_error(win, good).find("window 4"), std::string::npos);
  // none of the failures changed b
  EXPECT_EQ(b.save_state(), fresh);
  b.load_state(good);
  EXPECT_EQ(b.save_state(), good);
}
