// Checkpoints: serialize every piece of PPO state a resume needs into checksummed sections.
#include "rl/ppo/checkpoint.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace rl {

namespace {

constexpr char kMagic[8] = {'H', 'E', 'R', 'D', 'P', 'P', 'O', '\n'};
constexpr const char* kSections[] = {"shape", "actor", "critic", "std", "optimizer", "normalizer", "schedule", "user"};
constexpr uint32_t kNumSections = 8;

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), as zlib's crc32
uint32_t crc32(const char* data, size_t n, uint32_t crc = 0) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ uint8_t(data[i])) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

// appends plain values to a byte string
struct Writer {
  std::string out;
  template <class T> void put(const T& v) { out.append(reinterpret_cast<const char*>(&v), sizeof(T)); }
  template <class T> void put_array(const T* p, size_t n) { out.append(reinterpret_cast<const char*>(p), n * sizeof(T)); }
};

// reads plain values from one section's payload; overruns name the section
struct Reader {
  const std::string& file;
  const char* section;
  const std::string& data;
  size_t pos = 0;
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("checkpoint " + file + ": section '" + section + "': " + what);
  }
  template <class T> T get() {
    T v;
    if (pos + sizeof(T) > data.size()) fail("payload too short");
    std::memcpy(&v, data.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  template <class T> void get_array(T* p, size_t n) {
    if (pos + n * sizeof(T) > data.size()) fail("payload too short");
    std::memcpy(p, data.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
  void finish() const {
    if (pos != data.size()) fail(std::to_string(data.size() - pos) + " unexpected trailing bytes");
  }
};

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
  auto at = [&](size_t k) { return k < s.size() ? s[k] : -1; };
  o << "float" << 8 * at(0) << ", obs " << at(1) << ", critic obs " << at(2) << ", actions " << at(3);
  i = 4;
  for (const char* net : {"actor", "critic"}) {
    const int n = at(i++);
    o << ", " << net << " [";
    for (int k = 0; k < n && i < s.size(); ++k) o << (k ? "," : "") << s[i++];
    o << "]";
  }
  o << ", normalization " << (at(i) == 1 ? "on" : "off");
  return o.str();
}

template <class S>
void put_normalizer(Writer& w, const std::optional<EmpiricalNormalizer<S>>& n) {
  w.put(uint8_t(n.has_value()));
  if (!n) return;
  w.put(int32_t(n->dim()));
  w.put(int64_t(n->count()));
  w.put_array(n->mean().data(), size_t(n->dim()));
  w.put_array(n->var().data(), size_t(n->dim()));
}

struct SavedNormalizer {
  bool present = false;
  int64_t count = 0;
};

template <class S>
void get_normalizer(Reader& r, const std::optional<EmpiricalNormalizer<S>>& target, SavedNormalizer& meta, VecX<S>& mean,
                    VecX<S>& var, const char* which) {
  meta.present = r.get<uint8_t>() != 0;
  if (meta.present != target.has_value())
    r.fail(std::string(which) + " normalizer " + (meta.present ? "present" : "absent") + " in the file, " +
           (target ? "present" : "absent") + " in this run");
  if (!meta.present) return;
  const int32_t dim = r.get<int32_t>();
  if (dim != target->dim())
    r.fail(std::string(which) + " normalizer of dimension " + std::to_string(dim) + ", this run has " +
           std::to_string(target->dim()));
  meta.count = r.get<int64_t>();
  mean.resize(dim);
  var.resize(dim);
  r.get_array(mean.data(), size_t(dim));
  r.get_array(var.data(), size_t(dim));
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  auto fail = [&](const std::string& what) {
    throw std::runtime_error("checkpoint " + path + ": " + what + ": " + std::strerror(errno));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + tmp);
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t k = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (k < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      fail("cannot write " + tmp);
    }
    done += size_t(k);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("cannot fsync " + tmp);
  }
  if (::close(fd) != 0) fail("cannot close " + tmp);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename " + tmp);
  // make the rename itself durable
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace

template <class S>
void save_checkpoint(const std::string& path, const Ppo<S>& ppo, std::string_view user_blob) {
  const ActorCritic<S>& ac = ppo.policy();
  std::array<Writer, kNumSections> sec;
  const std::vector<int32_t> shape = shape_of(ppo);
  sec[0].put(uint32_t(shape.size()));
  sec[0].put_array(shape.data(), shape.size());
  sec[1].put_array(ac.params().data() + ac.actor_offset(), size_t(ac.actor_size()));
  sec[2].put_array(ac.params().data() + ac.critic_offset(), size_t(ac.critic_size()));
  sec[3].put_array(ac.std(), size_t(ac.num_actions()));
  sec[4].put(int64_t(ppo.optimizer().step_count()));
  sec[4].put(uint64_t(ppo.optimizer().size()));
  sec[4].put_array(ppo.optimizer().m().data(), size_t(ppo.optimizer().size()));
  sec[4].put_array(ppo.optimizer().v().data(), size_t(ppo.optimizer().size()));
  put_normalizer(sec[5], ppo.obs_normalizer());
  put_normalizer(sec[5], ppo.critic_obs_normalizer());
  sec[6].put(double(ppo.learning_rate()));
  sec[6].put(int64_t(ppo.iteration()));
  sec[7].out.assign(user_blob.data(), user_blob.size());

  Writer file;
  file.put_array(kMagic, 8);
  file.put(kCheckpointVersion);
  file.put(kNumSections);
  file.put(crc32(file.out.data(), file.out.size()));
  for (uint32_t i = 0; i < kNumSections; ++i) {
    const std::string name = kSections[i];
    file.put(uint32_t(name.size()));
    file.out += name;
    file.put(uint64_t(sec[i].out.size()));
    file.out += sec[i].out;
    file.put(crc32(sec[i].out.data(), sec[i].out.size(), crc32(name.data(), name.size())));
  }
  write_file_atomically(path, file.out);
}

template <class S>
std::string load_checkpoint(const std::string& path, Ppo<S>& ppo) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("checkpoint " + path + ": cannot open: " + std::strerror(errno));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t pos = 0;
  auto need = [&](size_t n, const std::string& where) {
    if (pos + n > bytes.size())
      throw std::runtime_error("checkpoint " + path + ": truncated in section '" + where + "' (needs " +
                               std::to_string(n) + " bytes at offset " + std::to_string(pos) + ", the file has " +
                               std::to_string(bytes.size()) + ")");
  };
  auto header_fail = [&](const std::string& what) {
    throw std::runtime_error("checkpoint " + path + ": section 'header': " + what);
  };
  need(20, "header");
  if (std::memcmp(bytes.data(), kMagic, 8) != 0) header_fail("bad magic, not a Herd PPO checkpoint");
  uint32_t version, count, crc;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&count, bytes.data() + 12, 4);
  std::memcpy(&crc, bytes.data() + 16, 4);
  if (crc != crc32(bytes.data(), 16)) header_fail("checksum mismatch");
  if (version != kCheckpointVersion)
    header_fail("version " + std::to_string(version) + ", this build reads " + std::to_string(kCheckpointVersion));
  if (count != kNumSections) header_fail(std::to_string(count) + " sections, expected " + std::to_string(kNumSections));
  pos = 20;

  // read and check every section before touching ppo
  std::array<std::string, kNumSections> payload;
  for (uint32_t i = 0; i < kNumSections; ++i) {
    const std::string expected = kSections[i];
    need(4, expected);
    uint32_t name_len;
    std::memcpy(&name_len, bytes.data() + pos, 4);
    pos += 4;
    if (name_len != expected.size())
      throw std::runtime_error("checkpoint " + path + ": section '" + expected + "': name length " +
                               std::to_string(name_len) + " (corrupt)");
    need(name_len + 8, expected);
    const std::string name = bytes.substr(pos, name_len);
    pos += name_len;
    uint64_t size;
    std::memcpy(&size, bytes.data() + pos, 8);
    pos += 8;
    if (size > bytes.size())  // a corrupt or truncated size: more than the whole file
      throw std::runtime_error("checkpoint " + path + ": truncated in section '" + expected + "' (payload of " +
                               std::to_string(size) + " bytes, the file has " + std::to_string(bytes.size()) + ")");
    need(size_t(size) + 4, expected);
    payload[i] = bytes.substr(pos, size_t(size));
    pos += size_t(size);
    std::memcpy(&crc, bytes.data() + pos, 4);
    pos += 4;
    const uint32_t computed = crc32(payload[i].data(), payload[i].size(), crc32(name.data(), name.size()));
    if (name != expected || crc != computed)
      throw std::runtime_error("checkpoint " + path + ": section '" + expected + "': checksum mismatch (corrupt)");
  }
  if (pos != bytes.size())
    throw std::runtime_error("checkpoint " + path + ": " + std::to_string(bytes.size() - pos) +
                             " trailing bytes after section 'user'");

  // shape: the networks and sizes must be those of this run
  {
    Reader r{path, "shape", payload[0]};
    const uint32_t n = r.get<uint32_t>();
    if (n > 4096) r.fail("implausible length " + std::to_string(n));
    std::vector<int32_t> file_shape(n);
    r.get_array(file_shape.data(), n);
    r.finish();
    const std::vector<int32_t> mine = shape_of(ppo);
    if (file_shape != mine)
      r.fail("the file holds {" + describe_shape(file_shape) + "}, this run has {" + describe_shape(mine) + "}");
  }
  ActorCritic<S>& ac = ppo.policy();
  VecX<S> params(ac.params().size());
  {
    Reader r{path, "actor", payload[1]};
    r.get_array(params.data() + ac.actor_offset(), size_t(ac.actor_size()));
    r.finish();
  }
  {
    Reader r{path, "critic", payload[2]};
    r.get_array(params.data() + ac.critic_offset(), size_t(ac.critic_size()));
    r.finish();
  }
  {
    Reader r{path, "std", payload[3]};
    r.get_array(params.data() + ac.std_offset(), size_t(ac.num_actions()));
    r.finish();
  }
  int64_t adam_step;
  VecX<S> m, v;
  {
    Reader r{path, "optimizer", payload[4]};
    adam_step = r.get<int64_t>();
    const uint64_t n = r.get<uint64_t>();
    if (n != uint64_t(ppo.optimizer().size()))
      r.fail(std::to_string(n) + " moments, this run has " + std::to_string(ppo.optimizer().size()) + " parameters");
    if (adam_step < 0) r.fail("negative step count " + std::to_string(adam_step));
    m.resize(Eigen::Index(n));
    v.resize(Eigen::Index(n));
    r.get_array(m.data(), size_t(n));
    r.get_array(v.data(), size_t(n));
    r.finish();
  }
  SavedNormalizer obs_meta, critic_meta;
  VecX<S> obs_mean, obs_var, critic_mean, critic_var;
  {
    Reader r{path, "normalizer", payload[5]};
    get_normalizer(r, ppo.obs_normalizer(), obs_meta, obs_mean, obs_var, "observation");
    get_normalizer(r, ppo.critic_obs_normalizer(), critic_meta, critic_mean, critic_var, "critic observation");
    r.finish();
    for (Eigen::Index i = 0; i < obs_var.size(); ++i)
      if (!(obs_var[i] >= S(0))) r.fail("observation variance " + std::to_string(i) + " is negative or NaN");
    for (Eigen::Index i = 0; i < critic_var.size(); ++i)
      if (!(critic_var[i] >= S(0))) r.fail("critic observation variance " + std::to_string(i) + " is negative or NaN");
  }
  double lr;
  int64_t iteration;
  {
    Reader r{path, "schedule", payload[6]};
    lr = r.get<double>();
    iteration = r.get<int64_t>();
    r.finish();
    if (!(lr > 0) || !std::isfinite(lr)) r.fail("learning rate " + std::to_string(lr) + " is not a finite number > 0");
    if (iteration < 0) r.fail("negative iteration " + std::to_string(iteration));
  }

  // everything checked: apply
  ac.params() = params;
  ppo.optimizer().set_state(adam_step, m, v);
  if (obs_meta.present) ppo.obs_normalizer()->set_state(obs_meta.count, obs_mean, obs_var);
  if (critic_meta.present) ppo.critic_obs_normalizer()->set_state(critic_meta.count, critic_mean, critic_var);
  ppo.set_learning_rate(lr);
  ppo.set_iteration(iteration);
  return payload[7];
}

template void save_checkpoint(const std::string&, const Ppo<float>&, std::string_view);
template void save_checkpoint(const std::string&, const Ppo<double>&, std::string_view);
template std::string load_checkpoint(const std::string&, Ppo<float>&);
template std::string load_checkpoint(const std::string&, Ppo<double>&);

}  // namespace rl
