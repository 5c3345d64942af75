// The OpenGL side of the renderer in one RAII object: an OSMesa (software) context with its
// colour buffer, made current, and the MuJoCo mjrContext built on it, set to render into
// MuJoCo's offscreen framebuffer. Destroying it frees both, in the right order.
//
// MuJoCo's GL loader takes the functions of the current context (it finds
// OSMesaGetProcAddress in the process; libOSMesa is linked, not EGL), so the OSMesa context
// must be current before mjr_makeContext: create() does exactly that. One instance per
// thread (OSMesa contexts are current per thread); not copyable.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

namespace dualhex::render {

class OffscreenGl {
 public:
  // m->vis.global.offwidth/offheight must be >= width/height and m->vis.quality set as wanted
  // (MSAA samples, shadow map size) before this call. fontscale: mjtFontScale.
  // nullptr and *error if the context or the offscreen buffer cannot be made.
  static std::unique_ptr<OffscreenGl> create(const mjModel* m, int width, int height, int fontscale,
                                             std::string* error);
  ~OffscreenGl();
  OffscreenGl(const OffscreenGl&) = delete;
  OffscreenGl& operator=(const OffscreenGl&) = delete;

  const mjrContext* context() const { return &con_; }
  mjrContext* context() { return &con_; }
  mjrRect viewport() const { return mjrRect{0, 0, width_, height_}; }
  int width() const { return width_; }
  int height() const { return height_; }

  // Reads the rendered image as RGB, rows top to bottom (OpenGL's are bottom-up), into
  // *rgb (resized to width*height*3).
  void read_rgb_top_down(std::vector<unsigned char>* rgb);

 private:
  OffscreenGl() = default;
  OSMesaContext osmesa_ = nullptr;
  std::vector<unsigned char> osmesa_buffer_;  // the OSMesa "window"; MuJoCo draws offscreen
  mjrContext con_;
  bool con_made_ = false;
  int width_ = 0, height_ = 0;
  std::vector<unsigned char> bottom_up_;
};

}  // namespace dualhex::render
