#include "core/vehicle/estimate.hpp"

#include <cmath>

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

namespace {

// Marsaglia and Tsang's tables for 128 strips of equal area v under exp(-x^2 / 2), the base
// strip reaching to r.
struct ZigguratTables {
  static constexpr double r = 3.442619855899, v = 9.91256303526217e-3;
  std::uint32_t k[128];  // |hz| < k[i]: inside strip i's rectangle
  double w[128], f[128];
  ZigguratTables() {
    const double m = 2147483648.0;  // 2^31
    double d = r, t = d;
    const double q = v / std::exp(-0.5 * d * d);
    k[0] = std::uint32_t(d / q * m);
    k[1] = 0;
    w[0] = q / m;
    w[127] = d / m;
    f[0] = 1.0;
    f[127] = std::exp(-0.5 * d * d);
    for (int i = 126; i >= 1; --i) {
      d = std::sqrt(-2.0 * std::log(v / d + std::exp(-0.5 * d * d)));
      k[i + 1] = std::uint32_t(d / t * m);
      t = d;
      f[i] = std::exp(-0.5 * d * d);
      w[i] = d / m;
    }
  }
};
const ZigguratTables kZiggurat;

std::uint32_t magnitude(std::int32_t hz) { return std::uint32_t(hz < 0 ? -std::int64_t(hz) : std::int64_t(hz)); }

}  // namespace

double NormalStream::uniform() { return (double(bits() >> 11) + 0.5) * 0x1p-53; }

double NormalStream::next() {
  std::uint32_t u;
  if (have_spare_) {
    u = spare_;
    have_spare_ = false;
  } else {
    const std::uint64_t b = bits();
    u = std::uint32_t(b);
    spare_ = std::uint32_t(b >> 32);
    have_spare_ = true;
  }
  const auto hz = std::int32_t(u);
  const unsigned strip = u & 127u;
  if (magnitude(hz) < kZiggurat.k[strip]) return hz * kZiggurat.w[strip];
  return tail_or_wedge(hz, strip);
}

double NormalStream::tail_or_wedge(std::int32_t hz, unsigned strip) {
  const ZigguratTables& z = kZiggurat;
  for (;;) {
    const double x = hz * z.w[strip];
    if (strip == 0) {  // the tail beyond r (Marsaglia 1964)
      double tx, ty;
      do {
        tx = -std::log(uniform()) / ZigguratTables::r;
        ty = -std::log(uniform());
      } while (ty + ty < tx * tx);
      return hz > 0 ? ZigguratTables::r + tx : -ZigguratTables::r - tx;
    }
    if (z.f[strip] + uniform() * (z.f[strip - 1] - z.f[strip]) < std::exp(-0.5 * x * x)) return x;
    const auto u = std::uint32_t(bits());
    hz = std::int32_t(u);
    strip = u & 127u;
    if (magnitude(hz) < z.k[strip]) return hz * z.w[strip];
  }
}

NormalStream step_stream(std::uint64_t seed, std::uint64_t step, int quantity) {
  return NormalStream(splitmix64(splitmix64(seed) + 4 * step + std::uint64_t(quantity)));
}

namespace {

Vec3 normals(std::uint64_t seed, std::uint64_t step, int quantity) {
  NormalStream n = step_stream(seed, step, quantity);
  const double a = n.next(), b = n.next();
  return {a, b, n.next()};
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
