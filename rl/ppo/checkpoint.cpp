// Checkpoints: every piece of PPO state a resume needs, one section each, read and checked in steps.
#include "rl/ppo/checkpoint.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "base/finite.h"
#include "base/sections.h"

namespace rl {

namespace {

constexpr base::SectionFormat kFormat{"HERDPPO\n", kCheckpointVersion, "a Herd PPO checkpoint"};

template <class S>
std::vector<int32_t> shape_of(const Ppo<S>& ppo) {
  const PpoConfig& c = ppo.config();
  std::vector<int32_t> s{int32_t(sizeof(S)), ppo.policy().num_obs(),
                         ppo.separate_critic_obs() ? ppo.policy().num_critic_obs() : 0,
                         ppo.policy().num_actions(), int32_t(c.actor_hidden.size())};
  s.insert(s.end(), c.actor_hidden.begin(), c.actor_hidden.end());
  s.push_back(int32_t(c.critic_hidden.size()));
  s.insert(s.end(), c.critic_hidden.begin(), c.critic_hidden.end());
  s.push_back(ppo.obs_normalizer().has_value() ? 1 : 0);
  return s;
}

std::string describe_shape(const std::vector<int32_t>& s) {
  // scalar, obs, critic obs, actions, [actor hidden], [critic hidden], normalization
  std::ostringstream o;
  size_t i = 0;
  auto at = [&](size_t k) { return k < s.size() ? int64_t(s[k]) : -1; };
  o << "float" << 8 * at(0) << ", obs " << at(1) << ", critic obs " << at(2) << ", actions " << at(3);
  i = 4;
  for (const char* net : {"actor", "critic"}) {
    const int64_t n = at(i++);
    o << ", " << net << " [";
    for (int k = 0; k < n && i < s.size(); ++k) o << (k ? "," : "") << s[i++];
    o << "]";
  }
  o << ", normalization " << (at(i) == 1 ? "on" : "off");
  return o.str();
}

template <class S>
void put_normalizer(base::SectionWriter& w, const std::optional<EmpiricalNormalizer<S>>& n) {
  w.put(uint8_t(n.has_value()));
  if (!n) return;
  w.put(int32_t(n->dim()));
  w.put(int64_t(n->count()));
  w.put_array(n->mean().data(), size_t(n->dim()));
  w.put_array(n->var().data(), size_t(n->dim()));
}

// one normalizer as the file holds it
template <class S>
struct SavedNormalizer {
  bool present = false;
  int64_t count = 0;
  VecX<S> mean, var;
};

// everything a checkpoint holds, read and checked before ppo changes
template <class S>
struct Restored {
  VecX<S> params;
  int64_t adam_step = 0;
  VecX<S> m, v;
  SavedNormalizer<S> obs, critic;
  double lr = 0;
  int64_t iteration = 0;
  std::string user;
};

// a file whose numbers are not all finite would spread NaN through every run that loads it
template <class S>
void require_finite(const base::Section& r, const S* p, size_t n, const std::string& what) {
  if (const std::string bad = base::first_non_finite(p, n, what); !bad.empty()) r.fail(bad + " is not finite");
}

template <class S>
void get_normalizer(base::Section& r, const std::optional<EmpiricalNormalizer<S>>& target, SavedNormalizer<S>& out,
                    const char* which) {
  out.present = r.get<uint8_t>() != 0;
  if (out.present != target.has_value())
    r.fail(std::string(which) + " normalizer " + (out.present ? "present" : "absent") + " in the file, " +
           (target ? "present" : "absent") + " in this run");
  if (!out.present) return;
  const int32_t dim = r.get<int32_t>();
  if (dim != target->dim())
    r.fail(std::string(which) + " normalizer of dimension " + std::to_string(dim) + ", this run has " +
           std::to_string(target->dim()));
  out.count = r.get<int64_t>();
  if (out.count < 0) r.fail(std::string(which) + " normalizer count " + std::to_string(out.count) + " is negative");
  out.mean.resize(dim);
  out.var.resize(dim);
  r.get_array(out.mean.data(), size_t(dim));
  r.get_array(out.var.data(), size_t(dim));
  require_finite(r, out.mean.data(), size_t(dim), std::string(which) + " normalizer mean");
  require_finite(r, out.var.data(), size_t(dim), std::string(which) + " normalizer variance");
  for (Eigen::Index i = 0; i < out.var.size(); ++i)
    if (!(out.var[i] >= S(0))) r.fail(std::string(which) + " variance " + std::to_string(i) + " is negative or NaN");
}

// the networks and sizes must be those of this run
template <class S>
void read_shape(base::SectionReader& in, const Ppo<S>& ppo) {
  base::Section r = in.next("shape");
  const uint32_t n = r.get<uint32_t>();
  if (n > 4096) r.fail("implausible length " + std::to_string(n));
  std::vector<int32_t> file_shape(n);
  r.get_array(file_shape.data(), n);
  r.finish();
  const std::vector<int32_t> mine = shape_of(ppo);
  if (file_shape != mine) r.fail("the file holds {" + describe_shape(file_shape) + "}, this run has {" + describe_shape(mine) + "}");
}

// a section of exactly n parameters into p
template <class S>
void read_values(base::SectionReader& in, const char* name, S* p, Eigen::Index n) {
  base::Section r = in.next(name);
  r.get_array(p, size_t(n));
  r.finish();
  require_finite(r, p, size_t(n), "value");
}

template <class S>
void read_optimizer(base::SectionReader& in, const Ppo<S>& ppo, Restored<S>& out) {
  base::Section r = in.next("optimizer");
  out.adam_step = r.get<int64_t>();
  const uint64_t n = r.get<uint64_t>();
  if (n != uint64_t(ppo.optimizer().size()))
    r.fail(std::to_string(n) + " moments, this run has " + std::to_string(ppo.optimizer().size()) + " parameters");
  if (out.adam_step < 0) r.fail("negative step count " + std::to_string(out.adam_step));
  out.m.resize(Eigen::Index(n));
  out.v.resize(Eigen::Index(n));
  r.get_array(out.m.data(), size_t(n));
  r.get_array(out.v.data(), size_t(n));
  r.finish();
  require_finite(r, out.m.data(), size_t(n), "first moment");
  require_finite(r, out.v.data(), size_t(n), "second moment");
}

template <class S>
void read_schedule(base::SectionReader& in, Restored<S>& out) {
  base::Section r = in.next("schedule");
  out.lr = r.get<double>();
  out.iteration = r.get<int64_t>();
  r.finish();
  if (!(out.lr > 0) || !std::isfinite(out.lr)) r.fail("learning rate " + std::to_string(out.lr) + " is not a finite number > 0");
  if (out.iteration < 0) r.fail("negative iteration " + std::to_string(out.iteration));
}

// every section in file order, checked against this run
template <class S>
Restored<S> read_all(base::SectionReader& in, const Ppo<S>& ppo) {
  const ActorCritic<S>& ac = ppo.policy();
  Restored<S> out;
  read_shape(in, ppo);
  out.params.resize(ac.params().size());
  read_values(in, "actor", out.params.data() + ac.actor_offset(), ac.actor_size());
  read_values(in, "critic", out.params.data() + ac.critic_offset(), ac.critic_size());
  read_values(in, "std", out.params.data() + ac.std_offset(), ac.num_actions());
  read_optimizer(in, ppo, out);
  base::Section norm = in.next("normalizer");
  get_normalizer(norm, ppo.obs_normalizer(), out.obs, "observation");
  get_normalizer(norm, ppo.critic_obs_normalizer(), out.critic, "critic observation");
  norm.finish();
  read_schedule(in, out);
  out.user = in.next("user").rest();
  in.finish();
  return out;
}

template <class S>
void apply(Restored<S>& r, Ppo<S>& ppo) {
  ppo.policy().params() = r.params;
  ppo.optimizer().set_state(r.adam_step, r.m, r.v);
  if (r.obs.present) ppo.obs_normalizer()->set_state(r.obs.count, r.obs.mean, r.obs.var);
  if (r.critic.present) ppo.critic_obs_normalizer()->set_state(r.critic.count, r.critic.mean, r.critic.var);
  ppo.set_learning_rate(r.lr);
  ppo.set_iteration(r.iteration);
}

}  // namespace

template <class S>
void save_checkpoint(const std::string& path, const Ppo<S>& ppo, std::string_view user_blob) {
  // a non-finite number would poison every run resumed from the file: refuse before writing
  if (const std::string bad = ppo.non_finite(); !bad.empty())
    throw std::runtime_error("checkpoint " + path + ": not written: " + bad + " is not finite");
  const ActorCritic<S>& ac = ppo.policy();
  base::SectionWriter w(kFormat);
  const std::vector<int32_t> shape = shape_of(ppo);
  w.begin("shape");
  w.put(uint32_t(shape.size()));
  w.put_array(shape.data(), shape.size());
  w.begin("actor");
  w.put_array(ac.params().data() + ac.actor_offset(), size_t(ac.actor_size()));
  w.begin("critic");
  w.put_array(ac.params().data() + ac.critic_offset(), size_t(ac.critic_size()));
  w.begin("std");
  w.put_array(ac.std(), size_t(ac.num_actions()));
  w.begin("optimizer");
  w.put(int64_t(ppo.optimizer().step_count()));
  w.put(uint64_t(ppo.optimizer().size()));
  w.put_array(ppo.optimizer().m().data(), size_t(ppo.optimizer().size()));
  w.put_array(ppo.optimizer().v().data(), size_t(ppo.optimizer().size()));
  w.begin("normalizer");
  put_normalizer(w, ppo.obs_normalizer());
  put_normalizer(w, ppo.critic_obs_normalizer());
  w.begin("schedule");
  w.put(double(ppo.learning_rate()));
  w.put(int64_t(ppo.iteration()));
  w.begin("user");
  w.put_array(user_blob.data(), user_blob.size());
  base::write_file_atomically(path, w.finish(), "checkpoint " + path);
}

template <class S>
std::string load_checkpoint(const std::string& path, Ppo<S>& ppo) {
  const std::string where = "checkpoint " + path;
  return load_checkpoint_bytes(base::read_file(path, where), where, ppo);
}

template <class S>
std::string load_checkpoint_bytes(std::string_view bytes, const std::string& where, Ppo<S>& ppo) {
  base::SectionReader in(bytes, kFormat, where);
  Restored<S> r = read_all(in, ppo);
  apply(r, ppo);
  return std::move(r.user);
}

template void save_checkpoint(const std::string&, const Ppo<float>&, std::string_view);
template void save_checkpoint(const std::string&, const Ppo<double>&, std::string_view);
template std::string load_checkpoint(const std::string&, Ppo<float>&);
template std::string load_checkpoint(const std::string&, Ppo<double>&);
template std::string load_checkpoint_bytes(std::string_view, const std::string&, Ppo<float>&);
template std::string load_checkpoint_bytes(std::string_view, const std::string&, Ppo<double>&);

}  // namespace rl
