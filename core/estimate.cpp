#include "core/estimate.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace sightline {

std::optional<std::string> estimate_problem(const EstimateModel& e, double dt) {
  for (const auto& [key, v] : {std::pair{"position_noise", e.position_noise}, {"velocity_noise", e.velocity_noise},
                               {"attitude_noise", e.attitude_noise}, {"rate_noise", e.rate_noise}})
    if (!std::isfinite(v) || v < 0)
      return fmt::format("estimate.{}: must be a finite standard deviation >= 0, got {}", key, v);
  if (e.attitude_noise > 0.5)
    return fmt::format("estimate.attitude_noise: {} rad is not a small rotation (at most 0.5)", e.attitude_noise);
  if (!e.gyro_bias.allFinite())
    return fmt::format("estimate.gyro_bias: must be finite, got [{}, {}, {}]", e.gyro_bias.x(), e.gyro_bias.y(),
                       e.gyro_bias.z());
  if (!std::isfinite(e.delay) || e.delay < 0)
    return fmt::format("estimate.delay: must be >= 0 s, got {}", e.delay);
  const double n = e.delay / dt;
  if (std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n))
    return fmt::format("estimate.delay: {} s is not a whole number of steps dt = {} s (it is {} steps)", e.delay, dt, n);
  if (n > double(kMaxDelaySteps))
    return fmt::format("estimate.delay: {} s is {} steps, more than {}", e.delay, std::llround(n), kMaxDelaySteps);
  return std::nullopt;
}

long delay_steps(const EstimateModel& e, double dt) { return long(std::llround(e.delay / dt)); }

std::pair<double, double> gaussian_pair(std::uint64_t seed, std::uint64_t index) {
  // Two uniforms on (0, 1] from consecutive counters of the seed's stream.
  const std::uint64_t base = splitmix64(seed) + 2 * index;
  const double u1 = double((splitmix64(base) >> 11) + 1) * 0x1p-53;
  const double u2 = double(splitmix64(base + 1) >> 11) * 0x1p-53;
  const double r = std::sqrt(-2.0 * std::log(u1)), a = 2.0 * std::numbers::pi * u2;
  return {r * std::cos(a), r * std::sin(a)};
}

namespace {

// Three normals of step `step`, group `g` (position, velocity, attitude, rate): two pairs of
// the stream each, so one group's draw does not depend on which others are on.
Vec3 normals(std::uint64_t seed, std::uint64_t step, int g) {
  const auto [a, b] = gaussian_pair(seed, 8 * step + 2 * std::uint64_t(g));
  const auto c = gaussian_pair(seed, 8 * step + 2 * std::uint64_t(g) + 1).first;
  return {a, b, c};
}

}  // namespace

MeasurementError draw_error(const EstimateModel& e, std::uint64_t step) {
  MeasurementError n;
  if (e.position_noise > 0) n.p = e.position_noise * normals(e.seed, step, 0);
  if (e.velocity_noise > 0) n.v = e.velocity_noise * normals(e.seed, step, 1);
  if (e.attitude_noise > 0) {
    const Vec3 dtheta = e.attitude_noise * normals(e.seed, step, 2);
    const double angle = dtheta.norm();
    if (angle > 0) n.q = Quat(Eigen::AngleAxisd(angle, dtheta / angle));
  }
  n.omega = e.gyro_bias;
  if (e.rate_noise > 0) n.omega += e.rate_noise * normals(e.seed, step, 3);
  return n;
}

State apply_error(const State& x, const MeasurementError& n) {
  return {x.p + n.p, x.v + n.v, (x.q * n.q).normalized(), x.omega + n.omega};
}

void DelayLine::reset(const State& x0, long delay_steps) {
  delay_ = delay_steps;
  ring_.assign(std::size_t(delay_steps + 1), x0);
  head_ = 0;
}

void DelayLine::push(const State& x) {
  if (delay_ == 0) return;
  head_ = (head_ + 1) % ring_.size();
  ring_[head_] = x;
}

State DelayLine::at(double fraction) const {
  const State& a = back(delay_);
  if (fraction == 0.0) return a;
  const State& b = back(delay_ - 1);
  const double w = fraction;
  State x;
  x.p = a.p + w * (b.p - a.p);
  x.v = a.v + w * (b.v - a.v);
  x.omega = a.omega + w * (b.omega - a.omega);
  // The shorter way round (q and -q are one attitude).
  const Eigen::Vector4d qa = a.q.coeffs(), qb = a.q.dot(b.q) < 0 ? Eigen::Vector4d(-b.q.coeffs()) : b.q.coeffs();
  x.q.coeffs() = qa + w * (qb - qa);
  x.q.normalize();
  return x;
}

}  // namespace sightline
