// What the law sees: the true state, delayed by a whole number of steps and corrupted by seeded
// Gaussian noise (a fresh draw every step, held over its RK4 stages) and a rate-gyro bias.
// With everything at zero the law sees the truth itself, bit for bit.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/vehicle/types.hpp"

namespace sightline {

struct EstimateModel {
  std::uint64_t seed = 1;
  double position_noise = 0.0;  // m, standard deviation per axis
  double velocity_noise = 0.0;  // m/s
  double attitude_noise = 0.0;  // rad, per axis of a small body-frame rotation
  double rate_noise = 0.0;      // rad/s
  Vec3 gyro_bias = Vec3::Zero();  // rad/s, added to the body rates
  double delay = 0.0;             // s, a whole number of steps

  bool noisy() const {
    return position_noise > 0 || velocity_noise > 0 || attitude_noise > 0 || rate_noise > 0 || !gyro_bias.isZero(0);
  }
  bool active() const { return noisy() || delay > 0; }
  bool operator==(const EstimateModel&) const = default;
};

// Names the key and the value: noise finite and >= 0, the delay a whole number of steps dt
// (at most kMaxDelaySteps).
std::optional<std::string> estimate_problem(const EstimateModel& e, double dt);
constexpr long kMaxDelaySteps = 100000;
long delay_steps(const EstimateModel& e, double dt);  // e.delay / dt, rounded

// splitmix64 (Steele, Lea, Flood 2014): the same seed gives the same numbers with any standard
// library, which std::normal_distribution does not promise.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Standard normals from a splitmix64 stream by Marsaglia and Tsang's ziggurat (J. Stat. Softw.
// 5(8), 2000; 128 strips): a table look-up and a compare for 98.8 % of the draws, where
// Box-Muller needs a log, a square root and a sine and cosine for every two (12 normals a step
// must stay a few per cent of a law's step; docs/laws.md, "What the law sees").
class NormalStream {
 public:
  explicit NormalStream(std::uint64_t key) : state_(key) {}
  double next();
  double uniform();  // (0, 1)

 private:
  std::uint64_t bits() { return splitmix64(state_++ * 0x9E3779B97F4A7C15ull); }
  double tail_or_wedge(std::int32_t hz, unsigned strip);
  std::uint64_t state_;
  std::uint32_t spare_ = 0;
  bool have_spare_ = false;
};

// The stream of one step's draws for one quantity (0 position, 1 velocity, 2 attitude, 3 rate):
// a pure function of (seed, step, quantity), so reset, pause and replay repeat it and one
// quantity's draw does not depend on which others are on.
NormalStream step_stream(std::uint64_t seed, std::uint64_t step, int quantity);

// One step's draw, bias included.
struct MeasurementError {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  Quat q = Quat::Identity();  // body-frame rotation: R_seen = R exp(hat(dtheta))
  Vec3 omega = Vec3::Zero();
};
MeasurementError draw_error(const EstimateModel& e, std::uint64_t step);
State apply_error(const State& x, const MeasurementError& n);

// The last delay + 1 true states; before the run had that many, the initial state.
class DelayLine {
 public:
  void reset(const State& x0, long delay_steps);
  void push(const State& x);  // the state after a step
  long delay() const { return delay_; }
  // The state delay steps before the newest, `fraction` (0..1) of a step later: the delayed
  // state at an RK4 stage (linear in p, v, Omega; normalised linear in q).
  State at(double fraction) const;

 private:
  const State& back(long k) const { return ring_[std::size_t((head_ + ring_.size() - std::size_t(k)) % ring_.size())]; }
  std::vector<State> ring_;
  std::size_t head_ = 0;  // the newest
  long delay_ = 0;
};

}  // namespace sightline
