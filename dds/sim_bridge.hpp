// SimBridge: the sim side of DDS. A publisher thread drains the Session's SampleRing (its own
// cursor) onto sightline/state and writes the acks of applied commands on
// sightline/command_ack; a listener decodes and validates every Command on sightline/command
// and submits it to the Session (a refusal is answered at once). A batch Session (realtime
// off) or a sim without allow_remote_commands refuses every command with the reason.
// Real time: the publisher never slows the sim (a reader that falls behind loses the oldest
// samples, and stats().lost counts them). Batch: the publisher's cursor is lossless and the
// state writer keeps every sample until each reliable reader has it, so the sim waits for the
// readers instead of dropping samples.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>

#include "core/run/runner.hpp"
#include "dds/dds_options.hpp"

namespace sightline::net {

struct BridgeStats {
  std::uint64_t published = 0;
  std::uint64_t lost = 0;  // samples the publisher fell too far behind to send
  // The current state sent again as an Update to a reader that matched while the stream was
  // quiet (a paused sim); every reader receives these, on top of `published`.
  std::uint64_t resent = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_refused = 0;
  double publisher_cpu_seconds = 0;  // CPU time of the publisher thread; set once it has stopped
  // Batch: finish() waited 10 s and a matched reader still had not acknowledged every sample.
  bool unacknowledged = false;
  // State readers that left before the last sample was published: closed early, or gone without
  // a word (killed; Fast DDS unmatches those when their 10 s lease ends, and a batch writer
  // waits for them until then). They missed the samples after they left.
  std::uint64_t readers_left_early = 0;
};

class SimBridge {
 public:
  // The session (runner) must outlive the bridge. Throws std::runtime_error (participant, bad options).
  SimBridge(Session& session, const DdsOptions& options);
  SimBridge(Runner& runner, const DdsOptions& options);  // its Session
  // Publish-only, from a ring someone else fills (tests); every command is refused.
  SimBridge(SampleRing& samples, const DdsOptions& options);
  ~SimBridge();  // stops threads, deletes entities, then the participant
  SimBridge(const SimBridge&) = delete;
  SimBridge& operator=(const SimBridge&) = delete;

  // Waits until `count` readers match sightline/state; false if `timeout` passed first.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout);
  // Publish everything already in the ring, then stop the publisher thread.
  void finish();
  BridgeStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sightline::net
