// Save and resume PPO: a section blob (base/sections.h) of the networks, optimizer, normalizers and
// schedule, written atomically.
#pragma once
#include <string>
#include <string_view>

#include "rl/ppo/ppo.h"

namespace rl {

// File layout: base/sections.h's, magic "HERDPPO\n". Sections, in order: "shape" (scalar size,
// observation / action sizes, hidden widths, normalization flag), "actor", "critic", "std"
// (parameters), "optimizer" (Adam step count, m, v), "normalizer" (count, mean, var of each
// normalizer present), "schedule" (learning rate, iteration), "user" (the caller's opaque bytes:
// curriculum, RNG state, ...).
inline constexpr uint32_t kCheckpointVersion = 1;

// writes the file atomically (base::write_file_atomically): an existing checkpoint at path is
// replaced whole or not at all. Throws std::runtime_error naming the file, and writes nothing when a
// number of the state is not finite (Ppo::non_finite).
template <class S>
void save_checkpoint(const std::string& path, const Ppo<S>& ppo, std::string_view user_blob = {});

// restores everything save_checkpoint wrote into ppo (sizes must match) and returns the user blob.
// A missing, truncated, corrupt or mismatched file throws std::runtime_error naming the file and the
// section; ppo is left untouched then.
template <class S>
std::string load_checkpoint(const std::string& path, Ppo<S>& ppo);
// the same from a checkpoint's bytes; `where` names them in errors (load_checkpoint's is "checkpoint <path>")
template <class S>
std::string load_checkpoint_bytes(std::string_view bytes, const std::string& where, Ppo<S>& ppo);

}  // namespace rl
