// Sample: everything one step says about the vehicle and the session that flies it. It is the
// one output of the sim thread: a CSV row, a DDS VehicleState, a plot point and the status line
// are all read from it, so a viewer (local or remote) shows the same truth.
#pragma once

#include <cstdint>
#include <string_view>

#include "core/vehicle/actuators.hpp"
#include "core/vehicle/estimate.hpp"
#include "core/laws/laws.hpp"
#include "core/laws/metrics.hpp"

namespace sightline {

// Why a sample was emitted. Consumers that log steps (CSV, plots) take Start and Step;
// Update only refreshes the status (a command applied while no step was taken, e.g. paused).
enum class SampleKind : std::uint8_t {
  Start,   // the initial state of a run (seq 0): at construction and after every reset
  Step,    // the state after one physics step
  Update,  // same state as the previous sample, settings or status changed
};

struct Sample {
  // The vehicle.
  std::uint64_t seq = 0;  // step index since the last reset
  double t = 0;           // sim time since the last reset [s]
  State x;
  Inputs u;  // what the law commands at x (the held input in sampled-data mode)
  Metrics m;
  std::uint32_t regularity = kRegular;  // RegularityFlag bits
  // The law's own state (LawSpec::state_size entries; zero for a law without one), the force it
  // believes acts on the vehicle [N] (0 without an observer) and where it is at a limit.
  LawState law_state = LawState::Zero();
  Vec3 wind_estimate = Vec3::Zero();
  std::uint32_t law_limits = kLawWithinLimits;  // LawLimitFlag bits
  // The rotors: each one's delivered thrust [N] (with ideal actuators, the exact allocation of
  // u, which may be negative) and whether the command was beyond them.
  Vec4 rotor_thrust = Vec4::Zero();
  bool saturated = false;
  // The state the law computed u from (the truth unless `estimate` adds noise or a delay).
  State seen;

  // The settings in force.
  LawKind law = LawKind::Vnhc;
  Gains gains;
  Task task;
  RegularityLimits limits;
  Disturbance disturbance;  // the wind in force (the law does not see it)
  std::string_view vehicle_preset = "paper";  // the last preset applied (a kVehiclePresets entry)
  VehicleParams vehicle;  // the truth
  Actuators actuators;
  EstimateModel estimate;
  double law_mass = 0;              // what the law believes [kg] (law_model, else the vehicle's)
  Vec3 law_inertia = Vec3::Zero();  // [kg m^2]

  // The session.
  SampleKind kind = SampleKind::Start;
  bool paused = false;
  double speed = 1.0;                 // real-time multiplier
  std::uint64_t last_command_id = 0;  // id of the last command applied (0: none yet)
  std::int64_t stamp_ns = 0;          // CLOCK_REALTIME when the sample was produced
  double real_time_factor = 0;        // sim time / clock time over the last ~0.5 s (0: unknown)
  double lateness_p99 = 0;            // s, step start vs its deadline, real-time steps only
  // Which vehicle, for a DDS client that hears several (net::RemoteVehicle::vehicle_of); 0 locally.
  std::uint32_t source = 0;

  bool regular() const { return regularity == kRegular; }
  bool logged() const { return kind != SampleKind::Update; }  // a CSV row / plot point
};

// The part of a Sample that a trail needs (a viewer keeps many of them for other vehicles).
struct TrailPoint {
  double t = 0;
  std::uint64_t seq = 0;
  SampleKind kind = SampleKind::Step;
  Vec3 p = Vec3::Zero();
};

// Finds the holes in one vehicle's stream of logged samples: a step in `seq` larger than the
// smallest seen since the last start (publish_every N makes N the normal step). Start samples
// (seq 0, a reset) begin afresh. `missed` counts the steps that never arrived.
class SeqGaps {
 public:
  // True if samples are missing between the previous sample and this one.
  bool operator()(SampleKind kind, std::uint64_t seq) {
    if (kind == SampleKind::Update) return false;
    if (kind == SampleKind::Start || !have_ || seq <= prev_) {
      have_ = true;
      prev_ = seq;
      if (kind == SampleKind::Start) step_ = 0;
      return false;
    }
    const std::uint64_t d = seq - prev_;
    prev_ = seq;
    if (step_ == 0 || d < step_) {
      step_ = d;
      return false;
    }
    if (d == step_) return false;
    missed_ += d / step_ - 1;
    return true;
  }
  void reset() { *this = SeqGaps{}; }
  std::uint64_t missed() const { return missed_; }

 private:
  bool have_ = false;
  std::uint64_t prev_ = 0, step_ = 0, missed_ = 0;
};

}  // namespace sightline
