#include "terrain/png.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace terrain {

namespace {

// piecewise-linear colour ramp over t in [0, 1]
void ramp(double t, double c[3]) {
  static const double stops[5][3] = {
      {0.17, 0.33, 0.72}, {0.20, 0.62, 0.32}, {0.93, 0.85, 0.35}, {0.60, 0.42, 0.25}, {0.97, 0.97, 0.97}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int k = std::min(int(t), 3);
  const double a = t - k;
  for (int i = 0; i < 3; ++i) c[i] = stops[k][i] + a * (stops[k + 1][i] - stops[k][i]);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

RgbImage render_field(const sim::Heightfield& f, int max_pixels, int min_pixels) {
  if (max_pixels < 2 || min_pixels < 1)
    throw std::invalid_argument("render_field: max_pixels must be >= 2 and min_pixels >= 1");
  // pixels along the longer side: one per vertex, within [min_pixels, max_pixels]
  const int n = std::clamp(std::max(f.nx(), f.ny()), std::min(min_pixels, max_pixels), max_pixels);
  const double px = std::max(f.size_x(), f.size_y()) / n;  // metres per pixel
  RgbImage img;
  img.width = std::max(1, int(std::lround(f.size_x() / px)));
  img.height = std::max(1, int(std::lround(f.size_y() / px)));
  img.rgb.resize(std::size_t(img.width) * img.height * 3);
  const double zmin = f.min_height(), span = std::max(double(f.max_height()) - zmin, 1e-9);
  // light direction: from the north-west, 45 degrees above the horizon
  const double l[3] = {-0.5, 0.5, std::sqrt(0.5)};
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c) {
      // pixel centre on the surface (row 0 = north edge)
      const double x = f.origin_x() + (c + 0.5) * f.size_x() / img.width;
      const double y = f.origin_y() + f.size_y() - (r + 0.5) * f.size_y() / img.height;
      double h, gx, gy;
      f.height_gradient(x, y, h, gx, gy);
      const double inv = 1.0 / std::sqrt(gx * gx + gy * gy + 1.0);
      const double shade = std::max(0.0, (-gx * l[0] - gy * l[1] + l[2]) * inv);
      double col[3];
      ramp((h - zmin) / span, col);
      std::uint8_t* p = img.rgb.data() + (std::size_t(r) * img.width + c) * 3;
      for (int k = 0; k < 3; ++k)
        p[k] = std::uint8_t(std::lround(255.0 * std::clamp(col[k] * (0.3 + 0.7 * shade), 0.0, 1.0)));
    }
  return img;
}

void write_png(const std::string& path, const RgbImage& img) {
  if (img.width <= 0 || img.height <= 0 || img.rgb.size() != std::size_t(img.width) * img.height * 3)
    throw std::invalid_argument("write_png: malformed image for '" + path + "'");
  std::unique_ptr<std::FILE, FileCloser> fp(std::fopen(path.c_str(), "wb"));
  if (!fp) throw std::runtime_error("write_png: cannot open '" + path + "' for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("write_png: libpng init failed for '" + path + "'");
  }
  std::vector<png_bytep> rows(img.height);
  for (int r = 0; r < img.height; ++r)
    rows[r] = const_cast<png_bytep>(img.rgb.data() + std::size_t(r) * img.width * 3);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("write_png: libpng failed writing '" + path + "'");
  }
  png_init_io(png, fp.get());
  png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(fp.get()) != 0) throw std::runtime_error("write_png: cannot write '" + path + "'");
}

RgbImage read_png(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> fp(std::fopen(path.c_str(), "rb"));
  if (!fp) throw std::runtime_error("read_png: cannot open '" + path + "'");
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, fp.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    throw std::runtime_error("read_png: '" + path + "' is not a PNG file");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error("read_png: libpng init failed for '" + path + "'");
  }
  RgbImage img;
  std::vector<png_bytep> rows;
  std::vector<std::uint8_t> buf;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("read_png: corrupt PNG '" + path + "'");
  }
  png_init_io(png, fp.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
  if (depth != 8 || (type != PNG_COLOR_TYPE_RGB && type != PNG_COLOR_TYPE_RGBA)) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("read_png: '" + path + "' is not 8-bit RGB or RGBA");
  }
  const int w = int(png_get_image_width(png, info)), h = int(png_get_image_height(png, info));
  const int ch = type == PNG_COLOR_TYPE_RGBA ? 4 : 3;
  buf.resize(std::size_t(w) * h * ch);
  rows.resize(h);
  for (int r = 0; r < h; ++r) rows[r] = buf.data() + std::size_t(r) * w * ch;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  img.width = w;
  img.height = h;
  img.rgb.resize(std::size_t(w) * h * 3);
  for (std::size_t p = 0; p < std::size_t(w) * h; ++p)
    for (int k = 0; k < 3; ++k) img.rgb[p * 3 + k] = buf[p * ch + k];
  return img;
}

}  // namespace terrain
