// The UI-to-command seam. Widgets edit a shadow copy of the live settings (as MuJoCo's
// simulate keeps ctrl_ and ctrl_prev_); once per frame only what changed is turned into
// Commands and sent through the VehicleLink, which validates them. An edit that is refused
// snaps back to the sim's value and its reason is shown. Nothing here touches ImGui.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/vehicle_link.hpp"

namespace sightline::gui {

// The settings the user tunes live.
struct LiveSettings {
  Gains gains;
  Task task;
  LawKind law = LawKind::Vnhc;
  double speed = 1.0;
  bool paused = false;
};

// Commands for what differs between `applied` and `edited`, in a fixed order
// (gains, task, law, speed, pause/resume). Empty if nothing changed.
std::vector<CommandBody> commands_for_edits(const LiveSettings& applied, const LiveSettings& edited);

// The kick button: `vertical_speed` (m/s) added along e3 and an attitude nudge of `nudge_deg`
// about body axis `axis` (0: b1, 1: b2, 2: b3).
Kick make_kick(double vertical_speed, double nudge_deg, int axis);

// A line for the user about the last command that was refused (or an info message).
struct Notice {
  std::string text;
  bool error = false;
};

class ControlSeam {
 public:
  explicit ControlSeam(const LiveSettings& initial = {}) : edited(initial), applied_(initial) {}

  // The widgets' copy; edit freely, then call sync().
  LiveSettings edited;
  const LiveSettings& applied() const { return applied_; }

  // Adopts settings that changed on the sim's side (a reset, another client) from the newest
  // sample, unless the change is one this seam sent.
  void observe(const Sample& s, const LinkStatus& st);

  // Sends a command for every edit since the last sync and processes acknowledgements:
  // accepted edits become applied, refused ones snap back and leave a Notice.
  void sync(VehicleLink& link);

  // One-off actions (reset, kick, step): sent now; a refusal leaves a Notice.
  std::uint64_t send(VehicleLink& link, const CommandBody& body);

  const std::optional<Notice>& notice() const { return notice_; }
  void set_notice(Notice n) { notice_ = std::move(n); }
  void clear_notice() { notice_.reset(); }

 private:
  void handle_acks(VehicleLink& link);

  LiveSettings applied_;
  std::map<std::uint64_t, std::pair<CommandBody, LiveSettings>> pending_;  // id -> (command, applied before)
  // What the sim reported last, and what this seam sent since the sim last agreed with it
  // (so that our own edits landing a frame late are not mistaken for outside changes).
  template <class T>
  struct Tracked {
    std::optional<T> seen;
    std::vector<T> sent;
  };
  Tracked<Gains> gains_;
  Tracked<Task> task_;
  Tracked<LawKind> law_;
  Tracked<double> speed_;
  Tracked<bool> paused_;
  std::optional<Notice> notice_;
};

}  // namespace sightline::gui
