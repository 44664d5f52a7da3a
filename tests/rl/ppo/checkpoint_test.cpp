// Tests of rl/ppo/checkpoint: bitwise round trip, exact resume, corrupt / truncated / mismatched
// files named by section, and the atomic save that never loses the previous checkpoint.
#include "rl/ppo/checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "tests/support/sections_edit.h"

namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("herd_ckpt_test_" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

rl::PpoConfig config() {
  rl::PpoConfig c;
  c.actor_hidden = {16, 8};
  c.critic_hidden = {12};
  c.num_steps_per_env = 6;
  c.num_mini_batches = 2;
  c.empirical_normalization = true;
  c.num_threads = 1;
  return c;
}

constexpr int kEnvs = 8, kObs = 5, kCritic = 7, kAct = 3;

// one iteration on random data drawn from rng
void train(rl::Ppo<float>& ppo, rl::Rng& rng) {
  std::vector<float> obs(kObs * kEnvs), cobs(kCritic * kEnvs), rew(kEnvs);
  std::vector<uint8_t> done(kEnvs);
  for (int t = 0; t < ppo.config().num_steps_per_env; ++t) {
    for (float& x : obs) x = float(2 * rng.normal() + 1);
    for (float& x : cobs) x = float(rng.normal() - 1);
    ppo.act(obs.data(), cobs.data(), rng);
    for (int j = 0; j < kEnvs; ++j) {
      rew[size_t(j)] = float(rng.normal());
      done[size_t(j)] = rng.uniform() < 0.1;
    }
    ppo.process_env_step(rew.data(), done.data(), nullptr);
  }
  ppo.compute_returns(cobs.data());
  ppo.update(rng);
}

std::vector<float> params(const rl::Ppo<float>& p) {
  const auto& v = p.policy().params();
  return std::vector<float>(v.data(), v.data() + v.size());
}

std::string read(const std::string& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write(const std::string& f, const std::string& bytes) {
  std::ofstream out(f, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// the error message of load_checkpoint, "" if it loads
std::string load_error(const std::string& f, rl::Ppo<float>& ppo) {
  try {
    rl::load_checkpoint(f, ppo);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, RoundTripIsBitwiseAndResumeIsExact) {
  TempDir dir;
  const std::string f = dir.file("a.ckpt");
  rl::Ppo<float> a(config(), kEnvs, kObs, kCritic, kAct);
  rl::Rng rng(1);
  a.init(rng);
  train(a, rng);
  train(a, rng);
  rl::save_checkpoint(f, a, "curriculum+rng:" + rng.state());
  EXPECT_FALSE(fs::exists(f + ".tmp"));

  rl::Ppo<float> b(config(), kEnvs, kObs, kCritic, kAct);
  const std::string blob = rl::load_checkpoint(f, b);
  EXPECT_EQ(blob, "curriculum+rng:" + rng.state());
  EXPECT_EQ(params(a), params(b));
  EXPECT_EQ(a.optimizer().step_count(), b.optimizer().step_count());
  EXPECT_EQ(a.optimizer().m(), b.optimizer().m());
  EXPECT_EQ(a.optimizer().v(), b.optimizer().v());
  EXPECT_EQ(a.obs_normalizer()->count(), b.obs_normalizer()->count());
  EXPECT_EQ(a.obs_normalizer()->mean(), b.obs_normalizer()->mean());
  EXPECT_EQ(a.critic_obs_normalizer()->std(), b.critic_obs_normalizer()->std());
  EXPECT_EQ(a.learning_rate(), b.learning_rate());
  EXPECT_EQ(b.iteration(), 2);

  // resuming b with the RNG restored from the blob continues exactly as a does
  rl::Rng rb(0);
  rb.set_state(blob.substr(std::string("curriculum+rng:").size()));
  train(a, rng);
  train(b, rb);
  EXPECT_EQ(params(a), params(b));
  EXPECT_EQ(a.learning_rate(), b.learning_rate());
}

TEST(Checkpoint, EveryCorruptedSectionIsNamed) {
  TempDir dir;
  const std::string f = dir.file("c.ckpt");
  rl::Ppo<float> a(config(), kEnvs, kObs, kCritic, kAct);
  rl::Rng rng(2);
  a.init(rng);
  train(a, rng);
  rl::save_checkpoint(f, a, "user bytes");
  const std::string good = read(f);
  // walk the sections: flip one byte in the middle of each payload
  size_t pos = 20;
  int sections = 0;
  while (pos < good.size()) {
    uint32_t name_len;
    std::memcpy(&name_len, good.data() + pos, 4);
    const std::string name = good.substr(pos + 4, name_len);
    uint64_t size;
    std::memcpy(&size, good.data() + pos + 4 + name_len, 8);
    const size_t payload = pos + 4 + name_len + 8;
    std::string bad = good;
    bad[payload + size / 2] ^= 0x10;
    write(f, bad);
    rl::Ppo<float> b(config(), kEnvs, kObs, kCritic, kAct);
    const std::vector<float> before = params(b);
    const std::string err = load_error(f, b);
    EXPECT_NE(err.find("section '" + name + "'"), std::string::npos) << name << ": " << err;
    EXPECT_NE(err.find(f), std::string::npos) << err;
    EXPECT_EQ(params(b), before) << "a failed load must leave the PPO untouched";
    pos = payload + size + 4;
    ++sections;
  }
  EXPECT_EQ(sections, 8);
  // a flipped header byte
  std::string bad = good;
  bad[9] ^= 1;
  write(f, bad);
  rl::Ppo<float> b(config(), kEnvs, kObs, kCritic, kAct);
  EXPECT_NE(load_error(f, b).find("section 'header'"), std::string::npos);
}

// valid checksums around a NaN or an infinity: refused naming the section and the entry, the PPO untouched
TEST(Checkpoint, NonFiniteNumbersAreRefused) {
  TempDir dir;
  const std::string f = dir.file("n.ckpt");
  rl::Ppo<float> a(config(), kEnvs, kObs, kCritic, kAct);
  rl::Rng rng(3);
  a.init(rng);
  train(a, rng);
  rl::save_checkpoint(f, a);
  const std::string good = read(f);
  const float nan = std::nanf(""), inf = INFINITY;
  const size_t moments = size_t(a.optimizer().size());
  // (section, byte offset of a float in its payload, value, what the error names)
  const std::vector<std::tuple<std::string, size_t, float, std::string>> cases = {
      {"actor", 0, nan, "section 'actor': value 0 = nan is not finite"},
      {"critic", 4 * 3, inf, "section 'critic': value 3 = inf is not finite"},
      {"std", 4, nan, "section 'std': value 1 = nan is not finite"},
      {"optimizer", 16, nan, "section 'optimizer': first moment 0 = nan is not finite"},
      {"optimizer", 16 + 4 * moments + 8, -inf, "section 'optimizer': second moment 2 = -inf is not finite"},
      {"normalizer", 1 + 4 + 8 + 4, nan, "section 'normalizer': observation normalizer mean 1 = nan is not finite"}};
  for (const auto& [section, at, value, what] : cases) {
    write(f, test_support::poke(good, section, at, value));
    rl::Ppo<float> b(config(), kEnvs, kObs, kCritic, kAct);
    const std::vector<float> before = params(b);
    const std::string err = load_error(f, b);
    EXPECT_NE(err.find(what), std::string::npos) << what << ": " << err;
    EXPECT_EQ(params(b), before);
  }
  // and a non-finite state is never written: the file there stays
  write(f, good);
  a.policy().params()[a.policy().critic_offset() + 2] = nan;
  try {
    rl::save_checkpoint(f, a);
    ADD_FAILURE() << "a NaN parameter was saved";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not written: critic parameter 2 = nan is not finite"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(f), good);
}

TEST(Checkpoint, TruncatedFilesAreErrors) {
  TempDir dir;
  const std::string f = dir.file("t.ckpt");
  rl::Ppo<float> a(config(), kEnvs, kObs, kCritic, kAct);
  rl::Rng rng(3);
  a.init(rng);
  rl::save_checkpoint(f, a, "blob");
  const std::string good = read(f);
  for (size_t len : {size_t(0), size_t(10), size_t(25), good.size() / 3, good.size() / 2, good.size() - 1}) {
    write(f, good.substr(0, len));
    rl::Ppo<float> b(config(), kEnvs, kObs, kCritic, kAct);
    const std::string err = load_error(f, b);
    EXPECT_NE(err.find("truncated in section '"), std::string::npos) << len << ": " << err;
  }
  write(f, good + "x");
  rl::Ppo<float> b(config(), kEnvs, kObs, kCritic, kAct);
  EXPECT_NE(load_error(f, b).find("trailing"), std::string::npos);
  EXPECT_NE(load_error(dir.file("missing.ckpt"), b).find("missing.ckpt"), std::string::npos);
}

TEST(Checkpoint, MismatchedNetworksAreNamed) {
  TempDir dir;
  const std::string f = dir.file("m.ckpt");
  rl::Ppo<float> a(config(), kEnvs, kObs, kCritic, kAct);
  rl::Rng rng(4);
  a.init(rng);
  rl::save_checkpoint(f, a);
  rl::PpoConfig other = config();
  other.actor_hidden = {16, 9};
  rl::Ppo<float> b(other, kEnvs, kObs, kCritic, kAct);
  const std::string err = load_error(f, b);
  EXPECT_NE(err.find("section 'shape'"), std::string::npos) << err;
  EXPECT_NE(err.find("actor [16,8]"), std::string::npos) << err;
  rl::Ppo<float> c(config(), kEnvs, kObs + 1, kCritic, kAct);
  EXPECT_NE(load_error(f, c).find("section 'shape'"), std::string::npos);
  rl::PpoConfig plain = config();
  plain.empirical_normalization = false;
  rl::Ppo<float> d(plain, kEnvs, kObs, kCritic, kAct);
  EXPECT_NE(load_error(f, d).find("section 'shape'"), std::string::npos);
  // the env count is not part of a checkpoint: a policy can be resumed with another number of envs
  rl::Ppo<float> e(config(), 2 * kEnvs, kObs, kCritic, kAct);
  EXPECT_EQ(load_error(f, e), "");
}

// a shape whose numbers no run has (fuzz_checkpoint's find: the scalar size times 8 overflowed an int)
// is described as the file holds it
TEST(Checkpoint, AnImplausibleShapeIsNamedAsTheFileHoldsIt) {
  TempDir dir;
  const std::string f = dir.file("s.ckpt");
  rl::Ppo<float> a(config(), kEnvs, kObs, kCritic, kAct);
  rl::Rng rng(4);
  a.init(rng);
  rl::save_checkpoint(f, a);
  write(f, test_support::poke(read(f), "shape", 4, int32_t(1208025092)));
  const std::string err = load_error(f, a);
  EXPECT_NE(err.find("section 'shape': the file holds {float9664200736, obs 5,"), std::string::npos) << err;
}

// a negative normalizer count (fuzz_checkpoint's find: set_state threw std::invalid_argument after
// the parameters were already restored) is refused naming the section, the PPO untouched
TEST(Checkpoint, ANegativeNormalizerCountIsRefused) {
  TempDir dir;
  const std::string f = dir.file("c.ckpt");
  rl::Ppo<float> a(config(), kEnvs, kObs, kCritic, kAct);
  rl::Rng rng(5);
  a.init(rng);
  train(a, rng);
  rl::save_checkpoint(f, a);
  write(f, test_support::poke(read(f), "normalizer", 1 + 4, int64_t(-4755801206503243772)));
  rl::Ppo<float> b(config(), kEnvs, kObs, kCritic, kAct);
  const std::vector<float> before = params(b);
  const std::string err = load_error(f, b);
  EXPECT_NE(err.find("section 'normalizer': observation normalizer count -4755801206503243772 is negative"),
            std::string::npos) << err;
  EXPECT_EQ(params(b), before);
}

TEST(Checkpoint, FailedSaveKeepsThePreviousFile) {
  TempDir dir;
  const std::string f = dir.file("s.ckpt");
  rl::Ppo<float> a(config(), kEnvs, kObs, kCritic, kAct);
  rl::Rng rng(5);
  a.init(rng);
  rl::save_checkpoint(f, a, "first");
  const std::string first = read(f);
  train(a, rng);
  // the temporary file cannot be created: the save fails, the old checkpoint stays whole
  fs::create_directory(f + ".tmp");
  EXPECT_THROW(rl::save_checkpoint(f, a, "second"), std::runtime_error);
  EXPECT_EQ(read(f), first);
  fs::remove(f + ".tmp");
  rl::save_checkpoint(f, a, "second");
  rl::Ppo<float> b(config(), kEnvs, kObs, kCritic, kAct);
  EXPECT_EQ(rl::load_checkpoint(f, b), "second");
  EXPECT_EQ(params(a), params(b));
}

}  // namespace
