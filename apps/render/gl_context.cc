#include "render/gl_context.h"

#include <cstring>
#include <exception>

namespace dualhex::render {

std::unique_ptr<OffscreenGl> OffscreenGl::create(const mjModel* m, int width, int height, int fontscale,
                                                 std::string* error) {
  std::unique_ptr<OffscreenGl> gl(new OffscreenGl());
  gl->width_ = width;
  gl->height_ = height;
  mjr_defaultContext(&gl->con_);
  // RGBA, 24-bit depth, 8-bit stencil (MuJoCo's shadows and reflections use the stencil).
  gl->osmesa_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl->osmesa_) {
    *error = "OSMesaCreateContextExt failed (is libosmesa6 installed?)";
    return nullptr;
  }
  gl->osmesa_buffer_.assign(static_cast<size_t>(width) * height * 4, 0);
  if (!OSMesaMakeCurrent(gl->osmesa_, gl->osmesa_buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    *error = "OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" + std::to_string(height) + " buffer";
    return nullptr;
  }
  try {
    mjr_makeContext(m, &gl->con_, fontscale);
    gl->con_made_ = true;
  } catch (const std::exception& e) {  // the runner's MuJoCo error handler throws
    *error = std::string("mjr_makeContext failed: ") + e.what();
    return nullptr;
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &gl->con_);
  if (gl->con_.currentBuffer != mjFB_OFFSCREEN) {
    *error = "the offscreen framebuffer is not available in this OpenGL context";
    return nullptr;
  }
  if (gl->con_.offWidth < width || gl->con_.offHeight < height) {
    *error = "offscreen buffer is " + std::to_string(gl->con_.offWidth) + "x" + std::to_string(gl->con_.offHeight) +
             ", smaller than the requested " + std::to_string(width) + "x" + std::to_string(height);
    return nullptr;
  }
  return gl;
}

OffscreenGl::~OffscreenGl() {
  if (con_made_) mjr_freeContext(&con_);  // needs the GL context still current
  if (osmesa_) OSMesaDestroyContext(osmesa_);
}

void OffscreenGl::read_rgb_top_down(std::vector<unsigned char>* rgb) {
  const size_t row = static_cast<size_t>(width_) * 3;
  bottom_up_.resize(row * height_);
  mjr_readPixels(bottom_up_.data(), nullptr, viewport(), &con_);
  rgb->resize(row * height_);
  for (int y = 0; y < height_; ++y)
    std::memcpy(rgb->data() + row * y, bottom_up_.data() + row * (height_ - 1 - y), row);
}

}  // namespace dualhex::render
