#include "app/gui/history.hpp"

#include <algorithm>
#include <cmath>

namespace sightline::gui {

History::History(std::size_t capacity, double span)
    : t_(std::max<std::size_t>(capacity, 2)), min_interval_(span / double(t_.size())) {
  for (auto& c : ch_) c.assign(t_.size(), 0.0f);
  gap_.assign(t_.size(), 0);
}

void History::push(const Sample& s, bool gap) {
  pending_gap_ = pending_gap_ || gap;
  if (size_ > 0 && s.t - last_time() < min_interval_ * (1 - 1e-9)) return;  // finer than the span allows
  std::size_t k;
  if (size_ < t_.size()) {
    k = slot(size_);
    ++size_;
  } else {
    k = start_;
    start_ = (start_ + 1) % t_.size();
  }
  t_[k] = s.t;
  gap_[k] = size_ > 1 && pending_gap_;  // (the oldest point has nothing before it to join)
  pending_gap_ = false;
  const Vec3 wind = s.disturbance.at(s.t);
  const float v[kChannelCount] = {float(s.m.e_pt),   float(s.m.e_z),       float(s.m.mu_z),
                                  float(s.m.mu_yaw), float(s.m.mu_pitch),  float(s.u.f),
                                  float(s.u.tau.x()), float(s.u.tau.y()), float(s.u.tau.z()), float(std::abs(s.m.s3)),
                                  float(s.m.rho),    float(wind.x()),      float(wind.y()),
                                  float(wind.z()),   float(s.wind_estimate.x()), float(s.wind_estimate.y()),
                                  float(s.wind_estimate.z()), float(s.rotor_thrust(0)), float(s.rotor_thrust(1)),
                                  float(s.rotor_thrust(2)), float(s.rotor_thrust(3))};
  for (int c = 0; c < kChannelCount; ++c) ch_[std::size_t(c)][k] = v[c];
}

void History::clear() {
  start_ = size_ = 0;
  pending_gap_ = false;
}

std::size_t History::lower_bound(double t) const {
  std::size_t lo = 0, hi = size_;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (time(mid) < t)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

}  // namespace sightline::gui
