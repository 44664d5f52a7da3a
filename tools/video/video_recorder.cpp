#include "tools/video/video_recorder.h"

namespace tools {

const RenderOptions& VideoRecorder::checked(const RenderOptions& o) {
  check_render_options(o);
  return o;
}

VideoRecorder::VideoRecorder(const sim::Model& m, const sim::Heightfield& field, const std::string& path, double fps,
                             const RenderOptions& o, const std::string& title)
    : writer_(path, checked(o).width, o.height, fps), gl_(), scene_(m, field, o, title) {}

void VideoRecorder::add(const RenderFrame& f) { writer_.write(scene_.render(f).data(), true); }

}  // namespace tools
