// Versioned, checksummed blobs of named sections: the one binary format of Herd's saved states.
//
// Layout (the machine's byte order, little-endian on x86-64; the PPO checkpoint's since its version 1):
//   header:  magic (8 bytes) | u32 version | u32 section count | u32 CRC-32 of the 16 bytes before
//   section: u32 name length | name | u64 payload length | payload | u32 CRC-32 of name and payload
// A payload holds the values put into it, in order: a trivially copyable value or an array of known
// length as its bytes, a vector or a string as a u64 count and then its elements. Every read is
// bounds-checked; errors are std::runtime_error "<where>: section '<name>': <what>", where being
// the reader's label (e.g. "checkpoint <file>").
//
//   base::SectionWriter w(kFormat);           base::SectionReader r(blob, kFormat, "engine state");
//   w.begin("sizes");                         base::Section s = r.next("sizes");
//   w.put(std::int32_t(n));                   const auto n = s.get<std::int32_t>();
//   const std::string blob = w.finish();      s.finish();  r.finish();
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace base {

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), as zlib's crc32; crc continues a running one
std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0);

// a version this build refuses, and why; prefix: the first bytes of a blob laid out before the
// sections (empty: the version is read from a section header)
struct RetiredVersion {
  std::uint32_t version = 0;
  std::string_view reason;
  std::string_view prefix;
};

// a kind of blob: its magic, the one version this build writes and reads, its name for messages
struct SectionFormat {
  std::string_view magic;  // 8 bytes
  std::uint32_t version = 1;
  std::string_view what;   // e.g. "a Herd PPO checkpoint" (a bad magic: "not a Herd PPO checkpoint")
  std::span<const RetiredVersion> retired = {};
};

class SectionWriter {
 public:
  explicit SectionWriter(const SectionFormat& format);

  // starts the next section: the puts that follow fill its payload
  void begin(std::string_view name);
  template <class T>
  void put(const T& v) {
    put_array(&v, 1);
  }
  template <class T>
  void put_array(const T* p, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>, "a section holds plain values");
    if (open_ == 0) throw std::logic_error("base::SectionWriter: a put before the first begin()");
    out_.append(reinterpret_cast<const char*>(p), n * sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put(std::uint64_t(v.size()));
    put_array(v.data(), v.size());
  }
  void put_string(std::string_view s);

  // the blob: seals the last section and the header
  std::string finish();

 private:
  void seal();
  std::string out_;
  std::size_t open_ = 0;  // offset of the open section's name (0: none open)
  std::uint32_t count_ = 0;
};

// a bounds-checked cursor over one section's payload (valid while its SectionReader lives)
class Section {
 public:
  template <class T>
  T get() {
    T v;
    get_array(&v, 1);
    return v;
  }
  template <class T>
  void get_array(T* p, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>, "a section holds plain values");
    const char* src = take(n, sizeof(T));
    if (n) std::memcpy(p, src, n * sizeof(T));
  }
  // a vector of any length that fits the payload
  template <class T>
  std::vector<T> get_vector() {
    std::vector<T> v(count(sizeof(T)));
    get_array(v.data(), v.size());
    return v;
  }
  // a vector of exactly `expected` elements ("N entries, this run has M" otherwise)
  template <class T>
  std::vector<T> get_vector(std::size_t expected) {
    const std::size_t n = count(sizeof(T));
    if (n != expected) fail(std::to_string(n) + " entries, this run has " + std::to_string(expected));
    std::vector<T> v(n);
    get_array(v.data(), n);
    return v;
  }
  std::string get_string();
  // the unread bytes, consumed (a payload that is one opaque blob)
  std::string_view rest();

  // refuses unread bytes
  void finish() const;
  [[noreturn]] void fail(const std::string& what) const;
  std::string_view name() const { return name_; }

 private:
  friend class SectionReader;
  Section(const std::string* where, std::string_view name, std::string_view payload)
      : where_(where), name_(name), data_(payload) {}
  // the next n elements of `size` bytes each
  const char* take(std::size_t n, std::size_t size);
  // a u64 element count whose elements of `size` bytes fit the payload
  std::size_t count(std::size_t size);

  const std::string* where_;
  std::string_view name_, data_;
  std::size_t pos_ = 0;
};

class SectionReader {
 public:
  // checks the header (retired layouts, magic, checksum, version); bytes must outlive the reader
  SectionReader(std::string_view bytes, const SectionFormat& format, std::string where);
  SectionReader(const SectionReader&) = delete;
  SectionReader& operator=(const SectionReader&) = delete;

  // the next section, which must be called `name`, its bounds and checksum checked
  Section next(std::string_view name);
  // refuses sections or bytes left after the last section read
  void finish() const;
  // true when every section the header counts has been read (a blob may end before optional ones)
  bool at_end() const { return read_ == count_; }
  [[noreturn]] void fail(const std::string& what) const;  // "<where>: <what>"
  const std::string& where() const { return where_; }

 private:
  void check_header(const SectionFormat& format);
  void need(std::size_t n, std::string_view section) const;

  std::string_view bytes_;
  std::string where_;
  std::uint32_t count_ = 0, read_ = 0;
  std::size_t pos_ = 0;
  std::string last_ = "header";  // the last section read
};

// the whole file, or std::runtime_error "<where>: cannot open: <reason>"
std::string read_file(const std::string& path, const std::string& where);

// writes path + ".tmp", fsyncs it, renames it over path and fsyncs the folder: a file at path is
// replaced whole or not at all. Throws std::runtime_error "<where>: <what failed>: <reason>".
void write_file_atomically(const std::string& path, std::string_view bytes, const std::string& where);

}  // namespace base
