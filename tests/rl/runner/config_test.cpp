// The training config: named tasks, overrides, unknown keys and bad values named, round trip.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "rl/runner/config.h"
#include "terrain/generators.h"

namespace {

std::string error_of(const std::string& yaml, const std::vector<std::string>& ov = {}) {
  try {
    rl::parse_train_config(yaml, "my.yaml", ov);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Config, FlatTaskIsExperimentA) {
  const rl::TrainConfig c = rl::load_train_config(rl::task_config_path("flat"));
  EXPECT_EQ(c.experiment_name, "flat");
  EXPECT_EQ(c.num_envs, 4096);
  EXPECT_EQ(c.max_iterations, 300);
  EXPECT_FALSE(c.env.height_scan);
  EXPECT_EQ(c.ppo.actor_hidden, (std::vector<int>{128, 128, 128}));
  EXPECT_EQ(c.ppo.critic_hidden, (std::vector<int>{128, 128, 128}));
  EXPECT_EQ(c.curriculum.method, "uniform");
  const curriculum::TaskSpace space(rl::task_space_config(c.tasks));
  ASSERT_EQ(space.num_tasks(), 8);
  ASSERT_EQ(space.num_dims(), 1);
  EXPECT_EQ(space.dim(0).name, "vx");
  EXPECT_DOUBLE_EQ(space.interval(7, 0).a, 3.5);
  EXPECT_DOUBLE_EQ(space.interval(7, 0).b, 4.0);
}

TEST(Config, UnknownTaskListsTheTasks) {
  try {
    rl::task_config_path("no_such_task");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no_such_task"), std::string::npos) << m;
    EXPECT_NE(m.find("flat"), std::string::npos) << m;
  }
}

TEST(Config, DefaultsWhenKeysAreMissing) {
  const rl::TrainConfig c = rl::parse_train_config("num_envs: 8\n", "my.yaml");
  EXPECT_EQ(c.num_envs, 8);
  EXPECT_DOUBLE_EQ(c.env.rewards.feet_air_time, 2.0);
  EXPECT_EQ(c.ppo.num_steps_per_env, 24);
}

TEST(Config, UnknownKeyNamesTheKeyAndTheFile) {
  std::string m = error_of("env:\n  rewards:\n    not_a_term: 1.0\n");
  EXPECT_NE(m.find("env.rewards.not_a_term"), std::string::npos) << m;
  EXPECT_NE(m.find("my.yaml"), std::string::npos) << m;
  m = error_of("nmu_envs: 3\n");
  EXPECT_NE(m.find("'nmu_envs'"), std::string::npos) << m;
  // a real file: the error names its path
  const std::string path = testing::TempDir() + "/herd_config_unknown.yaml";
  std::ofstream(path) << "ppo:\n  gamma: 0.9\n  gama: 0.9\n";
  try {
    rl::load_train_config(path);
    FAIL();
  } catch (const std::invalid_argument& e) {
    m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("ppo.gama"), std::string::npos) << m;
  }
}

TEST(Config, BadValueNamesTheValueAndKey) {
  std::string m = error_of("num_envs: many\n");
  EXPECT_NE(m.find("'many'"), std::string::npos) << m;
  EXPECT_NE(m.find("num_envs"), std::string::npos) << m;
  m = error_of("ppo:\n  actor_hidden: [128, x]\n");
  EXPECT_NE(m.find("'x'"), std::string::npos) << m;
  EXPECT_NE(m.find("ppo.actor_hidden[1]"), std::string::npos) << m;
  m = error_of("env: 3\n");
  EXPECT_NE(m.find("must be a map"), std::string::npos) << m;
  m = error_of("ppo:\n  schedule: sometimes\n");
  EXPECT_NE(m.find("'sometimes'"), std::string::npos) << m;
  m = error_of("ppo:\n  backend: cublas\n");
  EXPECT_NE(m.find("'cublas'"), std::string::npos) << m;
  EXPECT_NE(m.find("ppo.backend"), std::string::npos) << m;
  m = error_of("seed: -3\n");
  EXPECT_NE(m.find("'-3'"), std::string::npos) << m;
  // range checks after reading
  m = error_of("num_envs: 0\n");
  EXPECT_NE(m.find("num_envs"), std::string::npos) << m;
  m = error_of("tasks:\n  terrain: [lava]\n");
  EXPECT_NE(m.find("lava"), std::string::npos) << m;
  EXPECT_NE(error_of("num_envs: [1\n").find("malformed YAML"), std::string::npos);
}

TEST(Config, DottedOverrides) {
  const rl::TrainConfig c = rl::parse_train_config(
      "num_envs: 8\n", "my.yaml",
      {"num_envs=16", "env.rewards.lin_vel_z_l2=2.5", "ppo.actor_hidden=[64, 32]", "env.noise.enabled=false"});
  EXPECT_EQ(c.num_envs, 16);
  EXPECT_DOUBLE_EQ(c.env.rewards.lin_vel_z, 2.5);
  EXPECT_EQ(c.ppo.actor_hidden, (std::vector<int>{64, 32}));
  EXPECT_FALSE(c.env.noise.enabled);
  // an unknown override key names the override, not the file
  std::string m = error_of("num_envs: 8\n", {"env.rewards.nope=1"});
  EXPECT_NE(m.find("override 'env.rewards.nope'"), std::string::npos) << m;
  m = error_of("", {"ppo.gamma=abc"});
  EXPECT_NE(m.find("'abc'"), std::string::npos) << m;
  EXPECT_NE(m.find("override 'ppo.gamma'"), std::string::npos) << m;
  EXPECT_NE(error_of("", {"no_equals_sign"}).find("key.path=value"), std::string::npos);
  EXPECT_NE(error_of("num_envs: 8\n", {"num_envs.x=1"}).find("not a section"), std::string::npos);
}

TEST(Config, YamlRoundTrip) {
  rl::TrainConfig c = rl::parse_train_config("", "my.yaml",
                                             {"env.rewards.undesired_contacts=0.1", "ppo.learning_rate=0.000123456789",
                                              "run_name=abc", "curriculum.method=lp"});
  const std::string y = rl::to_yaml(c);
  const rl::TrainConfig d = rl::parse_train_config(y, "resolved.yaml");
  EXPECT_EQ(rl::to_yaml(d), y);
  EXPECT_DOUBLE_EQ(d.ppo.learning_rate, 0.000123456789);
  EXPECT_EQ(d.run_name, "abc");
  EXPECT_EQ(d.curriculum.method, "lp");
}

// the experiment tasks of SPEC §5 and the curriculum method as a config value
TEST(Config, ExperimentTasksAreSpec5) {
  const rl::TrainConfig a = rl::load_train_config(rl::task_config_path("exp_a_flat"));
  EXPECT_EQ(a.experiment_name, "exp_a_flat");
  EXPECT_EQ(a.curriculum.method, "lp");
  EXPECT_EQ(curriculum::TaskSpace(rl::task_space_config(a.tasks)).num_tasks(), 8);
  const rl::TrainConfig b = rl::load_train_config(rl::task_config_path("exp_b_terrains"));
  const curriculum::TaskSpace sb(rl::task_space_config(b.tasks));
  ASSERT_EQ(sb.num_tasks(), 6);
  EXPECT_TRUE(b.env.height_scan);
  EXPECT_EQ(sb.task_name(0), "vx[0.0,1.0] vy[0.0,1.0] wz[0.0,1.0] stairs_down");
  EXPECT_EQ(rl::task_terrain(b.tasks, sb, 5).type, terrain::TerrainType::Flat);
  EXPECT_EQ(rl::task_terrain(b.tasks, sb, 1).level, 2);
  const rl::TrainConfig c = rl::load_train_config(rl::task_config_path("exp_c_scaled"));
  const curriculum::TaskSpace sc(rl::task_space_config(c.tasks));
  ASSERT_EQ(sc.num_tasks(), 600);
  EXPECT_EQ(c.ppo.actor_hidden, (std::vector<int>{512, 256, 128}));
  // id = (((vx * 1 + vy) * 6 + wz) * 5 + terrain) * 4 + level
  const int id = (((3 * 1 + 0) * 6 + 5) * 5 + 1) * 4 + 2;
  EXPECT_EQ(sc.task_name(id), "vx[1.5,2.0] vy[0.0,0.5] wz[2.5,3.0] stairs_up L2");
  const terrain::TerrainKey k = rl::task_terrain(c.tasks, sc, id);
  EXPECT_EQ(k.type, terrain::TerrainType::StairsUp);
  EXPECT_EQ(k.level, 2);
  EXPECT_EQ(rl::task_terrain_keys(c.tasks).size(), 20u);
}

TEST(Config, CurriculumMethodKey) {
  EXPECT_EQ(rl::parse_train_config("curriculum:\n  method: alp\n", "my.yaml").curriculum.method, "alp");
  EXPECT_EQ(rl::parse_train_config("", "my.yaml", {"curriculum.method=plr"}).curriculum.method, "plr");
  EXPECT_EQ(rl::parse_train_config("curriculum:\n  method: lp\n", "my.yaml", {"curriculum.method=sc"}).curriculum.method, "sc");
  std::string m = error_of("", {"curriculum.method=lp-acrl"});
  EXPECT_NE(m.find("curriculum.method"), std::string::npos) << m;
  EXPECT_NE(m.find("lp-acrl"), std::string::npos) << m;
  const std::string y = rl::to_yaml(rl::parse_train_config("curriculum:\n  method: alp\n", "my.yaml"));
  EXPECT_NE(y.find("method: \"alp\""), std::string::npos) << y;
  EXPECT_EQ(y.find("strategy"), std::string::npos) << y;
}

// the old name of curriculum.method is an error naming the file or override, the key and the new key
TEST(Config, OldStrategyKeyIsAnErrorNamingTheNewKey) {
  const std::string renamed = "key 'curriculum.strategy' was renamed to 'curriculum.method'";
  for (const char* yaml : {"curriculum:\n  strategy: lrpc\n", "curriculum:\n  method: lp\n  strategy: lp\n"}) {
    const std::string m = error_of(yaml);
    EXPECT_EQ(m, "my.yaml: " + renamed) << yaml;
  }
  EXPECT_EQ(error_of("curriculum:\n  method: lp\n", {"curriculum.strategy=sc"}), "override 'curriculum.strategy': " + renamed);
  // a file on disk: the error names its path
  const std::string path = testing::TempDir() + "/herd_config_old_key.yaml";
  std::ofstream(path) << "num_envs: 8\ncurriculum:\n  strategy: uniform\n";
  try {
    rl::load_train_config(path);
    FAIL() << "curriculum.strategy was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), path + ": " + renamed);
  }
  // elsewhere a key named strategy is just unknown
  EXPECT_EQ(error_of("ppo:\n  strategy: lp\n"), "my.yaml: unknown key 'ppo.strategy'");
}

TEST(Config, TerrainLevelsAreADimension) {
  const rl::TrainConfig c =
      rl::parse_train_config("tasks:\n  terrain: [rough, slope_up]\n  terrain_levels: [1, 3]\n", "my.yaml");
  const curriculum::TaskSpace s(rl::task_space_config(c.tasks));
  ASSERT_EQ(s.num_tasks(), 8 * 2 * 2);
  EXPECT_EQ(s.task_name(3), "vx[0.0,0.5] slope_up L3");
  EXPECT_EQ(rl::task_terrain(c.tasks, s, 3).level, 3);
  EXPECT_EQ(rl::task_terrain(c.tasks, s, 0).level, 1);
  std::string m = error_of("tasks:\n  terrain_levels: [0, 4]\n");
  EXPECT_NE(m.find("tasks.terrain_levels[1]"), std::string::npos) << m;
  m = error_of("tasks:\n  terrain_levels: [2, 2]\n");
  EXPECT_NE(m.find("twice"), std::string::npos) << m;
}

}  // namespace

namespace {

// a key given twice is an error naming it (YAML would keep the first silently)
TEST(Config, DuplicateKeysAreErrors) {
  std::string m = error_of("num_envs: 4\nnum_envs: 8\n");
  EXPECT_NE(m.find("my.yaml: key 'num_envs' appears twice"), std::string::npos) << m;
  m = error_of("env:\n  kp: 300\n  kd: 5\n  kp: 80\n");
  EXPECT_NE(m.find("key 'env.kp' appears twice"), std::string::npos) << m;
  EXPECT_EQ(error_of("env:\n  kp: 300\nppo:\n  gamma: 0.9\n"), "");
}

// stated limits, each named with its value before anything is allocated
TEST(Config, UpperBoundsNameTheKeyAndTheValue) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"num_threads: 100000\n", "config key 'num_threads' = 100000: must be <= 4 x this machine's"},
      {"ppo:\n  num_threads: 100000\n", "config key 'ppo.num_threads' = 100000: must be <= 4 x"},
      {"ppo:\n  actor_hidden: [100000000]\n", "config key 'ppo.actor_hidden[0]' = 100000000: must be <= 8192"},
      {"tasks:\n  vx:\n    cells: 1000000000\n", "config key 'tasks.vx.cells' = 1000000000: must be in 1..100000"},
      {"tasks:\n  vx:\n    cells: 1000\n  wz:\n    hi: 1\n    cells: 1001\n",
       "the task space may have at most 1000000 tasks"},
      {"env:\n  episode_length_s: 1e12\n", "env.episode_length_s = 1000000000000.000000: must be at most 1e8 policy steps"}};
  for (const auto& [yaml, what] : cases) {
    const std::string m = error_of(yaml);
    EXPECT_NE(m.find(what), std::string::npos) << yaml << ": " << m;
  }
}

// a directory or a device as the config file is refused before it is read
TEST(Config, TheConfigFileMustBeARegularFile) {
  for (const auto& [path, what] : {std::pair<std::string, std::string>{testing::TempDir(), ": is a directory"},
                                   {"/dev/zero", "config file /dev/zero: not a regular file"}}) {
    try {
      rl::load_train_config(path);
      ADD_FAILURE() << path;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}

}  // namespace
