// The offscreen render target every frame goes through (headless and windowed alike): an RGBA8
// colour renderbuffer and a depth/stencil renderbuffer. No MSAA (DESIGN.md: 4x costs ~4x).
#pragma once

#include <cstdint>

#include "app/gui/image.hpp"

namespace sightline::gui {

class Framebuffer {
 public:
  Framebuffer(int width, int height);  // needs a current GL context; throws if incomplete
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  void resize(int width, int height);  // no-op if unchanged
  void bind() const;                   // as the draw and read framebuffer, viewport = whole
  Image read() const;                  // top row first, RGBA8
  void blit_to_default(int width, int height) const;  // windowed mode: copy to the window

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void allocate();
  void release();

  int width_, height_;
  std::uint32_t fbo_ = 0, color_ = 0, depth_ = 0;
};

}  // namespace sightline::gui
