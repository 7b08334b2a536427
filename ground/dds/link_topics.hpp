// The ground link's two DDS topics and the entities every ground process uses on them.
//
//   pixelrig/downlink  LinkFrame: fsw's telemetry and events (ground_link; ground_player
//                      when it replays onto DDS, with FLAG_REPLAYED)
//   pixelrig/uplink    LinkFrame: telecommand frames, put on the bus by ground_link
//
// QoS of both: RELIABLE, KEEP_ALL (bounded by kMaxQueuedSamples). Reliable and keep-all so
// that no frame is lost between a writer and a matched reader. Writers are TRANSIENT_LOCAL:
// they keep their last kMaxQueuedSamples frames (an acknowledged one is dropped only to
// make room) for a reader that asks for them. Readers are VOLATILE by default: the link is
// live, a reader that joins late gets what comes from then on, as from a radio (ground_link
// must never send a telecommand it missed). The recorder's readers ask for the history
// (Durability::history): a recorder started again after a crash gets what it missed while
// it was down, and skips what its store already holds (StoreWriter, by link sequence).
//
//   DdsLink link;
//   if (!link.open(options, error)) ...;
//   DataWriter* w = link.writer(LinkTopic::uplink);
//   DataReader* r = link.reader(LinkTopic::downlink, &my_listener);
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "loopback_participant.hpp"
#include "pixelrig_ground.h"

namespace pixelrig::ground {

enum class LinkTopic : std::uint8_t { downlink, uplink };
// What a reader asks for when it matches a writer.
enum class Durability : std::uint8_t {
  live,     // frames written from its match on (VOLATILE)
  history,  // also what the writer still holds from before (TRANSIENT_LOCAL)
};

constexpr const char* topic_name(LinkTopic t) noexcept {
  return t == LinkTopic::downlink ? "pixelrig/downlink" : "pixelrig/uplink";
}
// "downlink" or "uplink"; false if the text is neither.
bool parse_topic(const std::string& text, LinkTopic& topic) noexcept;

constexpr std::int32_t kMaxQueuedSamples = 200000;  // per writer/reader history

// Polls writer's matched readers until there are at least `readers`, timeout_s has passed
// or *stop is set (when given); returns how many were matched then. A writer's frames reach
// only readers already matched (volatile), and acknowledgements are awaited from those only.
int wait_for_readers(eprosima::fastdds::dds::DataWriter* writer, int readers, double timeout_s,
                     const std::atomic<bool>* stop = nullptr);

class DdsLink {
 public:
  DdsLink() = default;
  ~DdsLink();
  DdsLink(const DdsLink&) = delete;
  DdsLink& operator=(const DdsLink&) = delete;

  // Creates the loopback participant (see loopback_participant.hpp), a publisher and a
  // subscriber. False with error set on failure. Here and in writer() and reader(), the
  // threads Fast DDS starts block SIGINT and SIGTERM (stop_signals.hpp): a program's stop
  // signal reaches its main thread.
  bool open(const ParticipantOptions& options, std::string& error);

  // Created on first use; nullptr (and error) on failure. One writer per topic.
  eprosima::fastdds::dds::DataWriter* writer(LinkTopic topic, std::string& error);
  eprosima::fastdds::dds::DataReader* reader(LinkTopic topic, eprosima::fastdds::dds::DataReaderListener* listener,
                                             std::string& error, Durability durability = Durability::live);

  int domain() const noexcept { return domain_; }

 private:
  eprosima::fastdds::dds::Topic* topic(LinkTopic t, std::string& error);

  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::array<eprosima::fastdds::dds::Topic*, 2> topics_{};
  std::array<eprosima::fastdds::dds::DataWriter*, 2> writers_{};
  std::array<eprosima::fastdds::dds::DataReader*, 4> readers_{};
  eprosima::fastdds::dds::TypeSupport type_;
  int domain_ = -1;
};

// Fills a LinkFrame from CAN frame parts (length clamped to 8, unused bytes zeroed).
void fill_link_frame(pixelrig::ground::LinkFrame& out, std::uint32_t frame_id, std::uint8_t length,
                     const std::uint8_t* data, std::uint64_t bus_time_ns, std::uint64_t link_sequence,
                     std::uint32_t flags);

}  // namespace pixelrig::ground
