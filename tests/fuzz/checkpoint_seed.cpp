// Writes the checkpoint harness's seeds (tests/fuzz/corpus/checkpoint/): a checkpoint of the small
// PPO after one update, float and double, each with and without the checksum fix-up bit.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "rl/ppo/rng.h"
#include "tests/fuzz/checkpoint_common.h"

namespace {

template <class S>
std::string checkpoint_of(const std::string& tmp) {
  auto ppo = fuzz::small_ppo<S>();
  rl::Rng rng(7);
  ppo->init(rng);
  std::vector<S> obs(6), cobs(4), rew(2);
  std::vector<uint8_t> done(2);
  for (int t = 0; t < ppo->config().num_steps_per_env; ++t) {
    for (S& x : obs) x = S(rng.normal());
    for (S& x : cobs) x = S(rng.normal());
    ppo->act(obs.data(), cobs.data(), rng);
    for (S& x : rew) x = S(rng.normal());
    ppo->process_env_step(rew.data(), done.data(), nullptr);
  }
  ppo->compute_returns(cobs.data());
  ppo->update(rng);
  rl::save_checkpoint(tmp, *ppo, "user bytes");
  std::ifstream f(tmp, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  std::remove(tmp.c_str());
  return s.str();
}

void write(const std::string& path, char control, const std::string& blob) {
  std::ofstream(path, std::ios::binary) << control << blob;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus folder>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const std::string f = checkpoint_of<float>(dir + "/tmp.ckpt"), d = checkpoint_of<double>(dir + "/tmp.ckpt");
  write(dir + "/float", 0, f);
  write(dir + "/float_fix", fuzz::kFixChecksums, f);
  write(dir + "/double", fuzz::kDouble, d);
  write(dir + "/double_fix", fuzz::kDouble | fuzz::kFixChecksums, d);
  return 0;
}
