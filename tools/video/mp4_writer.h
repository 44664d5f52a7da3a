// RGB24 frames piped into Debian's ffmpeg (spawned without a shell) and encoded as an MP4: H.264
// through libx264 (yuv420p, CRF 23, preset veryfast) where this ffmpeg has it, else MPEG-4 part 2.
// ffmpeg's messages go to <path>.log, removed when the file is written, named in the error if not.
#pragma once
#include <csignal>
#include <cstdint>
#include <string>
#include <vector>

namespace tools {

// the encoder ffmpeg will use: "libx264" or "mpeg4"; throws std::runtime_error when ffmpeg cannot
// be run (naming the Debian package)
std::string mp4_encoder();

// runs argv (argv[0] looked up in PATH) with stdout and stderr captured; returns its exit status
// (-1 when it could not start or was killed) and sets *out
int run_program(const std::vector<std::string>& argv, std::string* out);

class Mp4Writer {
 public:
  // creates the parent folder and starts ffmpeg writing `path`; throws std::invalid_argument on a bad
  // size or rate, std::runtime_error when ffmpeg cannot start
  Mp4Writer(const std::string& path, int width, int height, double fps);
  ~Mp4Writer();  // without finish(): stops ffmpeg and removes the partial file and its log
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // one frame, width x height x 3 bytes; bottom_up: rows bottom first (OpenGL's readout)
  void write(const std::uint8_t* rgb, bool bottom_up);
  // closes the pipe, waits for ffmpeg; throws std::runtime_error with its exit status and last
  // message when it failed
  void finish();

  const std::string& path() const { return path_; }
  const std::string& encoder() const { return encoder_; }
  int frames() const { return frames_; }

 private:
  [[noreturn]] void fail(const std::string& what);
  int close_and_wait();  // ffmpeg's exit status

  std::string path_, log_, encoder_;
  int width_ = 0, height_ = 0, frames_ = 0;
  int fd_ = -1;    // the pipe into ffmpeg's stdin
  int pid_ = -1;   // ffmpeg, until waited for
  bool pipe_signal_saved_ = false;
  struct sigaction old_pipe_{};
  std::vector<std::uint8_t> flipped_;
};

}  // namespace tools
