#include "app/gui/trail.hpp"

#include <algorithm>

namespace sightline::gui {

void Trail::push(double t, const Vec3& p, bool gap) {
  if (t < last_t_) clear();  // time went back: the vehicle was reset
  pending_gap_ = pending_gap_ || gap;
  if (last_t_ >= 0 && t - last_t_ < spacing_ - 1e-9) return;
  ring_[head_ % ring_.size()] = p.cast<float>();
  ring_breaks_[head_ % ring_.size()] = pending_gap_ && head_ > 0;
  pending_gap_ = false;
  ++head_;
  last_t_ = t;
}

void Trail::clear() {
  head_ = 0;
  last_t_ = -1;
  pending_gap_ = false;
}

std::span<const Vec3f> Trail::ordered() {
  ordered_.clear();
  ordered_breaks_.clear();
  const std::size_t n = std::min(head_, ring_.size());
  for (std::size_t i = head_ - n; i < head_; ++i) {
    ordered_.push_back(ring_[i % ring_.size()]);
    ordered_breaks_.push_back(ring_breaks_[i % ring_.size()]);
  }
  return ordered_;
}

}  // namespace sightline::gui
