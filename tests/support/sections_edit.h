// Edits a section blob (base/sections.h) on purpose and reseals its checksums, so that a test reaches
// the reader's checks behind them (sizes, versions, values).
#pragma once
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>

#include "base/sections.h"

namespace test_support {

// f edits the payload of the section called `name` (it may change its length); its CRC is resealed
inline std::string edit_section(std::string blob, const std::string& name, const std::function<void(std::string&)>& f) {
  std::size_t pos = 20;
  while (pos + 4 <= blob.size()) {
    std::uint32_t len;
    std::memcpy(&len, blob.data() + pos, 4);
    const std::string stored = blob.substr(pos + 4, len);
    std::uint64_t size;
    std::memcpy(&size, blob.data() + pos + 4 + len, 8);
    const std::size_t payload = pos + 4 + len + 8;
    if (stored == name) {
      std::string p = blob.substr(payload, size);
      f(p);
      const std::uint64_t n = p.size();
      std::memcpy(&blob[pos + 4 + len], &n, 8);
      const std::uint32_t crc = base::crc32(p.data(), p.size(), base::crc32(stored.data(), stored.size()));
      return blob.substr(0, payload) + p + std::string(reinterpret_cast<const char*>(&crc), 4) +
             blob.substr(payload + size + 4);
    }
    pos = payload + size + 4;
  }
  throw std::invalid_argument("edit_section: the blob has no section '" + name + "'");
}

// the payload of the section called `name`
inline std::string section_payload(const std::string& blob, const std::string& name) {
  std::string payload;
  edit_section(blob, name, [&](std::string& p) { payload = p; });
  return payload;
}

// the value of type T at byte `at` of section `name` replaced by v
template <class T>
std::string poke(const std::string& blob, const std::string& name, std::size_t at, T v) {
  return edit_section(blob, name, [&](std::string& p) { std::memcpy(&p[at], &v, sizeof v); });
}

// the header's version set to v, the header's CRC resealed
inline std::string set_version(std::string blob, std::uint32_t v) {
  std::memcpy(&blob[8], &v, 4);
  const std::uint32_t crc = base::crc32(blob.data(), 16);
  std::memcpy(&blob[16], &crc, 4);
  return blob;
}

}  // namespace test_support
