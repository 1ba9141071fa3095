#include "app/gui/controls.hpp"

#include <cmath>
#include <string>
#include <type_traits>

namespace sightline::gui {

namespace {
bool same_task(const Task& a, const Task& b) { return a.altitude == b.altitude && a.target == b.target; }

template <class T>
bool same(const T& a, const T& b) {
  if constexpr (std::is_same_v<T, Task>)
    return same_task(a, b);
  else
    return a == b;
}

// Adopts `now` into applied/edited when the sim's value changed and is not one we sent.
template <class Tracked, class T>
void adopt(Tracked& tr, const T& now, T& applied, T& edited) {
  if (tr.seen && same(*tr.seen, now)) return;
  tr.seen = now;
  if (same(now, applied)) {
    tr.sent.clear();  // the sim agrees with us again
    return;
  }
  for (const T& s : tr.sent)
    if (same(s, now)) return;  // one of our earlier edits landing late
  applied = edited = now;
}

template <class Tracked, class T>
void remember(Tracked& tr, const T& v) {
  if (tr.sent.size() >= 32) tr.sent.erase(tr.sent.begin());
  tr.sent.push_back(v);
}
}  // namespace

std::vector<CommandBody> commands_for_edits(const LiveSettings& applied, const LiveSettings& edited) {
  std::vector<CommandBody> out;
  if (!(applied.gains == edited.gains)) out.emplace_back(SetGains{edited.gains});
  if (!same_task(applied.task, edited.task)) out.emplace_back(SetTask{edited.task});
  if (applied.law != edited.law) out.emplace_back(SetLaw{edited.law});
  if (applied.speed != edited.speed) out.emplace_back(SetSpeed{edited.speed});
  if (applied.paused != edited.paused) {
    if (edited.paused)
      out.emplace_back(Pause{});
    else
      out.emplace_back(Resume{});
  }
  return out;
}

Kick make_kick(double vertical_speed, double nudge_deg, int axis) {
  Kick k;
  k.delta_v = Vec3(0, 0, vertical_speed);
  if (axis >= 0 && axis < 3) k.delta_angle[axis] = nudge_deg * 3.14159265358979323846 / 180.0;
  return k;
}

void ControlSeam::observe(const Sample& s, const LinkStatus& st) {
  adopt(gains_, s.gains, applied_.gains, edited.gains);
  adopt(task_, s.task, applied_.task, edited.task);
  adopt(law_, s.law, applied_.law, edited.law);
  adopt(speed_, st.speed, applied_.speed, edited.speed);
  adopt(paused_, st.paused, applied_.paused, edited.paused);
}

void ControlSeam::sync(VehicleLink& link) {
  for (CommandBody& body : commands_for_edits(applied_, edited)) {
    const LiveSettings before = applied_;
    const std::uint64_t id = link.submit(body);
    // Optimistic: the edit counts as applied unless its acknowledgement says otherwise.
    std::visit(
        [&](const auto& c) {
          using T = std::decay_t<decltype(c)>;
          if constexpr (std::is_same_v<T, SetGains>) remember(gains_, applied_.gains = c.gains);
          if constexpr (std::is_same_v<T, SetTask>) remember(task_, applied_.task = c.task);
          if constexpr (std::is_same_v<T, SetLaw>) remember(law_, applied_.law = c.law);
          if constexpr (std::is_same_v<T, SetSpeed>) remember(speed_, applied_.speed = c.speed);
          if constexpr (std::is_same_v<T, Pause>) remember(paused_, applied_.paused = true);
          if constexpr (std::is_same_v<T, Resume>) remember(paused_, applied_.paused = false);
        },
        body);
    pending_.emplace(id, std::make_pair(std::move(body), before));
  }
  handle_acks(link);
}

std::uint64_t ControlSeam::send(VehicleLink& link, const CommandBody& body) {
  const std::uint64_t id = link.submit(body);
  pending_.emplace(id, std::make_pair(body, applied_));
  handle_acks(link);
  return id;
}

void ControlSeam::handle_acks(VehicleLink& link) {
  for (const CommandAck& ack : link.take_acks()) {
    auto it = pending_.find(ack.id);
    if (it == pending_.end()) continue;
    const auto& [body, before] = it->second;
    if (!ack.accepted) {
      // Refused: the sim kept its previous value; so does the widget.
      std::visit(
          [&](const auto& c) {
            using T = std::decay_t<decltype(c)>;
            if constexpr (std::is_same_v<T, SetGains>) applied_.gains = edited.gains = before.gains;
            if constexpr (std::is_same_v<T, SetTask>) applied_.task = edited.task = before.task;
            if constexpr (std::is_same_v<T, SetLaw>) applied_.law = edited.law = before.law;
            if constexpr (std::is_same_v<T, SetSpeed>) applied_.speed = edited.speed = before.speed;
            if constexpr (std::is_same_v<T, Pause> || std::is_same_v<T, Resume>)
              applied_.paused = edited.paused = before.paused;
          },
          body);
      notice_ = Notice{std::string(command_name(body)) + " refused: " + ack.reason, true};
    } else if (notice_ && notice_->error) {
      notice_.reset();
    }
    pending_.erase(it);
  }
}

}  // namespace sightline::gui
