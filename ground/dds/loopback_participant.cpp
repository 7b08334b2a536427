#include "loopback_participant.hpp"

#include <arpa/inet.h>

#include <cstdlib>
#include <memory>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#ifndef PIXELRIG_SOURCE_DIR
#error "PIXELRIG_SOURCE_DIR must be defined by the build (ground/CMakeLists.txt)"
#endif

namespace pixelrig::ground {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

bool is_loopback_ipv4(const std::string& text) {
  in_addr address{};
  if (inet_pton(AF_INET, text.c_str(), &address) != 1) return false;
  return (ntohl(address.s_addr) >> 24) == 127u;
}

std::string locator_text(const rtps::Locator_t& locator) {
  std::ostringstream out;
  out << locator;
  return out.str();
}

// Empty when every locator of the list is UDPv4 on 127.0.0.0/8 or shared memory.
template <typename List>
std::string check_locators(const List& list, const char* setting) {
  for (const rtps::Locator_t& locator : list) {
    if (locator.kind == LOCATOR_KIND_SHM) continue;
    if (locator.kind == LOCATOR_KIND_UDPv4 && locator.address[12] == 127) continue;
    return std::string(setting) + " has " + locator_text(locator) +
           ", which is not a UDPv4 loopback (127.0.0.0/8) or shared-memory locator";
  }
  return {};
}

}  // namespace

std::string default_profile_path() {
  if (const char* env = std::getenv("PIXELRIG_DDS_PROFILE"); env != nullptr && *env != '\0') return env;
  return std::string(PIXELRIG_SOURCE_DIR) + "/config/ground/fastdds_loopback.xml";
}

int resolve_domain(int requested, std::string& error) {
  long domain = requested;
  if (requested < 0) {
    domain = 0;
    if (const char* env = std::getenv("PIXELRIG_DDS_DOMAIN"); env != nullptr && *env != '\0') {
      char* end = nullptr;
      domain = std::strtol(env, &end, 10);
      if (end == env || *end != '\0') domain = -1;
    }
  }
  // Fast DDS maps a domain to UDP ports 7400 + 250 * domain + ...: above 232 they pass 65535.
  if (domain < 0 || domain > 232) {
    error = "DDS domain id must be 0..232 (from --domain or PIXELRIG_DDS_DOMAIN)";
    return -1;
  }
  return static_cast<int>(domain);
}

std::string check_loopback_only(const fdds::DomainParticipantQos& qos) {
  const auto& transport = qos.transport();
  if (transport.use_builtin_transports) {
    return "useBuiltinTransports is true (the built-in UDPv4 transport uses every interface "
           "and multicast): set it false and give userTransports";
  }
  if (transport.user_transports.empty()) return "userTransports is empty: give a loopback UDPv4 and/or SHM transport";
  for (const auto& descriptor : transport.user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(descriptor)) continue;
    const auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(descriptor);
    if (!udp) {
      return "userTransports has a transport that is neither UDPv4 nor SHM (TCP and UDPv6 are "
             "not allowed on the ground segment)";
    }
    if (udp->interfaceWhiteList.empty()) {
      return "UDPv4 transport has an empty interfaceWhiteList (it would use every interface): "
             "whitelist 127.0.0.1";
    }
    for (const std::string& address : udp->interfaceWhiteList) {
      if (!is_loopback_ipv4(address)) {
        return "UDPv4 transport's interfaceWhiteList has '" + address + "', which is not a loopback address";
      }
    }
  }
  const auto& wire = qos.wire_protocol();
  const auto& builtin = wire.builtin;
  if (builtin.discovery_config.discoveryProtocol != rtps::DiscoveryProtocol_t::SIMPLE) {
    return "discoveryProtocol is not SIMPLE (discovery servers and clients reach other hosts)";
  }
  if (!builtin.metatrafficMulticastLocatorList.empty()) {
    return "metatrafficMulticastLocatorList is not empty: discovery would use multicast";
  }
  if (builtin.metatrafficUnicastLocatorList.empty()) {
    return "metatrafficUnicastLocatorList is empty: Fast DDS would add the multicast discovery "
           "locator; give 127.0.0.1";
  }
  if (std::string e = check_locators(builtin.metatrafficUnicastLocatorList, "metatrafficUnicastLocatorList");
      !e.empty()) {
    return e;
  }
  if (builtin.initialPeersList.empty()) {
    return "initialPeersList is empty: the default initial peer is the multicast group "
           "239.255.0.1; give 127.0.0.1";
  }
  if (std::string e = check_locators(builtin.initialPeersList, "initialPeersList"); !e.empty()) return e;
  if (!wire.default_multicast_locator_list.empty()) {
    return "defaultMulticastLocatorList is not empty: user data would use multicast";
  }
  if (std::string e = check_locators(wire.default_unicast_locator_list, "defaultUnicastLocatorList"); !e.empty()) {
    return e;
  }
  if (!wire.default_external_unicast_locators.empty() || !builtin.metatraffic_external_unicast_locators.empty()) {
    return "external unicast locators are set: they announce addresses beyond loopback";
  }
  return {};
}

fdds::DomainParticipant* create_loopback_participant(const ParticipantOptions& options, std::string& error) {
  const std::string path = options.profile_path.empty() ? default_profile_path() : options.profile_path;
  const std::string where = "fastdds profile '" + options.profile_name + "' in " + path;
  // A discovery server named in the environment would turn SIMPLE discovery into a client of
  // that server, wherever it is: never on the ground segment.
  if (const char* server = std::getenv("ROS_DISCOVERY_SERVER"); server != nullptr && *server != '\0') {
    error = "ROS_DISCOVERY_SERVER is set ('" + std::string(server) +
            "'): Fast DDS would use that discovery server instead of loopback discovery; unset it";
    return nullptr;
  }
  // The default profile file is read when the factory is first used: make it ours, so that
  // no other file (or a DEFAULT_FASTRTPS_PROFILES.xml in the working directory) is the
  // default for anything this process creates.
  setenv("FASTRTPS_DEFAULT_PROFILES_FILE", path.c_str(), 1);
  const int domain = resolve_domain(options.domain, error);
  if (domain < 0) return nullptr;

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
    error = where + ": cannot load the XML profile file (missing or invalid XML; Fast DDS logs why)";
    return nullptr;
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.profile_name, qos) != ReturnCode_t::RETCODE_OK) {
    error = where + ": no participant profile of that name";
    return nullptr;
  }
  if (std::string reason = check_loopback_only(qos); !reason.empty()) {
    error = where + ": refusing to start: " + reason;
    return nullptr;
  }
  if (!options.participant_name.empty()) qos.name(options.participant_name);
  fdds::DomainParticipant* participant =
      factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos, options.listener,
                                  options.listener ? fdds::StatusMask::none() : fdds::StatusMask::all());
  if (participant == nullptr) {
    error = where + ": Fast DDS could not create the participant on domain " + std::to_string(domain);
    return nullptr;
  }
  // What was created must still be what was checked (nothing in the factory changed it).
  if (std::string reason = check_loopback_only(participant->get_qos()); !reason.empty()) {
    factory->delete_participant(participant);
    error = where + ": refusing to run: the created participant " + reason;
    return nullptr;
  }
  return participant;
}

}  // namespace pixelrig::ground
