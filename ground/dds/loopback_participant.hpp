// The ground segment's DDS participants: Fast DDS on loopback only.
//
// Every pixelrig process that speaks DDS (ground_link, ground_recorder, ground_player,
// ground_dds_pipe) creates its participant here:
//
//   pixelrig::ground::ParticipantOptions options;          // profile, domain: defaults
//   std::string error;
//   DomainParticipant* p = pixelrig::ground::create_loopback_participant(options, error);
//   if (p == nullptr) { fprintf(stderr, "%s\n", error.c_str()); return 2; }
//
// It loads the XML profile config/ground/fastdds_loopback.xml (or the one given), makes it
// the process's default profile file before the first use of the DDS factory, and refuses
// to create the participant when the profile would send anything to an address that is not
// loopback: multicast discovery, a non-loopback interface, built-in transports, a discovery
// server. The error names the setting, e.g.
//   "fastdds profile 'pixelrig_ground' in config/ground/fastdds_loopback.xml: useBuiltinTransports
//    is true (the built-in UDPv4 transport uses every interface and multicast): set it false"
#pragma once

#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace pixelrig::ground {

struct ParticipantOptions {
  std::string profile_path;                    // empty: default_profile_path()
  std::string profile_name = "pixelrig_ground";
  int domain = -1;                             // -1: $PIXELRIG_DDS_DOMAIN, else 0
  std::string participant_name;                // shown in DDS tools; empty: the profile's
  // Told of other participants as they are discovered and leave (their names); given at
  // creation, so none discovered first is missed. Not owned.
  eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr;
};

// $PIXELRIG_DDS_PROFILE if set, else the repository's config/ground/fastdds_loopback.xml.
std::string default_profile_path();

// The domain to use: options.domain if >= 0, else $PIXELRIG_DDS_DOMAIN, else 0.
// Returns -1 (and sets error) when the value is not a domain id (0..232).
int resolve_domain(int requested, std::string& error);

// Empty when qos only ever sends to loopback (UDPv4 on 127.0.0.0/8, or shared memory);
// else why not, naming the setting.
std::string check_loopback_only(const eprosima::fastdds::dds::DomainParticipantQos& qos);

// Loads and checks the profile, then creates the participant. nullptr with error set on
// any failure (profile unreadable, not loopback-only, environment overriding discovery,
// participant creation failed).
eprosima::fastdds::dds::DomainParticipant* create_loopback_participant(
    const ParticipantOptions& options, std::string& error);

}  // namespace pixelrig::ground
