// Section blobs: typed round trips, and every refusal (truncated, corrupt, wrong or retired version,
// bad magic, missing, misnamed or trailing sections) naming the blob and the section; atomic files.
#include "base/sections.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "tests/support/sections_edit.h"

namespace {

namespace fs = std::filesystem;

constexpr base::RetiredVersion kRetired[] = {{1, "written before the sizes section", ""},
                                            {3, "the layout before the sections", "OLDTEST3"}};
constexpr base::SectionFormat kFormat{"HERDTST\n", 4, "a test blob", kRetired};

struct Values {
  std::int32_t n = 0;
  double x = 0;
  std::vector<float> v;
  std::string s;
  std::uint8_t raw[3] = {};
};

std::string write(const Values& a) {
  base::SectionWriter w(kFormat);
  w.begin("sizes");
  w.put(a.n);
  w.put(a.x);
  w.begin("data");
  w.put_vector(a.v);
  w.put_string(a.s);
  w.put_array(a.raw, 3);
  return w.finish();
}

Values read(const std::string& blob) {
  base::SectionReader r(blob, kFormat, "test blob t.bin");
  Values a;
  base::Section s = r.next("sizes");
  a.n = s.get<std::int32_t>();
  a.x = s.get<double>();
  s.finish();
  base::Section d = r.next("data");
  a.v = d.get_vector<float>(std::size_t(a.n));
  a.s = d.get_string();
  d.get_array(a.raw, 3);
  d.finish();
  r.finish();
  return a;
}

// the message of read(blob), "" if it reads
std::string error(const std::string& blob) {
  try {
    read(blob);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

Values sample() {
  Values a;
  a.n = 3;
  a.x = -1.5;
  a.v = {1.0f, std::numeric_limits<float>::quiet_NaN(), 3.0f};
  a.s = std::string("two\0words", 9);
  a.raw[0] = 7, a.raw[2] = 255;
  return a;
}

TEST(Sections, RoundTripKeepsEveryBit) {
  const Values a = sample();
  const std::string blob = write(a);
  const Values b = read(blob);
  EXPECT_EQ(b.n, a.n);
  EXPECT_EQ(b.x, a.x);
  ASSERT_EQ(b.v.size(), 3u);
  EXPECT_EQ(std::memcmp(b.v.data(), a.v.data(), 3 * sizeof(float)), 0);
  EXPECT_EQ(b.s, a.s);
  EXPECT_EQ(std::memcmp(b.raw, a.raw, 3), 0);
  EXPECT_EQ(blob.substr(0, 8), "HERDTST\n");
  EXPECT_EQ(write(b), blob);
}

TEST(Sections, TruncatedBlobsNameTheSection) {
  const std::string blob = write(sample());
  EXPECT_NE(error(blob.substr(0, 12)).find("truncated in section 'header'"), std::string::npos);
  EXPECT_NE(error(blob.substr(0, 30)).find("truncated in section 'sizes'"), std::string::npos);
  const std::string e = error(blob.substr(0, blob.size() - 1));
  EXPECT_NE(e.find("truncated in section 'data'"), std::string::npos) << e;
  EXPECT_NE(e.find("test blob t.bin: "), std::string::npos) << e;
  // a payload shorter than its reads, behind a valid checksum
  const std::string cut = test_support::edit_section(blob, "sizes", [](std::string& p) { p.resize(6); });
  EXPECT_NE(error(cut).find("section 'sizes': truncated"), std::string::npos) << error(cut);
  // a vector count beyond the payload
  const std::string big = test_support::poke(blob, "data", 0, std::uint64_t(1) << 40);
  EXPECT_NE(error(big).find("section 'data': truncated"), std::string::npos) << error(big);
}

TEST(Sections, CorruptBytesNameTheSection) {
  const std::string blob = write(sample());
  for (std::size_t i = 0; i < blob.size(); ++i) {
    std::string bad = blob;
    bad[i] ^= 0x04;
    EXPECT_NE(error(bad), "") << "byte " << i;
  }
  std::string bad = blob;
  bad[blob.size() - 8] ^= 0x01;  // inside the data payload
  EXPECT_NE(error(bad).find("section 'data': checksum mismatch"), std::string::npos) << error(bad);
  bad = blob;
  bad[13] ^= 0x01;  // the section count
  EXPECT_NE(error(bad).find("section 'header': checksum mismatch"), std::string::npos) << error(bad);
  bad = blob;
  bad[0] = 'X';
  EXPECT_NE(error(bad).find("bad magic, not a test blob"), std::string::npos) << error(bad);
  EXPECT_NE(error("").find("truncated in section 'header'"), std::string::npos);
}

TEST(Sections, VersionsAreRefusedWithTheirReason) {
  const std::string blob = write(sample());
  std::string e = error(test_support::set_version(blob, 5));
  EXPECT_NE(e.find("version 5 is not supported (this build reads version 4)"), std::string::npos) << e;
  e = error(test_support::set_version(blob, 1));
  EXPECT_NE(e.find("version 1 is not supported (this build reads version 4): written before the sizes section"),
            std::string::npos)
      << e;
  e = error("OLDTEST3 and whatever followed");
  EXPECT_NE(e.find("version 3 is not supported (this build reads version 4): the layout before the sections"),
            std::string::npos)
      << e;
}

TEST(Sections, SectionsAreReadInTheirOrderAndCount) {
  const Values a = sample();
  base::SectionWriter w(kFormat);
  w.begin("data");
  w.put(a.n);
  const std::string swapped = w.finish();
  EXPECT_NE(error(swapped).find("section 'sizes': a name of 4 bytes"), std::string::npos) << error(swapped);
  base::SectionWriter w2(kFormat);
  w2.begin("sizes");
  w2.put(a.n);
  w2.put(a.x);
  EXPECT_NE(error(w2.finish()).find("section 'data' is missing"), std::string::npos);
  std::string blob = write(a);
  EXPECT_NE(error(blob + "x").find("1 trailing bytes after section 'data'"), std::string::npos);
  // a vector of another length than the reader's
  blob = test_support::poke(blob, "sizes", 0, std::int32_t(4));
  EXPECT_NE(error(blob).find("section 'data': 3 entries, this run has 4"), std::string::npos) << error(blob);
  // unread payload bytes
  const std::string longer = test_support::edit_section(write(a), "sizes", [](std::string& p) { p += "zz"; });
  EXPECT_NE(error(longer).find("section 'sizes': 2 unexpected trailing bytes"), std::string::npos);
  // the writer needs a section to put into
  base::SectionWriter w3(kFormat);
  EXPECT_THROW(w3.put(1), std::logic_error);
  EXPECT_THROW(base::SectionWriter(base::SectionFormat{"SHORT", 1, "x"}), std::invalid_argument);
}

TEST(Sections, Crc32IsZlibs) {
  EXPECT_EQ(base::crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(base::crc32("56789", 5, base::crc32("1234", 4)), 0xCBF43926u);
  EXPECT_EQ(base::crc32("", 0), 0u);
}

TEST(Sections, AtomicWriteReplacesWholeOrNotAtAll) {
  const fs::path dir = fs::temp_directory_path() / ("herd_sections_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string f = (dir / "s.bin").string();
  base::write_file_atomically(f, "first", "test file " + f);
  EXPECT_EQ(base::read_file(f, "test file"), "first");
  EXPECT_FALSE(fs::exists(f + ".tmp"));
  // the temporary file cannot be created: the write fails and the old file stays whole
  fs::create_directory(f + ".tmp");
  try {
    base::write_file_atomically(f, "second", "test file " + f);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("test file " + f + ": cannot create"), std::string::npos) << e.what();
  }
  EXPECT_EQ(base::read_file(f, "test file"), "first");
  fs::remove(f + ".tmp");
  base::write_file_atomically(f, "second", "test file");
  EXPECT_EQ(base::read_file(f, "test file"), "second");
  try {
    base::read_file((dir / "missing.bin").string(), "test file missing.bin");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("test file missing.bin: cannot open"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
