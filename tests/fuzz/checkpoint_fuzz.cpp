// libFuzzer harness of the checkpoint loader (rl::load_checkpoint_bytes over base/sections): a file
// that loads must leave every number of the PPO state finite.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "base/sections.h"
#include "tests/fuzz/checkpoint_common.h"

namespace {

uint32_t read_u32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}

void write_u32(std::string& b, size_t at, uint32_t v) { std::memcpy(b.data() + at, &v, sizeof v); }

// base/sections.h's layout: header (magic 8 | version 4 | count 4 | crc 4), then per section
// name length 4 | name | payload length 8 | payload | crc 4
void fix_checksums(std::string& b) {
  if (b.size() < 20) return;
  write_u32(b, 16, base::crc32(b.data(), 16));
  size_t pos = 20;
  while (pos + 4 <= b.size()) {
    const uint64_t name_len = read_u32(b, pos);
    if (name_len > b.size() - pos - 4) return;
    const size_t name_at = pos + 4;
    if (b.size() - name_at - name_len < 8) return;
    uint64_t payload_len;
    std::memcpy(&payload_len, b.data() + name_at + name_len, sizeof payload_len);
    const size_t payload_at = name_at + name_len + 8;
    if (payload_len > b.size() - payload_at || b.size() - payload_at - payload_len < 4) return;
    const size_t crc_at = payload_at + payload_len;
    write_u32(b, crc_at, base::crc32(b.data() + payload_at, payload_len, base::crc32(b.data() + name_at, name_len)));
    pos = crc_at + 4;
  }
}

template <class S>
void load(const std::string& bytes) {
  static const auto ppo = fuzz::small_ppo<S>();
  try {
    rl::load_checkpoint_bytes(bytes, "fuzz checkpoint", *ppo);
  } catch (const std::runtime_error&) {
    return;
  }
  if (!ppo->non_finite().empty()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & fuzz::kFixChecksums) fix_checksums(bytes);
  if (data[0] & fuzz::kDouble)
    load<double>(bytes);
  else
    load<float>(bytes);
  return 0;
}
