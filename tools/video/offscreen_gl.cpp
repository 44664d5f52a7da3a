#include "tools/video/offscreen_gl.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <stdexcept>

namespace tools {

namespace {

[[noreturn]] void fail(const char* call) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", unsigned(eglGetError()));
  throw std::runtime_error(std::string("offscreen OpenGL: ") + call + " failed (EGL error " + code +
                           "); rendering needs Mesa's EGL (Debian libegl1, libegl-mesa0, libgl1-mesa-dri)");
}

}  // namespace

OffscreenGl::OffscreenGl() {
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) fail("eglGetProcAddress(eglGetPlatformDisplayEXT)");
  EGLDisplay dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) fail("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) fail("eglInitialize");
  display_ = dpy;
  // MuJoCo 2.2 draws with the compatibility profile (fixed function, display lists)
  const EGLint attrs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                          EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n = 0;
  if (!eglChooseConfig(dpy, attrs, &config, 1, &n) || n < 1) {
    eglTerminate(dpy);
    fail("eglChooseConfig(pbuffer, OpenGL, RGBA8, depth 24)");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    eglTerminate(dpy);
    fail("eglBindAPI(EGL_OPENGL_API)");
  }
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, nullptr);
  if (ctx == EGL_NO_CONTEXT) {
    eglTerminate(dpy);
    fail("eglCreateContext");
  }
  // surfaceless: no default framebuffer at all (EGL_KHR_surfaceless_context)
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    eglDestroyContext(dpy, ctx);
    eglTerminate(dpy);
    fail("eglMakeCurrent(no surface)");
  }
  context_ = ctx;
}

OffscreenGl::~OffscreenGl() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

std::string OffscreenGl::description() const {
  using GetString = const unsigned char* (*)(unsigned);
  auto get = reinterpret_cast<GetString>(eglGetProcAddress("glGetString"));
  if (!get) return "unknown";
  auto str = [&](unsigned name) {
    const unsigned char* s = get(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(0x1F00) + ", " + str(0x1F01) + ", " + str(0x1F02);  // GL_VENDOR, GL_RENDERER, GL_VERSION
}

}  // namespace tools
