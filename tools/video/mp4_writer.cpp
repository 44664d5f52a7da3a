#include "tools/video/mp4_writer.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace tools {

namespace {

const char* kFfmpegHint = "the ffmpeg program (Debian package ffmpeg; tools/herd.sh installs it)";

std::vector<char*> c_argv(const std::vector<std::string>& argv) {
  std::vector<char*> v;
  for (const std::string& a : argv) v.push_back(const_cast<char*>(a.c_str()));
  v.push_back(nullptr);
  return v;
}

int exit_status(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

}  // namespace

int run_program(const std::vector<std::string>& argv, std::string* out) {
  int pipefd[2];
  if (pipe(pipefd) != 0) return -1;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addclose(&fa, pipefd[0]);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 1);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 2);
  posix_spawn_file_actions_addclose(&fa, pipefd[1]);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  std::vector<char*> args = c_argv(argv);
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(pipefd[1]);
  if (rc != 0) {
    close(pipefd[0]);
    return -1;
  }
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = read(pipefd[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    text.append(buf, std::size_t(n));
  }
  close(pipefd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (out) *out = text;
  return exit_status(status);
}

std::string mp4_encoder() {
  std::string list;
  if (run_program({"ffmpeg", "-hide_banner", "-encoders"}, &list) != 0)
    throw std::runtime_error(std::string("video: cannot run ") + kFfmpegHint);
  std::istringstream in(list);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string flags, name;
    words >> flags >> name;
    if (name == "libx264" && !flags.empty() && flags[0] == 'V') return "libx264";
  }
  return "mpeg4";
}

Mp4Writer::Mp4Writer(const std::string& path, int width, int height, double fps)
    : path_(path), log_(path + ".log"), width_(width), height_(height) {
  if (width < 2 || height < 2 || width % 2 || height % 2)
    throw std::invalid_argument("video: frame size " + std::to_string(width) + "x" + std::to_string(height) +
                                " must be even (yuv420p)");
  if (!(fps > 0.0 && fps <= 1000.0)) throw std::invalid_argument("video: frame rate must be in (0, 1000] fps");
  if (path.empty()) throw std::invalid_argument("video: empty output path");
  encoder_ = mp4_encoder();
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec) throw std::runtime_error("video: cannot create folder " + parent.string() + ": " + ec.message());

  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::vector<std::string> argv = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24",
                                   "-s", std::to_string(width) + "x" + std::to_string(height), "-framerate", rate,
                                   "-i", "pipe:0", "-c:v", encoder_, "-pix_fmt", "yuv420p"};
  if (encoder_ == "libx264")
    argv.insert(argv.end(), {"-preset", "veryfast", "-crf", "23"});
  else
    argv.insert(argv.end(), {"-q:v", "4"});
  argv.insert(argv.end(), {"-movflags", "+faststart", "-f", "mp4", path});

  int pipefd[2];
  if (pipe(pipefd) != 0) throw std::runtime_error(std::string("video: pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[0], 0);
  posix_spawn_file_actions_addclose(&fa, pipefd[0]);
  posix_spawn_file_actions_addclose(&fa, pipefd[1]);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> args = c_argv(argv);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(pipefd[0]);
  if (rc != 0) {
    close(pipefd[1]);
    throw std::runtime_error(std::string("video: cannot start ") + kFfmpegHint + ": " + std::strerror(rc));
  }
  fcntl(pipefd[1], F_SETFD, FD_CLOEXEC);
  fd_ = pipefd[1];
  pid_ = pid;
  // a dying ffmpeg makes write() fail with EPIPE instead of killing this process
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  pipe_signal_saved_ = sigaction(SIGPIPE, &ignore, &old_pipe_) == 0;
}

Mp4Writer::~Mp4Writer() {
  if (pid_ <= 0) return;
  // not finished (an error on the way): no partial file is left behind
  close_and_wait();
  std::error_code ec;
  std::filesystem::remove(path_, ec);
  std::filesystem::remove(log_, ec);
}

int Mp4Writer::close_and_wait() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  int status = 0, rc = -1;
  if (pid_ > 0) {
    while ((rc = waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }
  if (pipe_signal_saved_) sigaction(SIGPIPE, &old_pipe_, nullptr);
  pipe_signal_saved_ = false;
  return rc < 0 ? -1 : exit_status(status);
}

void Mp4Writer::fail(const std::string& what) {
  const int st = close_and_wait();
  const std::string msg = last_line(log_);
  throw std::runtime_error("video: " + what + " (ffmpeg exit status " + std::to_string(st) + " writing " + path_ +
                           (msg.empty() ? "" : ": " + msg) + "; its messages are in " + log_ + ")");
}

void Mp4Writer::write(const std::uint8_t* rgb, bool bottom_up) {
  if (fd_ < 0) throw std::logic_error("video: write after finish");
  const std::size_t row = std::size_t(width_) * 3, size = row * height_;
  const std::uint8_t* src = rgb;
  if (bottom_up) {
    flipped_.resize(size);
    for (int y = 0; y < height_; ++y) std::memcpy(flipped_.data() + y * row, rgb + (height_ - 1 - y) * row, row);
    src = flipped_.data();
  }
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::write(fd_, src + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("ffmpeg stopped reading frames");
    done += std::size_t(n);
  }
  ++frames_;
}

void Mp4Writer::finish() {
  if (pid_ <= 0) throw std::logic_error("video: finish twice");
  const int st = close_and_wait();
  if (st != 0) {
    const std::string msg = last_line(log_);
    throw std::runtime_error("video: ffmpeg exit status " + std::to_string(st) + " writing " + path_ +
                             (msg.empty() ? "" : ": " + msg) + " (its messages are in " + log_ + ")");
  }
  std::error_code ec;
  std::filesystem::remove(log_, ec);
}

}  // namespace tools
