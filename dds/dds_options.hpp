// Settings shared by every Sightline DDS participant.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "dds/security.hpp"

namespace sightline::net {

struct DdsOptions {
  int domain = 0;
  std::string vehicle_id = "sim0";    // key of sightline/state; commands must name it
  bool allow_remote_commands = false; // sim side: without it every command is refused
  std::string qos_file;               // empty: the profile file shipped with Sightline
  // "HOST:PORT[;HOST:PORT...]": be a client of these Fast DDS Discovery Servers (the position in
  // the list is the server id, as in ROS_DISCOVERY_SERVER). Empty: Fast DDS's default, which is
  // ROS_DISCOVERY_SERVER when that variable is set and simple (multicast) discovery otherwise.
  std::string discovery_server;
  unsigned publish_every = 1;         // sim side: publish every N-th step's sample
  int hold_for_readers = 0;           // sim side: publish nothing until this many state readers
                                      // have matched (the sim waits meanwhile in batch mode)

  // Client side: also ask every sim for its last second of samples (TRANSIENT_LOCAL; what the
  // GUI backfills its plots from, sightline-echo --history). Off: the live stream from the
  // moment of matching, preceded by each sim's current state (the sim sends it again, as an
  // Update, to every reader that matches).
  bool state_history = false;
  // Client side, following one vehicle: also hear every other vehicle's live stream (fleet();
  // the GUI draws them). Off: only the followed vehicle's sim sends us anything.
  bool watch_fleet = false;
  // Client side: a recorder (sightline-echo --csv), for which a late start costs rows. It waits
  // kRediscoverPatient, not 1.5 s, before it replaces a participant that has matched nothing
  // (dds/remote_vehicle.cpp): on a lossy link discovery takes seconds (Fast DDS repairs a lost
  // endpoint announcement once a second), and a replaced reader is one the sim had matched.
  bool patient_discovery = false;

  // DDS Security: --security DIR (an enclave directory, SROS2 layout). Empty: the SROS2
  // environment decides (dds/security.hpp). prepare_security() resolves and checks it into
  // `security`; every participant of the process then authenticates with that enclave.
  std::string security_dir;
  std::optional<SecurityEnclave> security;

  // Fault injection (tests, docs/reliability.md): drop this percentage of the DATA and DATA_FRAG
  // messages this process sends, through Fast DDS's test UDPv4 transport, which then replaces
  // every other transport (no SHM: it would carry the data around the faults). 0: off.
  unsigned fault_drop_data_percent = 0;

  // Participant profile of the QoS file: "sightline_participant" (SHM on the host + UDPv4, the
  // default when empty) or "sightline_participant_udp" (UDPv4 only).
  std::string participant_profile;
  // Sim side: the publisher thread sleeps until the sim thread pushes a sample (a futex wake,
  // SampleRing::wait_for_new); this only bounds a sleep with nothing new, so that the ack of a
  // command refused at apply time (no sample follows it) goes out within it.
  std::chrono::microseconds publish_poll{2000};
  // Sim side, real time: sleep only until just before the next step is due and busy-wait
  // across it (dds/arrival_predictor.hpp), at most 1/10 of the step period; off (the default):
  // always sleep until woken. The spin took 12-32 us off the SHM median but cost each sim a
  // third more CPU: a quarter of a core across ten sims on two cores (docs/dds.md, Benchmarks).
  bool spin_for_push = false;
};

}  // namespace sightline::net
