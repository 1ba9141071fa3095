#include "app/gui/controls.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

namespace sightline::gui {

namespace {
bool same_task(const Task& a, const Task& b) { return a.altitude == b.altitude && a.target == b.target; }
}  // namespace

std::vector<CommandBody> commands_for_edits(const LiveSettings& applied, const LiveSettings& edited) {
  std::vector<CommandBody> out;
  if (!(applied.gains == edited.gains)) out.emplace_back(SetGains{edited.gains});
  if (!same_task(applied.task, edited.task)) out.emplace_back(SetTask{edited.task});
  if (applied.law != edited.law) out.emplace_back(SetLaw{edited.law});
  if (!(applied.wind == edited.wind)) out.emplace_back(SetDisturbance{edited.wind});
  if (applied.preset != edited.preset) {
    out.emplace_back(SetVehiclePreset{std::string(edited.preset)});
  } else {
    if (!(applied.actuators == edited.actuators)) out.emplace_back(SetActuators{edited.actuators});
    if (!(applied.law_model == edited.law_model)) out.emplace_back(SetLawModel{edited.law_model});
  }
  if (!(applied.estimate == edited.estimate)) out.emplace_back(SetEstimate{edited.estimate});
  if (applied.speed != edited.speed) out.emplace_back(SetSpeed{edited.speed});
  if (applied.paused != edited.paused) {
    if (edited.paused)
      out.emplace_back(Pause{});
    else
      out.emplace_back(Resume{});
  }
  return out;
}

Scenario keep_tuning(Scenario s, const LiveSettings& live) {
  s.sim.law = live.law;
  s.gains = live.gains;
  s.gains_given = ~GainMask{0};
  if (s.vehicle_preset != live.preset) apply_vehicle_preset(s, live.preset);
  s.actuators = live.actuators;
  s.estimate = live.estimate;
  s.law_model = live.law_model;
  return s;
}

Gains gains_for_switch(LawKind law, double control_step) {
  Gains g = default_gains(law);
  for (const GainSpec& spec : kGainSpecs)
    if (law_uses(law, spec)) g.*spec.field = std::min(g.*spec.field, max_gain(spec, control_step));
  return g;
}

SliderRange gain_slider_range(const GainSpec& gain, double control_step) {
  return {0.0, max_gain(gain, control_step)};
}
SliderRange speed_slider_range() { return {kMinSpeed, kMaxSpeed}; }

Kick make_kick(double vertical_speed, double nudge_deg, int axis) {
  Kick k;
  k.delta_v = Vec3(0, 0, vertical_speed);
  if (axis >= 0 && axis < 3) k.delta_angle[axis] = nudge_deg * 3.14159265358979323846 / 180.0;
  return k;
}

LiveSettings settings_of(const Sample& s) {
  const LawModel model{s.law_mass == s.vehicle.mass ? 0.0 : s.law_mass,
                       s.law_inertia == s.vehicle.inertia ? Vec3::Zero() : s.law_inertia};
  return {s.gains, s.task, s.law, s.speed, s.paused, s.disturbance, s.vehicle_preset, s.actuators, s.estimate, model};
}

void ControlSeam::observe(const Sample& s) {
  if (awaiting_) {
    if (s.last_command_id == *awaiting_ || --awaiting_budget_ < 0) {
      awaiting_.reset();
    } else {
      return;  // older than our last command: its settings are not news
    }
  }
  applied_ = edited = settings_of(s);
}

std::uint64_t ControlSeam::submit(VehicleLink& link, CommandBody body) {
  const std::uint64_t id = link.submit(body);
  pending_.emplace(id, std::make_pair(std::move(body), applied_));
  while (pending_.size() > kMaxPending) pending_.erase(pending_.begin());
  awaiting_ = id;
  awaiting_budget_ = kAwaitWithoutAck;
  return id;
}

void ControlSeam::sync(VehicleLink& link) {
  for (CommandBody& body : commands_for_edits(applied_, edited)) {
    const LiveSettings before = applied_;
    // Optimistic: the edit counts as applied unless its acknowledgement says otherwise.
    std::visit(
        [&](const auto& c) {
          using T = std::decay_t<decltype(c)>;
          if constexpr (std::is_same_v<T, SetGains>) applied_.gains = c.gains;
          if constexpr (std::is_same_v<T, SetTask>) applied_.task = c.task;
          if constexpr (std::is_same_v<T, SetLaw>) applied_.law = c.law;
          if constexpr (std::is_same_v<T, SetDisturbance>) applied_.wind = c.disturbance;
          if constexpr (std::is_same_v<T, SetVehiclePreset>) applied_.preset = edited.preset;  // (static storage)
          if constexpr (std::is_same_v<T, SetActuators>) applied_.actuators = c.actuators;
          if constexpr (std::is_same_v<T, SetEstimate>) applied_.estimate = c.estimate;
          if constexpr (std::is_same_v<T, SetLawModel>) applied_.law_model = c.model;
          if constexpr (std::is_same_v<T, SetSpeed>) applied_.speed = c.speed;
          if constexpr (std::is_same_v<T, Pause>) applied_.paused = true;
          if constexpr (std::is_same_v<T, Resume>) applied_.paused = false;
        },
        body);
    const std::uint64_t id = submit(link, std::move(body));
    pending_.at(id).second = before;
  }
  handle_acks(link);
}

std::uint64_t ControlSeam::send(VehicleLink& link, const CommandBody& body) {
  const std::uint64_t id = submit(link, body);
  handle_acks(link);
  return id;
}

void ControlSeam::handle_acks(VehicleLink& link) {
  for (const CommandAck& ack : link.take_acks()) {
    auto it = pending_.find(ack.id);
    if (it == pending_.end()) continue;
    const auto& [body, before] = it->second;
    if (!ack.accepted) {
      // Refused: the sim kept its previous value; so does the widget (and the next sample,
      // no longer held back, confirms it).
      std::visit(
          [&](const auto& c) {
            using T = std::decay_t<decltype(c)>;
            if constexpr (std::is_same_v<T, SetGains>) applied_.gains = edited.gains = before.gains;
            if constexpr (std::is_same_v<T, SetTask>) applied_.task = edited.task = before.task;
            if constexpr (std::is_same_v<T, SetLaw>) applied_.law = edited.law = before.law;
            if constexpr (std::is_same_v<T, SetDisturbance>) applied_.wind = edited.wind = before.wind;
            if constexpr (std::is_same_v<T, SetVehiclePreset>) applied_.preset = edited.preset = before.preset;
            if constexpr (std::is_same_v<T, SetActuators>) applied_.actuators = edited.actuators = before.actuators;
            if constexpr (std::is_same_v<T, SetEstimate>) applied_.estimate = edited.estimate = before.estimate;
            if constexpr (std::is_same_v<T, SetLawModel>) applied_.law_model = edited.law_model = before.law_model;
            if constexpr (std::is_same_v<T, SetSpeed>) applied_.speed = edited.speed = before.speed;
            if constexpr (std::is_same_v<T, Pause> || std::is_same_v<T, Resume>)
              applied_.paused = edited.paused = before.paused;
          },
          body);
      if (awaiting_ == ack.id) awaiting_.reset();
      notice_ = Notice{std::string(command_name(body)) + " refused: " + ack.reason, true};
    } else {
      if (awaiting_ == ack.id) awaiting_budget_ = std::min(awaiting_budget_, kAwaitAfterAck);
      if (notice_ && notice_->error) notice_.reset();
    }
    pending_.erase(it);
  }
}

}  // namespace sightline::gui
