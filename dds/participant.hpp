// Internal to sightline_dds: one DomainParticipant with Sightline's three topics, created from
// the QoS profiles (embedded dds/sightline_qos.xml, or DdsOptions::qos_file), torn down in
// the right order. Not part of the public interface (sim_bridge.hpp, remote_vehicle.hpp).
#pragma once

#include <mutex>
#include <set>
#include <string>
#include <string_view>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "dds/dds_options.hpp"

namespace sightline::net {

namespace fdds = eprosima::fastdds::dds;  // not `dds`: Fast DDS declares a global namespace dds
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

inline constexpr const char* kStateTopic = "sightline/state";
inline constexpr const char* kCommandTopic = "sightline/command";
inline constexpr const char* kAckTopic = "sightline/command_ack";
// Wire type names: the fully scoped names of idl/sightline.idl (the generated C++ lives in
// sightline::wire, see idl/wrap_module.cmake).
inline constexpr const char* kStateType = "sightline::VehicleState";
inline constexpr const char* kCommandType = "sightline::Command";
inline constexpr const char* kAckType = "sightline::CommandAck";

// Profile names in dds/sightline_qos.xml.
inline constexpr const char* kDefaultParticipantProfile = "sightline_participant";

// Loads the XML profiles once per process: Fast DDS's default files (load_profiles()), then
// `qos_file` if given, else the embedded copy of dds/sightline_qos.xml. A later call asking
// for a different file throws std::runtime_error (profile names can be loaded only once).
void load_qos_profiles(const std::string& qos_file);

// The embedded text of dds/sightline_qos.xml (generated at configure time).
const char* embedded_qos_xml();

// The DDS partition of one vehicle's sim: its publisher is in the default partition (every
// reader, any vendor, matches it) and in this one, so a client that follows one vehicle matches
// only that sim's writer and is sent only its samples and its history, not the whole fleet's.
// Characters outside [A-Za-z0-9_-] are written as %XX: partition names are fnmatch patterns
// in Fast DDS, and an id like "a*" must not match "ab".
std::string vehicle_partition(const std::string& vehicle_id);

// The user data of a recorder's participant (DdsOptions::patient_discovery), followed by the
// vehicle id it follows: a batch sim that discovers one holds its first sample until the
// recorder's reader has matched (dds/sim_bridge.cpp), so it loses no row.
inline constexpr std::string_view kRecorderUserData = "sightline.recorder:";

// A participant's listener: says on stderr which participants a secured participant refused
// (they failed authentication: another CA, a bad or expired certificate), so a sim's log shows
// them. Derive from it to hear more (remote participants discovered, ...).
struct ParticipantListener : fdds::DomainParticipantListener {
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;

 private:
  std::mutex refused_mutex_;
  std::set<std::string> refused_;
};

// A DomainParticipant from a participant profile of the loaded QoS profiles, named `name`, a
// client of o.discovery_server if set; `listener` (it must outlive the participant) or, when
// secured, a ParticipantListener of the process. Throws std::runtime_error.
fdds::DomainParticipant* create_participant(const DdsOptions& o, const std::string& name, const std::string& profile,
                                            ParticipantListener* listener = nullptr);

class Participant {
 public:
  // role: a short name for the participant ("sim", "echo", ...). Throws std::runtime_error.
  Participant(const DdsOptions& o, const std::string& role, ParticipantListener* listener = nullptr);
  ~Participant();  // deletes every entity, then the participant
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DataWriter* writer(fdds::Topic* topic, const char* profile,
                           fdds::DataWriterListener* listener = nullptr,
                           const fdds::StatusMask& mask = fdds::StatusMask::none());
  fdds::DataReader* reader(fdds::Topic* topic, const char* profile,
                           fdds::DataReaderListener* listener = nullptr,
                           const fdds::StatusMask& mask = fdds::StatusMask::none());

  // Deletes every reader and writer now (their listeners are no longer called afterwards).
  void delete_endpoints();

  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  fdds::Topic* state_topic = nullptr;
  fdds::Topic* command_topic = nullptr;
  fdds::Topic* ack_topic = nullptr;
};

}  // namespace sightline::net
