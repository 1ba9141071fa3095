#include "app/gui/local_link.hpp"

#include <limits>
#include <utility>

namespace sightline::gui {

namespace {

// Appends what the cursor has not read yet; remembers the newest sample of any kind.
std::optional<Sample> read_fresh(const SampleRing& ring, SampleRing::Cursor& cursor, std::vector<Sample>& fresh,
                                 std::optional<Sample>& latest) {
  const std::size_t before = fresh.size();
  ring.read(cursor, fresh);
  if (fresh.size() > before) latest = fresh.back();
  return latest;
}

std::vector<CommandAck> merge(std::vector<CommandAck> refused, std::vector<CommandAck> applied) {
  refused.insert(refused.end(), std::make_move_iterator(applied.begin()), std::make_move_iterator(applied.end()));
  return refused;
}

}  // namespace

// ---------------------------------------------------------------------------- RunnerLink

RunnerLink::RunnerLink(const Scenario& scenario, double speed, bool start_paused, std::optional<double> pause_at) {
  RunnerOptions o;
  o.realtime = true;
  o.speed = speed;
  o.start_paused = start_paused;
  o.stop_at_duration = false;  // the GUI flies on until the user resets or quits
  o.pause_at = pause_at;
  runner_ = std::make_unique<Runner>(scenario, o);
  cursor_ = runner_->samples().cursor();
  runner_->start();
}

RunnerLink::~RunnerLink() { runner_->stop(); }

std::optional<Sample> RunnerLink::poll(std::vector<Sample>& fresh) {
  return read_fresh(runner_->samples(), cursor_, fresh, latest_);
}

LinkStatus RunnerLink::status() const {
  LinkStatus s;
  s.source = "local";
  s.lost = cursor_.lost;
  return s;
}

std::uint64_t RunnerLink::submit(const CommandBody& body) {
  const std::uint64_t id = next_id_++;
  if (auto refusal = runner_->submit(Command{id, body})) refused_.push_back(std::move(*refusal));
  return id;
}

std::vector<CommandAck> RunnerLink::take_acks() { return merge(std::exchange(refused_, {}), runner_->take_acks()); }

// ---------------------------------------------------------------------------- SteppedLink

namespace {
SessionOptions stepped_options(std::optional<double> pause_at) {
  SessionOptions o;
  o.pause_at = pause_at;
  o.realtime = true;                                 // paced, by the frame clock
  o.max_lag = std::numeric_limits<double>::infinity();  // a frame's steps all run in that frame
  return o;
}
}  // namespace

SteppedLink::SteppedLink(const Scenario& scenario, double sim_time_per_frame, std::optional<double> pause_at)
    : session_(scenario, stepped_options(pause_at)), sim_time_per_frame_(sim_time_per_frame) {
  cursor_ = session_.samples().cursor();
}

void SteppedLink::advance_frame() {
  session_.drain(clock_);  // commands of the last frame take effect at this frame's start
  clock_ += sim_time_per_frame_;
  session_.advance(clock_);
}

std::optional<Sample> SteppedLink::poll(std::vector<Sample>& fresh) {
  return read_fresh(session_.samples(), cursor_, fresh, latest_);
}

LinkStatus SteppedLink::status() const {
  LinkStatus s;
  s.source = "stepped";
  s.stepped = true;
  s.lost = cursor_.lost;
  return s;
}

std::uint64_t SteppedLink::submit(const CommandBody& body) {
  const std::uint64_t id = next_id_++;
  if (auto refusal = session_.submit(Command{id, body})) refused_.push_back(std::move(*refusal));
  return id;
}

std::vector<CommandAck> SteppedLink::take_acks() {
  return merge(std::exchange(refused_, {}), session_.take_acks());
}

}  // namespace sightline::gui
