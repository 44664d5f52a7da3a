// TensorBoard event files of a training run, decoded apart from the writer: TFRecord framing and
// masked CRC-32C checked here with a bitwise CRC of the test's own, each record through Debian's
// `protoc --decode_raw`, the scalars matched against metrics.csv.
#include "rl/runner/tensorboard.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/herd_run.h"
#include "tests/support/tiny_run.h"

namespace fs = std::filesystem;

namespace {

// CRC-32C bit by bit: reflected polynomial 0x82F63B78, initial and final XOR 0xFFFFFFFF (RFC 3720 B.4)
uint32_t crc32c_bitwise(const unsigned char* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0x82F63B78u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

uint32_t masked(uint32_t c) { return ((c >> 15) | (c << 17)) + 0xa282ead8u; }

uint64_t le(const unsigned char* p, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// the records of a TFRecord file; each length and data CRC checked
std::vector<std::string> read_records(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  std::vector<std::string> records;
  size_t at = 0;
  while (at < bytes.size()) {
    if (at + 12 > bytes.size()) {
      ADD_FAILURE() << "truncated record header at byte " << at;
      break;
    }
    const uint64_t n = le(b + at, 8);
    EXPECT_EQ(uint32_t(le(b + at + 8, 4)), masked(crc32c_bitwise(b + at, 8))) << "length CRC at byte " << at;
    if (at + 12 + n + 4 > bytes.size()) {
      ADD_FAILURE() << "truncated record of " << n << " bytes at byte " << at;
      break;
    }
    EXPECT_EQ(uint32_t(le(b + at + 12 + n, 4)), masked(crc32c_bitwise(b + at + 12, n))) << "data CRC at byte " << at;
    records.emplace_back(bytes.substr(at + 12, n));
    at += 12 + n + 4;
  }
  return records;
}

// protoc --decode_raw of one message
std::string decode_raw(const std::string& data) {
  const std::string tmp = testing::TempDir() + "/herd_tb_record.bin";
  std::ofstream(tmp, std::ios::binary) << data;
  const test_support::HerdRun r = test_support::shell(std::string("'") + HERD_PROTOC + "' --decode_raw < '" + tmp + "' 2>&1");
  EXPECT_EQ(r.status, 0) << r.out;
  return r.out;
}

// what decode_raw shows of an Event (fields 1 wall_time, 2 step, 3 file_version, 5 summary with
// its values' 1 tag and 2 simple_value)
struct Decoded {
  double wall_time = 0;
  int64_t step = 0;
  std::string file_version;
  std::vector<std::pair<std::string, float>> values;
};

Decoded parse(const std::string& text) {
  Decoded d;
  std::istringstream in(text);
  std::vector<std::string> path;  // the open nested fields
  std::string line;
  static const std::regex field(R"(^\s*(\d+): (.*)$)"), open(R"(^\s*(\d+) \{$)"), close(R"(^\s*\}$)");
  std::smatch m;
  std::string tag;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, open)) {
      path.push_back(m[1]);
    } else if (std::regex_match(line, m, close)) {
      path.pop_back();
    } else if (std::regex_match(line, m, field)) {
      const std::string k = m[1], v = m[2];
      const std::string where = path.empty() ? "" : path.size() == 2 && path[0] == "5" && path[1] == "1" ? "5.1" : "?";
      if (where == "" && k == "1") {
        uint64_t bits = std::stoull(v, nullptr, 16);
        std::memcpy(&d.wall_time, &bits, 8);
      } else if (where == "" && k == "2") {
        d.step = std::stoll(v);
      } else if (where == "" && k == "3") {
        d.file_version = v.substr(1, v.size() - 2);
      } else if (where == "5.1" && k == "1") {
        tag = v.substr(1, v.size() - 2);
      } else if (where == "5.1" && k == "2") {
        uint32_t bits = uint32_t(std::stoul(v, nullptr, 16));
        float f;
        std::memcpy(&f, &bits, 4);
        d.values.emplace_back(tag, f);
      } else {
        ADD_FAILURE() << "unexpected field " << k << " at '" << where << "' in:\n" << text;
      }
    } else {
      ADD_FAILURE() << "unexpected line '" << line << "' in:\n" << text;
    }
  }
  return d;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::vector<fs::path> event_files(const std::string& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("events.out.tfevents.", 0) == 0) files.push_back(e.path());
  return files;
}

TEST(TensorBoard, MaskedCrcOfKnownVectors) {
  // RFC 3720 B.4: CRC-32C of 32 zero bytes is 0x8A9136AA; of "123456789" 0xE3069283 (the check value)
  const unsigned char zeros[32] = {};
  EXPECT_EQ(rl::masked_crc32c(zeros, 32), masked(0x8A9136AAu));
  EXPECT_EQ(rl::masked_crc32c("123456789", 9), masked(0xE3069283u));
  EXPECT_EQ(crc32c_bitwise(reinterpret_cast<const unsigned char*>("123456789"), 9), 0xE3069283u);
}

TEST(TensorBoard, EventFileMatchesMetricsCsv) {
  const double t0 = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const std::string dir = test_support::train_tiny_run(testing::TempDir() + "/herd_tb_logs", {"max_iterations=3"});
  const double t1 = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const std::vector<fs::path> files = event_files(dir);
  ASSERT_EQ(files.size(), 1u) << dir;
  // TensorFlow's name: events.out.tfevents.<10-digit seconds>.<host>
  std::smatch m;
  const std::string name = files[0].filename().string();
  ASSERT_TRUE(std::regex_match(name, m, std::regex(R"(events\.out\.tfevents\.(\d{10})\.(.+))"))) << name;
  EXPECT_GE(std::stod(m[1]), std::floor(t0));
  EXPECT_LE(std::stod(m[1]), t1);

  const std::vector<std::string> records = read_records(files[0]);
  ASSERT_FALSE(records.empty());
  const Decoded first = parse(decode_raw(records[0]));
  EXPECT_EQ(first.file_version, "brain.Event:2");
  EXPECT_TRUE(first.values.empty());
  std::map<std::pair<int64_t, std::string>, float> scalars;
  for (size_t i = 1; i < records.size(); ++i) {
    const Decoded d = parse(decode_raw(records[i]));
    EXPECT_TRUE(d.file_version.empty());
    EXPECT_GE(d.wall_time, t0 - 1);
    EXPECT_LE(d.wall_time, t1 + 1);
    ASSERT_EQ(d.values.size(), 1u) << "record " << i;
    EXPECT_TRUE(scalars.emplace(std::pair(d.step, d.values[0].first), d.values[0].second).second)
        << "a second value of " << d.values[0].first << " at step " << d.step;
  }

  // every non-empty cell of metrics.csv is one event at step = its iteration, and nothing else
  std::ifstream csv(fs::path(dir) / "metrics.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> header = split_csv(line);
  ASSERT_EQ(header.front(), "iteration");
  size_t cells = 0, rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> row = split_csv(line);
    ASSERT_EQ(row.size(), header.size()) << line;
    const int64_t it = std::stoll(row[0]);
    EXPECT_EQ(it, int64_t(++rows));
    for (size_t k = 1; k < row.size(); ++k) {
      const auto found = scalars.find({it, header[k]});
      if (row[k].empty()) {
        EXPECT_EQ(found, scalars.end()) << header[k] << " at iteration " << it << " is empty in the CSV";
        continue;
      }
      ++cells;
      ASSERT_NE(found, scalars.end()) << header[k] << " at iteration " << it;
      const double v = std::stod(row[k]);
      EXPECT_NEAR(found->second, v, 1e-6 * std::abs(v) + 1e-30) << header[k] << " at iteration " << it;
    }
  }
  EXPECT_EQ(rows, 3u);
  EXPECT_EQ(cells, scalars.size());
  // rsl_rl's tags reach TensorBoard unchanged
  EXPECT_TRUE(scalars.count({1, "Loss/value_function"}));
  EXPECT_TRUE(scalars.count({3, "Perf/collection time"}));
}

TEST(TensorBoard, LoggerNoneWritesNoEventFile) {
  const std::string dir = test_support::train_tiny_run(testing::TempDir() + "/herd_tb_none", {"logger=none"});
  EXPECT_TRUE(fs::exists(fs::path(dir) / "metrics.csv"));
  EXPECT_TRUE(event_files(dir).empty());
}

TEST(TensorBoard, UnknownLoggerIsAnError) {
  try {
    test_support::train_tiny_run(testing::TempDir() + "/herd_tb_bad", {"logger=wandb"});
    FAIL() << "logger=wandb was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("logger"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("wandb"), std::string::npos) << e.what();
  }
}

}  // namespace
