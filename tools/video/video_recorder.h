// An MP4 of one robot from its states: the offscreen OpenGL context, the MuJoCo scene and the
// encoder together, one frame per add() (herd play --video, herd rollout --video).
#pragma once
#include <string>

#include "tools/video/mp4_writer.h"
#include "tools/video/offscreen_gl.h"
#include "tools/video/scene_renderer.h"

namespace tools {

class VideoRecorder {
 public:
  // checks the options and starts ffmpeg before the context and the scene are made (a missing
  // program fails first); field is kept by reference
  VideoRecorder(const sim::Model& m, const sim::Heightfield& field, const std::string& path, double fps,
                const RenderOptions& o, const std::string& title);

  void add(const RenderFrame& f);
  // waits for the file; throws std::runtime_error when ffmpeg failed
  void finish() { writer_.finish(); }
  int frames() const { return writer_.frames(); }
  const std::string& path() const { return writer_.path(); }
  const std::string& encoder() const { return writer_.encoder(); }
  std::string gl_description() const { return gl_.description(); }

 private:
  static const RenderOptions& checked(const RenderOptions& o);

  Mp4Writer writer_;
  OffscreenGl gl_;
  SceneRenderer scene_;
};

}  // namespace tools
