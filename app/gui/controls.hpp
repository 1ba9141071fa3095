// The UI-to-command seam. Widgets edit a shadow copy of the live settings (as MuJoCo's
// simulate keeps ctrl_ and ctrl_prev_); once per frame only what changed is turned into
// Commands and sent through the VehicleLink, which validates them. The sim's own settings
// come back in every Sample: the seam adopts them, except from samples older than its last
// command (last_command_id tells). An edit that is refused snaps back to the sim's value and
// its reason is shown. Nothing here touches ImGui.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/vehicle_link.hpp"

namespace sightline::gui {

// The law the GUI flies a built-in scenario under unless --law says otherwise: one that holds
// for minutes and brings a kick's errors back to round-off (the paper's is one click away).
inline constexpr LawKind kGuiDefaultLaw = LawKind::VnhcAttract;

// The settings the user tunes live.
struct LiveSettings {
  Gains gains;
  Task task;
  LawKind law = LawKind::Vnhc;
  double speed = 1.0;
  bool paused = false;
  Disturbance wind{};
  // A real vehicle: the airframe (a kVehiclePresets entry), its rotors, what the law sees and
  // what it believes (0: the truth).
  std::string_view preset = "paper";
  Actuators actuators{};
  EstimateModel estimate{};
  LawModel law_model{};
};

// Commands for what differs between `applied` and `edited`, in a fixed order
// (gains, task, law, wind, airframe, rotors, estimate, model, speed, pause/resume). Empty if
// nothing changed. A new airframe brings its own rotors and model: edits of those in the same
// frame wait for its sample.
std::vector<CommandBody> commands_for_edits(const LiveSettings& applied, const LiveSettings& edited);

// Slider ranges that agree with validation: each end is a value the sim accepts, and nothing
// past it would be (command_problem). `control_step` is dt, or the control period.
struct SliderRange {
  double min, max;
};
SliderRange gain_slider_range(const GainSpec& gain, double control_step);
SliderRange speed_slider_range();

// A scenario picked in the panel flies with the user's tuning: the law and gains in the panel
// replace the scenario's own, and so do the airframe, its rotors, the estimate and the law's
// model (its wind, part of the scenario, stays).
Scenario keep_tuning(Scenario s, const LiveSettings& live);

// Picking a law in the panel loads its default gains, each one it uses clamped to what the
// control step allows, so the switch is never refused and the law flies as documented.
Gains gains_for_switch(LawKind law, double control_step);

// The kick button: `vertical_speed` (m/s) added along e3 and an attitude nudge of `nudge_deg`
// about body axis `axis` (0: b1, 1: b2, 2: b3).
Kick make_kick(double vertical_speed, double nudge_deg, int axis);

// A line for the user about the last command that was refused (or an info message).
struct Notice {
  std::string text;
  bool error = false;
};

// The live settings a sample reports.
LiveSettings settings_of(const Sample& s);

class ControlSeam {
 public:
  explicit ControlSeam(const LiveSettings& initial = {}) : edited(initial), applied_(initial) {}

  // The widgets' copy; edit freely, then call sync().
  LiveSettings edited;
  const LiveSettings& applied() const { return applied_; }

  // Adopts the sim's settings from the newest sample (a reset, another client, a refusal),
  // unless the sample predates the last command this seam sent.
  void observe(const Sample& s);

  // Sends a command for every edit since the last sync and processes acknowledgements:
  // accepted edits stay, refused ones snap back and leave a Notice.
  void sync(VehicleLink& link);

  // One-off actions (reset, kick, step): sent now; a refusal leaves a Notice.
  std::uint64_t send(VehicleLink& link, const CommandBody& body);

  const std::optional<Notice>& notice() const { return notice_; }
  void set_notice(Notice n) { notice_ = std::move(n); }
  void clear_notice() { notice_.reset(); }
  std::size_t pending() const { return pending_.size(); }

  // Commands kept for their acknowledgement (older ones are forgotten: a remote sim that never
  // answers must not grow the GUI's memory).
  static constexpr std::size_t kMaxPending = 256;
  // How many observe() calls (frames) a command's own sample is awaited: after its accepted ack
  // (another client's command applied in the same batch can hide it; 2 s at 60 fps), and
  // without any ack (a remote sim that never answers; 20 s).
  static constexpr int kAwaitAfterAck = 120;
  static constexpr int kAwaitWithoutAck = 1200;

 private:
  std::uint64_t submit(VehicleLink& link, CommandBody body);
  void handle_acks(VehicleLink& link);

  LiveSettings applied_;
  std::map<std::uint64_t, std::pair<CommandBody, LiveSettings>> pending_;  // id -> (command, applied before)
  std::optional<std::uint64_t> awaiting_;  // our last command, until a sample reflects it
  int awaiting_budget_ = 0;                // observe() calls it may still take
  std::optional<Notice> notice_;
};

}  // namespace sightline::gui
