// An OpenGL context with no window and no GPU needed: EGL on Mesa's surfaceless platform (its
// software rasterizer, llvmpipe, where no GPU is present), current on the constructing thread.
// MuJoCo's renderer draws into its own offscreen framebuffer inside it (mjFB_OFFSCREEN).
#pragma once
#include <string>

namespace tools {

class OffscreenGl {
 public:
  // throws std::runtime_error naming the EGL call that failed and its error code
  OffscreenGl();
  ~OffscreenGl();
  OffscreenGl(const OffscreenGl&) = delete;
  OffscreenGl& operator=(const OffscreenGl&) = delete;

  // GL_VENDOR, GL_RENDERER and GL_VERSION of the current context, e.g. "Mesa, llvmpipe (LLVM 15.0.6,
  // 256 bits), 4.5 (Compatibility Profile) Mesa 22.3.6"
  std::string description() const;

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
};

}  // namespace tools
