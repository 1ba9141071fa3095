// The vehicle's recent path for the 3D view: a fixed ring of positions, one every `spacing`
// seconds of sim time, oldest first when read. Memory is fixed at construction.
#pragma once

#include <span>
#include <vector>

#include "app/gui/camera.hpp"
#include "core/sample.hpp"

namespace sightline::gui {

class Trail {
 public:
  explicit Trail(std::size_t points = 600, double spacing = 0.02) : ring_(points), spacing_(spacing) {}

  void push(const Sample& s);  // keeps s.x.p if `spacing` has passed since the last kept one;
                               // a time before the last kept one (a reset) starts a new trail
  void clear();
  std::span<const Vec3f> ordered();  // oldest first (valid until the next push/clear)

 private:
  std::vector<Vec3f> ring_;
  std::vector<Vec3f> ordered_;
  std::size_t head_ = 0;
  double spacing_;
  double last_t_ = -1;
};

}  // namespace sightline::gui
