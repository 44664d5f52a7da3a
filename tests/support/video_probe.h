// Test helpers for MP4 files: ffprobe's frame count and size, one frame as PNG through ffmpeg, the
// PNG's pixels through libpng, and pixel statistics.
#pragma once
#include <png.h>

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/herd_run.h"

namespace test_support {

// ffmpeg and ffprobe can run (Debian package ffmpeg)
inline bool have_ffmpeg() {
  return shell("ffmpeg -hide_banner -version >/dev/null 2>&1 && ffprobe -hide_banner -version >/dev/null 2>&1").status == 0;
}

struct VideoInfo {
  std::string codec;
  int width = 0, height = 0, frames = -1;  // frames: decoded and counted by ffprobe
};

inline VideoInfo probe_video(const std::string& path) {
  const HerdRun r = shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                          "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" + path + "' 2>&1");
  VideoInfo v;
  std::istringstream in(r.out);
  std::string item;
  std::vector<std::string> items;
  while (std::getline(in, item, ',')) items.push_back(item);
  if (r.status != 0 || items.size() != 4) return v;
  v.codec = items[0];
  v.width = std::stoi(items[1]);
  v.height = std::stoi(items[2]);
  v.frames = std::stoi(items[3]);
  return v;
}

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // top row first
  const std::uint8_t* at(int x, int y) const { return rgb.data() + 3 * (std::size_t(y) * width + x); }
};

// frame n (0-based) of the video, decoded by ffmpeg into a PNG and read with libpng; empty on failure
inline Image video_frame(const std::string& video, int n, const std::string& png) {
  Image img;
  const HerdRun r = shell("ffmpeg -v error -y -i '" + video + "' -vf 'select=eq(n\\," + std::to_string(n) +
                          ")' -frames:v 1 '" + png + "' 2>&1");
  if (r.status != 0) return img;
  png_image p{};
  p.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&p, png.c_str())) return img;
  p.format = PNG_FORMAT_RGB;
  img.width = int(p.width);
  img.height = int(p.height);
  img.rgb.resize(PNG_IMAGE_SIZE(p));
  if (!png_image_finish_read(&p, nullptr, img.rgb.data(), 0, nullptr)) return Image{};
  return img;
}

// variance of the grey level over the whole image
inline double grey_variance(const Image& img) {
  double s = 0, s2 = 0;
  const std::size_t n = std::size_t(img.width) * img.height;
  for (std::size_t k = 0; k < n; ++k) {
    const double g = (img.rgb[3 * k] + img.rgb[3 * k + 1] + img.rgb[3 * k + 2]) / 3.0;
    s += g, s2 += g * g;
  }
  return n ? s2 / n - (s / n) * (s / n) : 0.0;
}

// pixels of ANYmal's red base (Herd's render colour 0.78 0.16 0.14, lit) in [x0, x1) x [y0, y1)
inline int red_pixels(const Image& img, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* c = img.at(x, y);
      n += c[0] > 110 && c[0] > 2 * c[1] && c[0] > 2 * c[2];
    }
  return n;
}

}  // namespace test_support
