// In-process vehicle links (see vehicle_link.hpp).
#pragma once

#include <deque>
#include <memory>

#include "app/gui/vehicle_link.hpp"
#include "core/runner.hpp"

namespace sightline::gui {

// Interactive mode: the Runner paces the sim in real time on its own thread. The GUI reads the
// latest-value snapshot and drains the sample ring with its own cursor; commands go through
// Runner::submit, which validates them (a refusal comes back with its reason).
class RunnerLink final : public VehicleLink {
 public:
  RunnerLink(const Scenario& scenario, double speed = 1.0, bool start_paused = false);
  ~RunnerLink() override;

  std::optional<Sample> poll(std::vector<Sample>& fresh) override;
  LinkStatus status() const override;
  std::uint64_t submit(const CommandBody& body) override;
  std::vector<CommandAck> take_acks() override;

  Runner& runner() { return *runner_; }

 private:
  std::unique_ptr<Runner> runner_;
  SampleRing::Cursor cursor_;
  Snapshot snapshot_;
  std::uint64_t next_id_ = 1;
  std::vector<CommandAck> acks_;
};

// Deterministic mode: owns a Simulation and advances it by round(sim_time_per_frame * speed / dt)
// steps per frame (the fractional part carries over), on the calling thread. Commands are
// validated with the same core check the Runner uses (command_problem) and applied between frames.
class SteppedLink final : public VehicleLink {
 public:
  SteppedLink(const Scenario& scenario, double sim_time_per_frame);

  void advance_frame() override;
  std::optional<Sample> poll(std::vector<Sample>& fresh) override;
  LinkStatus status() const override;
  std::uint64_t submit(const CommandBody& body) override;
  std::vector<CommandAck> take_acks() override;

  const Simulation& simulation() const { return sim_; }
  void set_sim_time_per_frame(double s) { sim_time_per_frame_ = s; }

 private:
  void apply(const CommandBody& body);

  Simulation sim_;
  double sim_time_per_frame_;
  double carry_ = 0;  // fractional steps owed
  bool paused_ = false;
  double speed_ = 1.0;
  std::uint32_t pending_steps_ = 0;
  std::vector<Sample> fresh_;
  std::uint64_t next_id_ = 1;
  std::vector<CommandAck> acks_;
};

}  // namespace sightline::gui
