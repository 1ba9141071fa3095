#include "app/gui/remote_link.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>

namespace sightline::gui {

namespace {
// Silence longer than this (or ten usual gaps, for a slow sim) while running: the sim is lost.
constexpr double kLostAfter = 1.5;  // s
// The viewer backfills its plots from the followed sim's last second and draws every vehicle.
net::DdsOptions viewer_options(net::DdsOptions o) {
  o.state_history = true;
  o.watch_fleet = true;
  return o;
}
}  // namespace

RemoteLink::RemoteLink(const net::DdsOptions& options)
    : options_(options), remote_(std::make_unique<net::RemoteVehicle>(viewer_options(options))) {
  cursor_ = remote_->samples().cursor();
}

std::optional<Sample> RemoteLink::poll(std::vector<Sample>& fresh) {
  remote_->keep_discovering();  // the Fast DDS 2.9 discovery stall (docs/dds.md, "Known issues")
  const std::size_t before = fresh.size();
  remote_->samples().read(cursor_, fresh);
  // The newest state, not the last of the history a follow() replays into the plots.
  if (fresh.size() > before) {
    latest_ = remote_->latest().value_or(fresh.back());
    const auto now = std::chrono::steady_clock::now();
    const double gap = std::chrono::duration<double>(now - last_fresh_).count();
    usual_gap_ = usual_gap_ == 0.0 ? gap : 0.9 * usual_gap_ + 0.1 * std::min(gap, kLostAfter);
    last_fresh_ = now;
  }
  return latest_;
}

LinkStatus RemoteLink::status() const {
  LinkStatus s;
  s.source = "remote " + options_.vehicle_id + " @ domain " + std::to_string(options_.domain);
  if (options_.security) s.secured_as = options_.security->subject;
  s.lost = cursor_.lost;
  s.connected = remote_->state_writer_matched();
  if (latest_) {
    s.silent_for = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_fresh_).count();
    const bool silent = !latest_->paused && s.silent_for > std::max(kLostAfter, 10 * usual_gap_);
    s.sim_lost = !s.connected || silent;
    if (s.sim_lost)
      s.lost_reason = silent ? fmt::format("no sample for {:.1f} s", s.silent_for) : "its sim left the domain";
  }
  s.undecodable = remote_->undecodable();
  if (s.undecodable) s.problem = remote_->last_problem();
  return s;
}

std::uint64_t RemoteLink::submit(const CommandBody& body) { return remote_->send(body); }

std::vector<CommandAck> RemoteLink::take_acks() {
  std::vector<CommandAck> out;
  while (auto ack = remote_->poll_ack()) out.push_back(std::move(*ack));
  return out;
}

std::vector<FleetEntry> RemoteLink::fleet() {
  std::vector<FleetEntry> out;
  for (net::FleetMember& m : remote_->take_fleet())
    out.push_back(FleetEntry{std::move(m.vehicle_id), m.latest, std::move(m.recent)});
  return out;
}

void RemoteLink::follow(const std::string& vehicle_id) {
  remote_->follow(vehicle_id);
  options_.vehicle_id = vehicle_id;
  cursor_ = remote_->samples().cursor(true);  // the previous vehicle's samples are not this one's
  latest_ = remote_->latest();
  last_fresh_ = std::chrono::steady_clock::now();
  usual_gap_ = 0.0;
}

}  // namespace sightline::gui
