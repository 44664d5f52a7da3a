// Section blobs: the writer seals each section with its CRC-32, the reader checks them one by one.
#include "base/sections.h"

#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>

#include <array>
#include <cerrno>
#include <fstream>
#include <iterator>

namespace base {

namespace {

constexpr std::size_t kHeader = 20;  // magic, version, count, CRC-32

template <class T>
void store(std::string& out, std::size_t at, T v) {
  std::memcpy(out.data() + at, &v, sizeof(T));
}

template <class T>
T load(std::string_view in, std::size_t at) {
  T v;
  std::memcpy(&v, in.data() + at, sizeof(T));
  return v;
}

std::string quoted(std::string_view name) { return "section '" + std::string(name) + "'"; }

}  // namespace

std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

// ---- writing ----

SectionWriter::SectionWriter(const SectionFormat& format) {
  if (format.magic.size() != 8) throw std::invalid_argument("base::SectionWriter: a magic of 8 bytes, not " + std::string(format.magic));
  out_.assign(format.magic);
  out_.resize(kHeader, '\0');
  store(out_, 8, format.version);
}

void SectionWriter::begin(std::string_view name) {
  seal();
  const std::uint32_t len = std::uint32_t(name.size());
  out_.append(reinterpret_cast<const char*>(&len), sizeof len);
  open_ = out_.size();
  out_.append(name);
  out_.append(sizeof(std::uint64_t), '\0');  // the payload length, set by seal()
}

void SectionWriter::put_string(std::string_view s) {
  put(std::uint64_t(s.size()));
  put_array(s.data(), s.size());
}

void SectionWriter::seal() {
  if (open_ == 0) return;
  const std::uint32_t len = load<std::uint32_t>(out_, open_ - sizeof(std::uint32_t));
  const std::size_t payload = open_ + len + sizeof(std::uint64_t);
  store(out_, open_ + len, std::uint64_t(out_.size() - payload));
  const std::uint32_t crc = crc32(out_.data() + payload, out_.size() - payload, crc32(out_.data() + open_, len));
  out_.append(reinterpret_cast<const char*>(&crc), sizeof crc);
  open_ = 0;
  ++count_;
}

std::string SectionWriter::finish() {
  seal();
  store(out_, 12, count_);
  store(out_, 16, crc32(out_.data(), 16));
  return std::move(out_);
}

// ---- reading a section ----

const char* Section::take(std::size_t n, std::size_t size) {
  const std::size_t left = data_.size() - pos_;
  if (n > left / size)
    fail("truncated: " + std::to_string(n) + " x " + std::to_string(size) + " bytes needed at offset " +
         std::to_string(pos_) + ", " + std::to_string(left) + " left");
  const char* p = data_.data() + pos_;
  pos_ += n * size;
  return p;
}

std::size_t Section::count(std::size_t size) {
  const std::uint64_t n = get<std::uint64_t>();
  if (n > (data_.size() - pos_) / size)
    fail("truncated: " + std::to_string(n) + " entries of " + std::to_string(size) + " bytes, " +
         std::to_string(data_.size() - pos_) + " bytes left");
  return std::size_t(n);
}

std::string Section::get_string() {
  const std::size_t n = count(1);
  return std::string(take(n, 1), n);
}

std::string_view Section::rest() {
  const std::string_view r = data_.substr(pos_);
  pos_ = data_.size();
  return r;
}

void Section::finish() const {
  if (pos_ != data_.size()) fail(std::to_string(data_.size() - pos_) + " unexpected trailing bytes");
}

void Section::fail(const std::string& what) const { throw std::runtime_error(*where_ + ": " + quoted(name_) + ": " + what); }

// ---- reading a blob ----

SectionReader::SectionReader(std::string_view bytes, const SectionFormat& format, std::string where)
    : bytes_(bytes), where_(std::move(where)) {
  check_header(format);
}

void SectionReader::check_header(const SectionFormat& format) {
  auto refuse = [&](std::uint32_t version) {
    std::string why = "version " + std::to_string(version) + " is not supported (this build reads version " +
                      std::to_string(format.version) + ")";
    for (const RetiredVersion& r : format.retired)
      if (r.version == version) why += ": " + std::string(r.reason);
    fail(why);
  };
  for (const RetiredVersion& r : format.retired)
    if (!r.prefix.empty() && bytes_.starts_with(r.prefix)) refuse(r.version);
  const std::size_t m = std::min(bytes_.size(), format.magic.size());
  if (bytes_.substr(0, m) != format.magic.substr(0, m)) fail(quoted("header") + ": bad magic, not " + std::string(format.what));
  need(kHeader, "header");
  if (load<std::uint32_t>(bytes_, 16) != crc32(bytes_.data(), 16)) fail(quoted("header") + ": checksum mismatch (corrupt)");
  const std::uint32_t version = load<std::uint32_t>(bytes_, 8);
  if (version != format.version) refuse(version);
  count_ = load<std::uint32_t>(bytes_, 12);
  pos_ = kHeader;
}

void SectionReader::need(std::size_t n, std::string_view section) const {
  if (n > bytes_.size() - pos_)
    fail("truncated in " + quoted(section) + " (" + std::to_string(n) + " bytes needed at offset " +
         std::to_string(pos_) + " of " + std::to_string(bytes_.size()) + ")");
}

Section SectionReader::next(std::string_view name) {
  if (read_ == count_)
    fail(quoted(name) + " is missing: the header counts " + std::to_string(count_) + " sections");
  need(sizeof(std::uint32_t), name);
  const std::uint32_t len = load<std::uint32_t>(bytes_, pos_);
  if (len != name.size())
    fail(quoted(name) + ": a name of " + std::to_string(len) + " bytes where '" + std::string(name) + "' was expected (corrupt)");
  pos_ += sizeof len;
  need(len + sizeof(std::uint64_t), name);
  const std::string_view stored = bytes_.substr(pos_, len);
  const std::uint64_t size = load<std::uint64_t>(bytes_, pos_ + len);
  pos_ += len + sizeof size;
  if (size > bytes_.size() - pos_)
    fail("truncated in " + quoted(name) + " (a payload of " + std::to_string(size) + " bytes at offset " +
         std::to_string(pos_) + " of " + std::to_string(bytes_.size()) + ")");
  need(std::size_t(size) + sizeof(std::uint32_t), name);
  const std::string_view payload = bytes_.substr(pos_, std::size_t(size));
  pos_ += std::size_t(size);
  const std::uint32_t crc = load<std::uint32_t>(bytes_, pos_);
  pos_ += sizeof crc;
  if (crc != crc32(payload.data(), payload.size(), crc32(stored.data(), stored.size())))
    fail(quoted(name) + ": checksum mismatch (corrupt)");
  if (stored != name) fail(quoted(name) + " expected, the blob has '" + std::string(stored) + "'");
  ++read_;
  last_ = name;
  return Section(&where_, stored, payload);  // names the blob's bytes: the caller's name may be a temporary
}

void SectionReader::finish() const {
  if (read_ != count_)
    fail("the header counts " + std::to_string(count_) + " sections, this build reads " + std::to_string(read_));
  if (pos_ != bytes_.size())
    fail(std::to_string(bytes_.size() - pos_) + " trailing bytes after " + quoted(last_));
}

void SectionReader::fail(const std::string& what) const { throw std::runtime_error(where_ + ": " + what); }

// ---- files ----

std::string read_file(const std::string& path, const std::string& where) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(where + ": cannot open: " + std::strerror(errno));
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

namespace {

// the fault-injection point of the kill tests: HERD_FAULT_KILL_WRITING=<file name> SIGKILLs the process
// once half of a file of that name is written (README "Tests")
bool kill_while_writing(const std::string& path) {
  const char* name = std::getenv("HERD_FAULT_KILL_WRITING");
  if (!name || !*name) return false;
  const std::size_t slash = path.find_last_of('/');
  return path.compare(slash == std::string::npos ? 0 : slash + 1, std::string::npos, name) == 0;
}

}  // namespace

void write_file_atomically(const std::string& path, std::string_view bytes, const std::string& where) {
  const std::string tmp = path + ".tmp";
  auto fail = [&](const std::string& what) { throw std::runtime_error(where + ": " + what + ": " + std::strerror(errno)); };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + tmp);
  const std::size_t end = kill_while_writing(path) ? bytes.size() / 2 : bytes.size();
  std::size_t done = 0;
  while (done < end) {
    const ssize_t k = ::write(fd, bytes.data() + done, end - done);
    if (k < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      fail("cannot write " + tmp);
    }
    done += std::size_t(k);
  }
  if (end < bytes.size()) ::raise(SIGKILL);
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("cannot fsync " + tmp);
  }
  if (::close(fd) != 0) fail("cannot close " + tmp);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename " + tmp);
  // make the rename itself durable
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace base
