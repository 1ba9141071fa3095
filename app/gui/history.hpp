// Bounded plot history (DESIGN.md Sec. 4: 60 s at 1 kHz): a ring of the plotted channels as
// floats plus the sample times, oldest first by index. Memory is fixed at construction, and so
// is the span: samples closer than span/capacity to the last kept one are skipped, so the
// window holds `span` seconds at any dt (every sample at dt >= 1 ms with the defaults).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/run/sample.hpp"

namespace sightline::gui {

enum Channel : int {
  kEpt,      // pointing error |b1 + p_hat|
  kEz,       // altitude error |e3'p - z0|
  kMuZ,      // residuals
  kMuYaw,
  kMuPitch,
  kThrust,   // f
  kTau1,     // torques (tau1 = 0 under the paper's law)
  kTau2,
  kTau3,
  kS3,       // |e3'b3|
  kRho,      // rho
  kWindX,    // the true wind at the sample's time (the law does not see it)
  kWindY,
  kWindZ,
  kWindEstX, // the force the law believes acts (vnhc-station's estimate; 0 for the others)
  kWindEstY,
  kWindEstZ,
  kRotor1,   // the rotors' delivered thrusts
  kRotor2,
  kRotor3,
  kRotor4,
  kChannelCount
};

class History {
 public:
  explicit History(std::size_t capacity = 60000, double span = 60.0);

  // gap: samples are missing before this one (a hole, not a line, in the plots); kept for the
  // next point kept if this one is skipped.
  void push(const Sample& s, bool gap = false);
  void clear();

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return t_.size(); }
  // i in [0, size): 0 is the oldest kept sample.
  double time(std::size_t i) const { return t_[slot(i)]; }
  float value(int channel, std::size_t i) const { return ch_[std::size_t(channel)][slot(i)]; }
  bool gap_before(std::size_t i) const { return gap_[slot(i)] != 0; }  // samples missing before i
  double last_time() const { return size_ ? time(size_ - 1) : 0.0; }
  // First index whose time is >= t (size() if none).
  std::size_t lower_bound(double t) const;

 private:
  std::size_t slot(std::size_t i) const { return (start_ + i) % t_.size(); }

  std::vector<double> t_;
  std::array<std::vector<float>, kChannelCount> ch_;
  std::vector<std::uint8_t> gap_;
  std::size_t start_ = 0, size_ = 0;
  bool pending_gap_ = false;
  double min_interval_;
};

}  // namespace sightline::gui
