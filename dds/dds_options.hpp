// Settings shared by every Sightline DDS participant.
#pragma once

#include <chrono>
#include <string>

namespace sightline::net {

struct DdsOptions {
  int domain = 0;
  std::string vehicle_id = "sim0";    // key of sightline/state; commands must name it
  bool allow_remote_commands = false; // sim side: without it every command is refused
  std::string qos_file;               // empty: the profile file shipped with Sightline
  unsigned publish_every = 1;         // sim side: publish every N-th step's sample
  int hold_for_readers = 0;           // sim side: publish nothing until this many state readers
                                      // have matched (the sim waits meanwhile in batch mode)

  // Additions (issue 3):
  // Participant profile of the QoS file: "sightline_participant" (SHM on the host + UDPv4, the
  // default when empty) or "sightline_participant_udp" (UDPv4 only).
  std::string participant_profile;
  // Sim side: how long the publisher thread sleeps when the ring holds nothing new. Bounds the
  // added step-to-wire latency (measured step-to-callback median: 100 us -> 135-190 us at ~12%
  // of a core for a 1 kHz sim; 20 us -> 95-145 us at ~27%); the sim thread never waits on it.
  std::chrono::microseconds publish_poll{100};
};

}  // namespace sightline::net
