#include "dds/participant.hpp"

#include <errno.h>  // program_invocation_short_name

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <iostream>
#include <set>
#include <sstream>
#include <cstring>
#include <mutex>
#include <random>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fmt/format.h>

#include "dds/hardened_type.hpp"
#include "sightlinePubSubTypes.h"

namespace sightline::net {
namespace {

using fdds::DomainParticipantFactory;

std::mutex g_load_mutex;
bool g_loaded = false;
std::string g_loaded_from;  // "" = embedded

template <class PubSubType>
void register_type(fdds::DomainParticipant* p, const char* wire_name) {
  fdds::TypeSupport type(new Hardened<PubSubType>());  // a malformed sample is dropped, not fatal
  type->setName(wire_name);  // the contract's name, not the C++ namespace sightline::wire
  type->auto_fill_type_object(false);
  type->auto_fill_type_information(false);
  if (type.register_type(p) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(fmt::format("DDS: cannot register type {}", wire_name));
}

ParticipantListener g_security_listener;  // for participants created without a listener of their own

}  // namespace

void ParticipantListener::onParticipantAuthentication(fdds::DomainParticipant*,
                                                      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  if (info.status != eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) return;
  std::ostringstream guid;
  guid << info.guid.guidPrefix;
  {
    std::lock_guard lock(refused_mutex_);  // once per participant: Fast DDS retries the handshake
    if (!refused_.insert(guid.str()).second) return;
  }
  std::cerr << fmt::format("{}: DDS Security: refused participant {}: it failed authentication (a certificate "
                           "this enclave's identity CA did not sign, or an invalid one)\n",
                           program_invocation_short_name, guid.str());
}

std::string vehicle_partition(const std::string& vehicle_id) {
  std::string out = "sightline.vehicle.";
  for (const unsigned char c : vehicle_id) {
    if (std::isalnum(c) || c == '_' || c == '-')
      out += char(c);
    else
      out += fmt::format("%{:02X}", unsigned(c));
  }
  return out;
}

void load_qos_profiles(const std::string& qos_file) {
  std::lock_guard lock(g_load_mutex);
  if (g_loaded) {
    if (qos_file != g_loaded_from && !qos_file.empty())
      throw std::runtime_error(fmt::format(
          "DDS: QoS profiles were already loaded from {} in this process; cannot load '{}' too",
          g_loaded_from.empty() ? "the built-in profile" : "'" + g_loaded_from + "'", qos_file));
    return;
  }
  auto* f = DomainParticipantFactory::get_instance();
  f->load_profiles();  // Fast DDS's own default files (FASTRTPS_DEFAULT_PROFILES_FILE, ...)
  if (!qos_file.empty()) {
    if (f->load_XML_profiles_file(qos_file) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error(fmt::format("DDS: cannot load QoS profile file '{}'", qos_file));
  } else {
    const char* xml = embedded_qos_xml();
    if (f->load_XML_profiles_string(xml, std::strlen(xml)) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("DDS: cannot load the built-in QoS profiles (dds/sightline_qos.xml)");
  }
  g_loaded = true;
  g_loaded_from = qos_file;
}

// An RTPS datagram (header, then submessages of 4-byte headers) with a DATA, DATA_FRAG or
// encrypted submessage body in it: what --fault-drop-data may lose.
bool datagram_carries_data(const std::uint8_t* buf, std::uint32_t len) {
  constexpr std::uint32_t kHeader = 20;
  constexpr std::uint8_t kSecBody = 0x30, kData = 0x15, kDataFrag = 0x16;
  if (len < kHeader || buf[0] != 'R' || buf[1] != 'T' || buf[2] != 'P' || buf[3] != 'S') return false;
  for (std::uint32_t pos = kHeader; pos + 4 <= len;) {
    const std::uint8_t id = buf[pos];
    if (id == kData || id == kDataFrag || id == kSecBody) return true;
    const bool little = buf[pos + 1] & 1u;
    const std::uint32_t size = little ? (buf[pos + 2] | buf[pos + 3] << 8) : (buf[pos + 2] << 8 | buf[pos + 3]);
    if (size == 0) break;  // the last submessage runs to the end
    pos += 4 + size;
  }
  return false;
}

// 0..99, independent per call; each sending thread has its own generator.
unsigned random_percent() {
  thread_local std::minstd_rand gen{std::random_device{}()};
  return std::uniform_int_distribution<unsigned>{0, 99}(gen);
}

fdds::DomainParticipant* create_participant(const DdsOptions& o, const std::string& name, const std::string& profile,
                                            ParticipantListener* listener) {
  if (o.domain < 0 || o.domain > 232)
    throw std::runtime_error(fmt::format("--domain must be in [0, 232], got {}", o.domain));
  load_qos_profiles(o.qos_file);
  auto* f = DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (f->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(fmt::format("DDS: no participant profile '{}' in the QoS profiles", profile));
  qos.name(name);
  if (!o.discovery_server.empty()) {
    // The same list format as ROS_DISCOVERY_SERVER, parsed by Fast DDS itself, so that the
    // servers' GUID prefixes follow fast-discovery-server's "-i ID" scheme.
    eprosima::fastdds::rtps::RemoteServerList_t servers;
    if (!eprosima::fastdds::rtps::load_environment_server_info(o.discovery_server, servers) || servers.empty())
      throw std::runtime_error(fmt::format(
          "--discovery-server: cannot use '{}' (expected HOST:PORT, or several separated by ';')",
          o.discovery_server));
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    discovery.m_DiscoveryServers = servers;
  }
  if (o.security) {  // checked by prepare_security(); the builtin plugins of DDS Security 1.1
    const SecurityEnclave& e = *o.security;
    auto& props = qos.properties().properties();
    props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + e.identity_ca);
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + e.cert);
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + e.key);
    props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + e.permissions_ca);
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", "file://" + e.governance);
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + e.permissions);
    props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }
  if (o.patient_discovery) {  // a recorder: a batch sim that hears of it waits for its reader
    const std::string tag = std::string(kRecorderUserData) + o.vehicle_id;
    qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(tag.begin(), tag.end()));
  }
  if (o.fault_drop_data_percent > 0) {
    // Not dropDataMessagesPercentage: Fast DDS 2.9 counts it per DATA submessage with a
    // deterministic accumulator and drops the whole datagram when the count wraps, so a
    // datagram that bundles ten repairs is always dropped at 10 % (four at 30 %) and a
    // reader that has to catch up never does. A network loses datagrams, not submessages.
    auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    lossy->messages_filter_ = [percent = std::min(o.fault_drop_data_percent, 100u)](
                                  eprosima::fastrtps::rtps::CDRMessage_t& msg) {
      return datagram_carries_data(msg.buffer, msg.length) && random_percent() < percent;
    };
    qos.transport().user_transports = {lossy};
    qos.transport().use_builtin_transports = false;
  }
  if (!listener && o.security) listener = &g_security_listener;
  fdds::DomainParticipant* p = listener ? f->create_participant(o.domain, qos, listener, fdds::StatusMask::none())
                                        : f->create_participant(o.domain, qos);
  if (!p)
    throw std::runtime_error(o.security ? fmt::format("DDS: cannot create a secured participant on domain {} with "
                                                      "enclave {} (Fast DDS refused it: see its log above)",
                                                      o.domain, o.security->dir)
                                        : fmt::format("DDS: cannot create a participant on domain {}", o.domain));
  return p;
}

Participant::Participant(const DdsOptions& o, const std::string& role, ParticipantListener* listener) {
  participant = create_participant(o, fmt::format("sightline-{}:{}", role, o.vehicle_id),
                                   o.participant_profile.empty() ? kDefaultParticipantProfile : o.participant_profile,
                                   listener);
  auto* f = DomainParticipantFactory::get_instance();
  try {
    register_type<sightline::wire::VehicleStatePubSubType>(participant, kStateType);
    register_type<sightline::wire::CommandPubSubType>(participant, kCommandType);
    register_type<sightline::wire::CommandAckPubSubType>(participant, kAckType);
    publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    state_topic = participant->create_topic(kStateTopic, kStateType, fdds::TOPIC_QOS_DEFAULT);
    command_topic = participant->create_topic(kCommandTopic, kCommandType, fdds::TOPIC_QOS_DEFAULT);
    ack_topic = participant->create_topic(kAckTopic, kAckType, fdds::TOPIC_QOS_DEFAULT);
    if (!publisher || !subscriber || !state_topic || !command_topic || !ack_topic)
      throw std::runtime_error("DDS: cannot create the publisher, subscriber or topics");
  } catch (...) {
    participant->delete_contained_entities();
    f->delete_participant(participant);
    throw;
  }
}

Participant::~Participant() {
  if (!participant) return;
  participant->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant);
}

fdds::DataWriter* Participant::writer(fdds::Topic* topic, const char* profile, fdds::DataWriterListener* listener,
                                      const fdds::StatusMask& mask) {
  fdds::DataWriterQos qos;
  if (publisher->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(fmt::format("DDS: no data_writer profile '{}'", profile));
  fdds::DataWriter* w = publisher->create_datawriter(topic, qos, listener, mask);
  if (!w) throw std::runtime_error(fmt::format("DDS: cannot create a writer on {}", topic->get_name()));
  return w;
}

fdds::DataReader* Participant::reader(fdds::Topic* topic, const char* profile, fdds::DataReaderListener* listener,
                                      const fdds::StatusMask& mask) {
  fdds::DataReaderQos qos;
  if (subscriber->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(fmt::format("DDS: no data_reader profile '{}'", profile));
  fdds::DataReader* r = subscriber->create_datareader(topic, qos, listener, mask);
  if (!r) throw std::runtime_error(fmt::format("DDS: cannot create a reader on {}", topic->get_name()));
  return r;
}

void Participant::delete_endpoints() {
  if (publisher) publisher->delete_contained_entities();
  if (subscriber) subscriber->delete_contained_entities();
}

}  // namespace sightline::net
