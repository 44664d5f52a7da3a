// TensorBoard event files (see tensorboard.h); the messages are rl/runner/tensorboard_event.proto.
#include "rl/runner/tensorboard.h"

#include <unistd.h>

#include <boost/crc.hpp>
#include <chrono>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "rl/runner/tensorboard_event.pb.h"

namespace rl {

namespace {

// CRC-32C: polynomial 0x1EDC6F41, reflected, initial and final XOR 0xFFFFFFFF (RFC 3720 B.4)
using Crc32c = boost::crc_optimal<32, 0x1EDC6F41, 0xFFFFFFFF, 0xFFFFFFFF, true, true>;

double unix_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string host_name() {
  char name[HOST_NAME_MAX + 1] = {};
  if (gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return "localhost";
  return name;
}

// TensorFlow's name: events.out.tfevents.%010lld.<host>
std::string event_file_name(double now) {
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%010lld", static_cast<long long>(now));
  return std::string("events.out.tfevents.") + stamp + "." + host_name();
}

}  // namespace

uint32_t masked_crc32c(const void* data, size_t n) {
  Crc32c crc;
  crc.process_bytes(data, n);
  const uint32_t c = crc.checksum();
  return ((c >> 15) | (c << 17)) + 0xa282ead8u;
}

EventFileWriter::EventFileWriter(const std::string& dir) {
  const double now = unix_seconds();
  path_ = (std::filesystem::path(dir) / event_file_name(now)).string();
  out_.open(path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write the TensorBoard event file " + path_);
  herd::tensorboard::Event e;
  e.set_wall_time(now);
  e.set_file_version("brain.Event:2");
  write_record(e.SerializeAsString());
  flush();
}

void EventFileWriter::add_scalar(const std::string& tag, double value, int64_t step) {
  herd::tensorboard::Event e;
  e.set_wall_time(unix_seconds());
  e.set_step(step);
  herd::tensorboard::Summary::Value* v = e.mutable_summary()->add_value();
  v->set_tag(tag);
  v->set_simple_value(static_cast<float>(value));
  write_record(e.SerializeAsString());
}

void EventFileWriter::flush() {
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write the TensorBoard event file " + path_);
}

void EventFileWriter::write_record(const std::string& data) {
  unsigned char header[12];
  const uint64_t n = data.size();
  for (int i = 0; i < 8; ++i) header[i] = static_cast<unsigned char>(n >> (8 * i));
  const uint32_t len_crc = masked_crc32c(header, 8);
  for (int i = 0; i < 4; ++i) header[8 + i] = static_cast<unsigned char>(len_crc >> (8 * i));
  const uint32_t data_crc = masked_crc32c(data.data(), data.size());
  unsigned char footer[4];
  for (int i = 0; i < 4; ++i) footer[i] = static_cast<unsigned char>(data_crc >> (8 * i));
  out_.write(reinterpret_cast<const char*>(header), sizeof header);
  out_.write(data.data(), std::streamsize(data.size()));
  out_.write(reinterpret_cast<const char*>(footer), sizeof footer);
}

}  // namespace rl
