// TensorBoard event files as TensorFlow's EventsWriter writes them: dir/events.out.tfevents.<unix
// seconds, 10 digits>.<host name>, TFRecord framing, a file_version event first, then one Event per
// scalar (rsl_rl's SummaryWriter.add_scalar), step = the PPO iteration.
#pragma once
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

namespace rl {

// TFRecord's checksum: CRC-32C (Castagnoli) of data, masked as ((c >> 15) | (c << 17)) + 0xa282ead8
// (tensorflow/core/lib/hash/crc32c.h)
uint32_t masked_crc32c(const void* data, size_t n);

class EventFileWriter {
 public:
  // creates the file in dir (an existing folder) and writes the file_version event; throws naming
  // the file when it cannot be written
  explicit EventFileWriter(const std::string& dir);

  // one Event {wall_time, step, summary {value {tag, simple_value}}}; value is stored as a float
  void add_scalar(const std::string& tag, double value, int64_t step);
  // writes what was added to the file
  void flush();
  const std::string& path() const { return path_; }

 private:
  // uint64 length, masked CRC of the length, data, masked CRC of data (little-endian)
  void write_record(const std::string& data);

  std::string path_;
  std::ofstream out_;
};

}  // namespace rl
