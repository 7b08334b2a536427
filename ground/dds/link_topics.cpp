#include "link_topics.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "pixelrig_groundPubSubTypes.h"
#include "stop_signals.hpp"

namespace pixelrig::ground {

namespace fdds = eprosima::fastdds::dds;

namespace {

std::size_t index(LinkTopic t) { return t == LinkTopic::downlink ? 0u : 1u; }

void link_history(fdds::HistoryQosPolicy& history, fdds::ResourceLimitsQosPolicy& limits) {
  history.kind = fdds::KEEP_ALL_HISTORY_QOS;
  limits.max_samples = kMaxQueuedSamples;
  limits.max_instances = 1;
  limits.max_samples_per_instance = kMaxQueuedSamples;
  limits.allocated_samples = 1000;
}

}  // namespace

bool parse_topic(const std::string& text, LinkTopic& topic) noexcept {
  if (text == "downlink" || text == topic_name(LinkTopic::downlink)) {
    topic = LinkTopic::downlink;
    return true;
  }
  if (text == "uplink" || text == topic_name(LinkTopic::uplink)) {
    topic = LinkTopic::uplink;
    return true;
  }
  return false;
}

DdsLink::~DdsLink() {
  if (participant_ == nullptr) return;
  // Entities first, then the participant: Fast DDS refuses to delete a participant that
  // still has entities.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

bool DdsLink::open(const ParticipantOptions& options, std::string& error) {
  const StopSignalsBlocked in_dds_threads;  // the threads Fast DDS starts: stop_signals.hpp
  participant_ = create_loopback_participant(options, error);
  if (participant_ == nullptr) return false;
  domain_ = static_cast<int>(participant_->get_domain_id());
  type_ = fdds::TypeSupport(new LinkFramePubSubType());
  if (type_.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    error = "DDS: cannot register type LinkFrame";
    return false;
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    error = "DDS: cannot create publisher/subscriber";
    return false;
  }
  return true;
}

fdds::Topic* DdsLink::topic(LinkTopic t, std::string& error) {
  fdds::Topic*& slot = topics_[index(t)];
  if (slot == nullptr) {
    slot = participant_->create_topic(topic_name(t), type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (slot == nullptr) error = std::string("DDS: cannot create topic ") + topic_name(t);
  }
  return slot;
}

fdds::DataWriter* DdsLink::writer(LinkTopic t, std::string& error) {
  fdds::DataWriter*& slot = writers_[index(t)];
  if (slot != nullptr) return slot;
  const StopSignalsBlocked in_dds_threads;
  fdds::Topic* tp = topic(t, error);
  if (tp == nullptr) return nullptr;
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(1, 0);
  // The history a restarted recorder reads what it missed from (link_topics.hpp). Volatile
  // readers are not sent it.
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  link_history(qos.history(), qos.resource_limits());
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // No data sharing: it would preallocate a shared-memory pool of the whole history per
  // writer (kMaxQueuedSamples), which is slow to create and map on a small machine or VM
  // and delayed matching by tens of seconds there. Samples go over SHM or UDP loopback.
  qos.data_sharing().off();
  slot = publisher_->create_datawriter(tp, qos);
  if (slot == nullptr) error = std::string("DDS: cannot create writer on ") + topic_name(t);
  return slot;
}

fdds::DataReader* DdsLink::reader(LinkTopic t, fdds::DataReaderListener* listener, std::string& error,
                                  Durability durability) {
  auto free_slot = std::find(readers_.begin(), readers_.end(), nullptr);
  if (free_slot == readers_.end()) {
    error = "DDS: too many readers";
    return nullptr;
  }
  const StopSignalsBlocked in_dds_threads;
  fdds::Topic* tp = topic(t, error);
  if (tp == nullptr) return nullptr;
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind =
      durability == Durability::history ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  link_history(qos.history(), qos.resource_limits());
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos.data_sharing().off();
  *free_slot = subscriber_->create_datareader(tp, qos, listener);
  if (*free_slot == nullptr) error = std::string("DDS: cannot create reader on ") + topic_name(t);
  return *free_slot;
}

int wait_for_readers(fdds::DataWriter* writer, int readers, double timeout_s, const std::atomic<bool>* stop) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  fdds::PublicationMatchedStatus status{};
  while (writer->get_publication_matched_status(status) == ReturnCode_t::RETCODE_OK &&
         status.current_count < readers && std::chrono::steady_clock::now() < until &&
         !(stop != nullptr && stop->load())) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status.current_count;
}

void fill_link_frame(LinkFrame& out, std::uint32_t frame_id, std::uint8_t length, const std::uint8_t* data,
                     std::uint64_t bus_time_ns, std::uint64_t link_sequence, std::uint32_t flags) {
  const std::uint8_t n = std::min<std::uint8_t>(length, 8);
  std::array<std::uint8_t, 8> bytes{};
  if (n > 0) std::memcpy(bytes.data(), data, n);
  out.frame_id(frame_id);
  out.length(n);
  out.data(bytes);
  out.bus_time_ns(bus_time_ns);
  out.link_sequence(link_sequence);
  out.flags(flags);
}

}  // namespace pixelrig::ground
