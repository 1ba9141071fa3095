// In-process vehicle links (see vehicle_link.hpp). Both drive the one Session of
// core/run/session.hpp; they differ only in their clock.
#pragma once

#include <optional>

#include <memory>

#include "app/gui/vehicle_link.hpp"
#include "core/run/runner.hpp"

namespace sightline::gui {

// Interactive mode: the Runner paces the sim in real time on its own thread. The GUI drains the
// sample ring with its own cursor; commands go through Runner::submit.
class RunnerLink final : public VehicleLink {
 public:
  // pause_at: pause when sim time reaches it, once per run (--duration).
  RunnerLink(const Scenario& scenario, double speed = 1.0, bool start_paused = false,
             std::optional<double> pause_at = std::nullopt);
  ~RunnerLink() override;

  std::optional<Sample> poll(std::vector<Sample>& fresh) override;
  LinkStatus status() const override;
  std::uint64_t submit(const CommandBody& body) override;
  std::vector<CommandAck> take_acks() override;

  Runner& runner() { return *runner_; }

 private:
  std::unique_ptr<Runner> runner_;
  SampleRing::Cursor cursor_;
  std::optional<Sample> latest_;
  std::uint64_t next_id_ = 1;
  std::vector<CommandAck> refused_;  // refused on submit, handed out by take_acks()
};

// Deterministic mode: a Session on the calling thread whose clock is the frame counter times
// sim_time_per_frame (the same pacing code as the Runner's wall clock). Commands submitted
// during a frame are applied at the start of the next.
class SteppedLink final : public VehicleLink {
 public:
  SteppedLink(const Scenario& scenario, double sim_time_per_frame, std::optional<double> pause_at = std::nullopt);

  void advance_frame() override;
  std::optional<Sample> poll(std::vector<Sample>& fresh) override;
  LinkStatus status() const override;
  std::uint64_t submit(const CommandBody& body) override;
  std::vector<CommandAck> take_acks() override;

  const Session& session() const { return session_; }

 private:
  Session session_;
  double sim_time_per_frame_;
  double clock_ = 0;  // frames so far times sim_time_per_frame
  SampleRing::Cursor cursor_;
  std::optional<Sample> latest_;
  std::uint64_t next_id_ = 1;
  std::vector<CommandAck> refused_;
};

}  // namespace sightline::gui
