// The vehicle's recent path for the 3D view: a fixed ring of positions, one every `spacing`
// seconds of sim time, oldest first when read, with the holes where samples never arrived
// (drawn as holes, not as chords across the orbit). Memory is fixed at construction.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "app/gui/camera.hpp"
#include "core/run/sample.hpp"

namespace sightline::gui {

class Trail {
 public:
  explicit Trail(std::size_t points = 600, double spacing = 0.02)
      : ring_(points), ring_breaks_(points, 0), spacing_(spacing) {}

  // Keeps p if `spacing` has passed since the last kept one; a time before the last kept one
  // (a reset) starts a new trail. gap: samples are missing before this one.
  void push(double t, const Vec3& p, bool gap = false);
  void push(const Sample& s, bool gap = false) { push(s.t, s.x.p, gap); }
  void clear();
  std::span<const Vec3f> ordered();  // oldest first (valid until the next push/clear)
  // Aligned with ordered(): breaks()[i] != 0 where no segment joins point i - 1 to point i.
  std::span<const std::uint8_t> breaks() const { return ordered_breaks_; }

 private:
  std::vector<Vec3f> ring_;
  std::vector<std::uint8_t> ring_breaks_;
  std::vector<Vec3f> ordered_;
  std::vector<std::uint8_t> ordered_breaks_;
  bool pending_gap_ = false;
  std::size_t head_ = 0;
  double spacing_;
  double last_t_ = -1;
};

}  // namespace sightline::gui
