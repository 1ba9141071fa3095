// When is the sim thread's next sample due? The real-time sim pushes one sample per step on a
// fixed wall-clock period; the publisher that knows the period can sleep until just before the
// next push and busy-wait across it, instead of sleeping until the push wakes it. A futex
// wake-up costs 10-15 us on the machines we measured, which was a quarter of the step ->
// subscriber latency (docs/dds.md, "Latency").
#pragma once

#include <algorithm>
#include <chrono>
#include <optional>

namespace sightline::net {

class ArrivalPredictor {
 public:
  using Clock = std::chrono::steady_clock;
  struct Window {
    Clock::time_point begin, end;  // spin from begin to end at most
  };

  // Periods outside [kMinPeriod, kMaxPeriod] are not predicted (faster: the publisher rarely
  // sleeps anyway; slower or irregular: paused, stepping, slow motion).
  static constexpr std::chrono::microseconds kMinPeriod{200}, kMaxPeriod{50'000};
  // Spin at most this long before and after the predicted push, and never more than 1/20 of
  // the period on either side (so spinning costs at most 10 % of a core).
  static constexpr std::chrono::microseconds kLead{25}, kLag{40};
  static constexpr int kWarm = 8;  // regular intervals seen before the first prediction

  // The publisher found new samples at `t`.
  void arrived(Clock::time_point t) {
    if (last_) {
      const auto gap = t - *last_;
      if (gap < kMinPeriod || gap > kMaxPeriod) {
        regular_ = 0;  // faster than we predict (high --speed), or a pause: start over
      } else if (regular_ == 0) {
        period_ = gap;
        regular_ = 1;
      } else {
        // Exponential average, 1/8 weight: follows a speed change within ~20 steps.
        period_ += (gap - period_) / 8;
        regular_ = std::min(regular_ + 1, kWarm);
      }
    }
    last_ = t;
  }

  // The window to spin in for the next push, or nullopt when the period is not known.
  std::optional<Window> next_window() const {
    if (!last_ || regular_ < kWarm) return std::nullopt;
    const Clock::duration side = period_ / 20;
    const Clock::time_point due = *last_ + period_;
    return Window{due - std::min<Clock::duration>(kLead, side), due + std::min<Clock::duration>(kLag, side)};
  }

  Clock::duration period() const { return period_; }

 private:
  std::optional<Clock::time_point> last_;
  Clock::duration period_{0};
  int regular_ = 0;
};

}  // namespace sightline::net
