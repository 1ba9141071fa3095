#include "app/gui/trail.hpp"

#include <algorithm>

namespace sightline::gui {

void Trail::push(const Sample& s) {
  if (s.t < last_t_) clear();  // time went back: the vehicle was reset
  if (last_t_ >= 0 && s.t - last_t_ < spacing_ - 1e-9) return;
  ring_[head_ % ring_.size()] = s.x.p.cast<float>();
  ++head_;
  last_t_ = s.t;
}

void Trail::clear() {
  head_ = 0;
  last_t_ = -1;
}

std::span<const Vec3f> Trail::ordered() {
  ordered_.clear();
  const std::size_t n = std::min(head_, ring_.size());
  for (std::size_t i = head_ - n; i < head_; ++i) ordered_.push_back(ring_[i % ring_.size()]);
  return ordered_;
}

}  // namespace sightline::gui
