// RemoteVehicle: the client side of DDS, for sightline-echo, sightline-cmd and the GUI's
// --connect mode. Received sightline/state samples arrive in a SampleRing (the listener
// thread is its single writer); commands go out on sightline/command and their acks come
// back on sightline/command_ack. A reset travels as ResetNamed (a name the sim resolves);
// a command that cannot travel (dds/convert.hpp, wire_problem) is refused here, unsent.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/run/command.hpp"
#include "core/run/sample_ring.hpp"
#include "dds/dds_options.hpp"

namespace sightline::net {

// A vehicle heard on the domain: its sightline/state key and newest sample.
struct FleetMember {
  std::string vehicle_id;
  Sample latest;
  std::uint64_t received = 0;  // its samples received so far
  // With DdsOptions::watch_fleet: its samples since the last take_fleet() (at most 4096; older
  // ones are dropped, and show as a gap in `seq`).
  std::vector<TrailPoint> recent;
};

class RemoteVehicle {
 public:
  // options.vehicle_id: the one to follow (empty: every vehicle's samples go into the ring).
  // Throws std::runtime_error if the participant cannot be created.
  explicit RemoteVehicle(const DdsOptions& options);
  ~RemoteVehicle();
  RemoteVehicle(const RemoteVehicle&) = delete;
  RemoteVehicle& operator=(const RemoteVehicle&) = delete;

  // Received samples of the followed vehicle(s). Take a lossless_cursor() to get every one: the
  // listener then waits for it (and reliable flow control makes the sim's writer wait).
  SampleRing& samples();
  const SampleRing& samples() const;
  bool state_writer_matched() const;

  // Asynchronous: returns the command id; the ack shows up in poll_ack(). Call poll_ack()
  // regularly (every frame): it also resends unanswered commands every 250 ms for up to 10 s.
  std::uint64_t send(const CommandBody& body);
  std::optional<CommandAck> poll_ack();
  // Blocking convenience for the CLI: nullopt if no ack arrived within `timeout`.
  std::optional<CommandAck> send_and_wait(const CommandBody& body, std::chrono::milliseconds timeout);

  // Additions (issue 3).
  // The public functions are meant for one owner thread (the CLI's main, the GUI thread).
  // send_and_wait(), in detail: waits (within `timeout`) until a sim's command reader and ack
  // writer are matched, sends, and resends the same command id every 250 ms until the target
  // sim answers (a sim applies an id once and answers repeats again). A refusal from a sim
  // that is not the target ("unknown vehicle") is returned once every matched sim refused and
  // 1 s has passed since sending (time for other sims to be discovered), or at the deadline.
  bool command_channel_ready() const;  // a command reader and an ack writer are matched
  bool wait_command_channel(std::chrono::milliseconds timeout);
  // The newest received sample of the followed vehicle (what sightline-cmd fills gains from).
  std::optional<Sample> latest() const;
  // The first sample of the followed vehicle received since construction or follow(): with
  // DdsOptions::state_history the oldest of the sim's last second, else its current state.
  std::optional<Sample> first() const;
  bool wait_for_state(std::chrono::milliseconds timeout) const;
  std::uint64_t received() const;  // samples of the followed vehicle received so far
  // Replaces the participant by a fresh one (new GUID); received samples stay in the ring.
  // Works around a Fast DDS 2.9 discovery stall (docs/dds.md, "Known issues");
  // wait_command_channel() and send_and_wait() do it by themselves every 1.5 s without a
  // channel. Not thread-safe against send()/poll_ack(): call from the owner's thread.
  void rediscover();
  // Call regularly (owner's thread): rediscovers when nothing has matched or arrived for 1.5 s.
  void keep_discovering();
  // The current state (sightline-cmd fills omitted values from it): the first sample without
  // DdsOptions::state_history, the newest once the history burst has settled with it; nullopt
  // if no state arrived within `timeout`.
  std::optional<Sample> settled_latest(std::chrono::milliseconds timeout);
  // Every vehicle heard on the domain so far (at most 64), sorted by id, followed or not
  // (`recent` left empty).
  std::vector<FleetMember> fleet() const;
  // The same, with each member's `recent` points, which are handed out once (owner's thread).
  std::vector<FleetMember> take_fleet();
  // Follow another vehicle (owner's thread): from now on only its samples enter samples(),
  // latest() starts from its newest known sample, received() counts from 0, and commands name it.
  void follow(const std::string& vehicle_id);
  // The vehicle_id of a received sample's Sample::source ("" if unknown).
  std::string vehicle_of(std::uint32_t source) const;
  // Received states that could not be decoded (an unknown law or kind), and why the last one.
  std::uint64_t undecodable() const;
  std::string last_problem() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sightline::net
