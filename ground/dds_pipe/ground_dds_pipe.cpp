// ground_dds_pipe: the ground link's DDS topics on a process's stdin and stdout, for the
// Python side of the ground segment (Fast DDS has no usable Python binding; see
// ground/README.md). One line per frame both ways:
//
//   stdin  (with --publish TOPIC):   <frame_id hex> <data hex, 0-16 digits> [flags]
//                                    "quit" or end of input: wait for acknowledgement, exit
//   stdout: ready domain=<d>                                 entities up (and matched, --wait-match)
//           matched <topic> <count>                          a peer appeared or left
//           sent <link_sequence>                             a stdin line was written
//           peer <name> up|gone                              a participant (ground_link, ...)
//                                                            was discovered or left
//           frame <topic> <reception_ns> <bus_time_ns> <link_sequence> <flags> <id hex> <data hex>
//   stderr: errors, one line each, with the reason
//
// Without --publish it runs until SIGINT/SIGTERM or --duration-s.
// Exit status: 0 ok, 1 a write failed or a wait timed out, 2 usage or setup error, 3 no
// participant of the --wait-peer name came.
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <map>
#include <memory>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "link_topics.hpp"

namespace fdds = eprosima::fastdds::dds;
using pixelrig::ground::LinkTopic;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::mutex g_out_mutex;
void out_line(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void out_line(const char* fmt, ...) {
  std::lock_guard<std::mutex> lock(g_out_mutex);
  va_list args;
  va_start(args, fmt);
  std::vfprintf(stdout, fmt, args);
  va_end(args);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000u + static_cast<std::uint64_t>(ts.tv_nsec);
}

std::string hex(const std::uint8_t* data, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += digits[data[i] >> 4];
    s += digits[data[i] & 15];
  }
  return s;
}

struct Matches {
  std::mutex mutex;
  std::condition_variable changed;
  int writer_matches = 0;
  std::vector<int> reader_matches;
  std::map<std::string, int> peers;  // participant name -> how many are there
};

class ReaderListener : public fdds::DataReaderListener {
 public:
  ReaderListener(LinkTopic topic, Matches& matches, std::size_t slot) : topic_(topic), matches_(matches), slot_(slot) {}

  void on_data_available(fdds::DataReader* reader) override {
    pixelrig::ground::LinkFrame sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::uint64_t received = realtime_ns();
      const auto& t = info.reception_timestamp;
      if (t.seconds() > 0) {
        received = static_cast<std::uint64_t>(t.seconds()) * 1000000000u + t.nanosec();
      }
      out_line("frame %s %llu %llu %llu %u %03x %s", topic_ == LinkTopic::downlink ? "downlink" : "uplink",
               static_cast<unsigned long long>(received), static_cast<unsigned long long>(sample.bus_time_ns()),
               static_cast<unsigned long long>(sample.link_sequence()), sample.flags(), sample.frame_id(),
               hex(sample.data().data(), std::min<std::size_t>(sample.length(), 8)).c_str());
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    {
      std::lock_guard<std::mutex> lock(matches_.mutex);
      matches_.reader_matches[slot_] = status.current_count;
    }
    matches_.changed.notify_all();
    out_line("matched %s %d", pixelrig::ground::topic_name(topic_), status.current_count);
  }

 private:
  LinkTopic topic_;
  Matches& matches_;
  std::size_t slot_;
};

class WriterListener : public fdds::DataWriterListener {
 public:
  WriterListener(LinkTopic topic, Matches& matches) : topic_(topic), matches_(matches) {}
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override {
    {
      std::lock_guard<std::mutex> lock(matches_.mutex);
      matches_.writer_matches = status.current_count;
    }
    matches_.changed.notify_all();
    out_line("matched %s %d", pixelrig::ground::topic_name(topic_), status.current_count);
  }

 private:
  LinkTopic topic_;
  Matches& matches_;
};

// The other participants by name (ground_link, ground_recorder, ...): a telecommand is
// only worth sending while a ground link is there to put it on the bus.
class PeerListener : public fdds::DomainParticipantListener {
 public:
  explicit PeerListener(Matches& matches) : matches_(matches) {}
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const std::string name = info.info.m_participantName.to_string();
    bool up = false;
    {
      std::lock_guard<std::mutex> lock(matches_.mutex);
      int& count = matches_.peers[name];
      if (info.status == Status::DISCOVERED_PARTICIPANT) {
        ++count;
        up = true;
      } else if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
        count = std::max(0, count - 1);
      } else {
        return;
      }
    }
    matches_.changed.notify_all();
    out_line("peer %s %s", name.c_str(), up ? "up" : "gone");
  }

 private:
  Matches& matches_;
};

// Reads stdin line by line with read(2) (stdio's buffering would hide lines from poll()).
// Returns 1 with a line, 0 on timeout, -1 at end of input.
int read_line(std::string& pending, std::string& line, int timeout_ms) {
  while (true) {
    const std::size_t nl = pending.find('\n');
    if (nl != std::string::npos) {
      line = pending.substr(0, nl);
      pending.erase(0, nl + 1);
      return 1;
    }
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready == 0) return 0;
    if (ready < 0) return errno == EINTR ? 0 : -1;
    char buffer[4096];
    const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
    if (n <= 0) {
      if (!pending.empty()) {
        line.swap(pending);
        pending.clear();
        return 1;
      }
      return -1;
    }
    pending.append(buffer, static_cast<std::size_t>(n));
  }
}

void usage(FILE* to) {
  std::fputs(
      "usage: ground_dds_pipe [--publish TOPIC] [--subscribe TOPIC]... [--wait-match N]\n"
      "                       [--wait-peer NAME] [--timeout-s S] [--duration-s S] [--flags N] [--name NAME]\n"
      "                       [--domain D] [--profile FILE]\n"
      "  TOPIC: downlink | uplink (pixelrig/downlink, pixelrig/uplink)\n"
      "  --publish TOPIC    publish one LinkFrame per stdin line '<id hex> <data hex> [flags]'\n"
      "  --subscribe TOPIC  print 'frame <topic> <reception_ns> <bus_time_ns> <seq> <flags> <id> <data>'\n"
      "  --wait-match N     before 'ready': the writer has N matched readers and every reader\n"
      "                     N matched writers (within --timeout-s, default 10)\n"
      "  --wait-peer NAME   before 'ready': a participant named NAME (ground_link, ...) is there\n"
      "                     (within --timeout-s)\n"
      "  --duration-s S     without --publish: exit after S seconds (default: at SIGINT/SIGTERM)\n"
      "  --flags N          LinkFrame.flags of published frames unless a line gives its own\n"
      "  --name NAME        this participant's name (default ground_dds_pipe)\n"
      "  --domain D         DDS domain (default $PIXELRIG_DDS_DOMAIN, else 0)\n"
      "  --profile FILE     Fast DDS XML profile (default config/ground/fastdds_loopback.xml)\n",
      to);
}

bool parse_line(const char* line, std::uint32_t& id, std::uint8_t& length, std::uint8_t* data, std::uint32_t& flags) {
  char id_text[16] = {0}, data_text[40] = {0};
  unsigned long flag_value = flags;
  const int n = std::sscanf(line, "%15s %39s %lu", id_text, data_text, &flag_value);
  if (n < 1) return false;
  char* end = nullptr;
  const unsigned long value = std::strtoul(id_text, &end, 16);
  if (*end != '\0' || value > 0x7FF) return false;
  id = static_cast<std::uint32_t>(value);
  const std::size_t digits = n >= 2 ? std::strlen(data_text) : 0;
  if (n >= 2 && std::strcmp(data_text, "-") == 0) {
    length = 0;
  } else {
    if (digits % 2 != 0 || digits > 16) return false;
    length = static_cast<std::uint8_t>(digits / 2);
    for (std::size_t i = 0; i < length; ++i) {
      char byte[3] = {data_text[2 * i], data_text[2 * i + 1], 0};
      data[i] = static_cast<std::uint8_t>(std::strtoul(byte, &end, 16));
      if (*end != '\0') return false;
    }
  }
  if (n >= 3) flags = static_cast<std::uint32_t>(flag_value);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  pixelrig::ground::ParticipantOptions options;
  options.participant_name = "ground_dds_pipe";
  bool publish = false;
  LinkTopic publish_topic = LinkTopic::uplink;
  std::vector<LinkTopic> subscribe;
  int wait_match = 0;
  std::string wait_peer;
  double timeout_s = 10.0, duration_s = -1.0;
  std::uint32_t default_flags = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "ground_dds_pipe: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    LinkTopic t;
    if (a == "-h" || a == "--help") {
      usage(stdout);
      return 0;
    } else if (a == "--publish") {
      if (!pixelrig::ground::parse_topic(value(), t)) {
        std::fprintf(stderr, "ground_dds_pipe: --publish: topic must be downlink or uplink\n");
        return 2;
      }
      publish = true;
      publish_topic = t;
    } else if (a == "--subscribe") {
      if (!pixelrig::ground::parse_topic(value(), t)) {
        std::fprintf(stderr, "ground_dds_pipe: --subscribe: topic must be downlink or uplink\n");
        return 2;
      }
      subscribe.push_back(t);
    } else if (a == "--wait-match") {
      wait_match = std::atoi(value());
    } else if (a == "--name") {
      options.participant_name = value();
    } else if (a == "--wait-peer") {
      wait_peer = value();
    } else if (a == "--timeout-s") {
      timeout_s = std::atof(value());
    } else if (a == "--duration-s") {
      duration_s = std::atof(value());
    } else if (a == "--flags") {
      default_flags = static_cast<std::uint32_t>(std::strtoul(value(), nullptr, 0));
    } else if (a == "--domain") {
      options.domain = std::atoi(value());
    } else if (a == "--profile") {
      options.profile_path = value();
    } else {
      std::fprintf(stderr, "ground_dds_pipe: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (!publish && subscribe.empty()) {
    std::fprintf(stderr, "ground_dds_pipe: give --publish and/or --subscribe (see --help)\n");
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  Matches matches;
  matches.reader_matches.assign(subscribe.size(), 0);
  std::vector<std::unique_ptr<ReaderListener>> reader_listeners;
  WriterListener writer_listener(publish_topic, matches);
  PeerListener peer_listener(matches);
  options.listener = &peer_listener;

  std::string error;
  pixelrig::ground::DdsLink link;
  if (!link.open(options, error)) {
    std::fprintf(stderr, "ground_dds_pipe: %s\n", error.c_str());
    return 2;
  }
  fdds::DataWriter* writer = nullptr;
  if (publish) {
    writer = link.writer(publish_topic, error);
    if (writer == nullptr) {
      std::fprintf(stderr, "ground_dds_pipe: %s\n", error.c_str());
      return 2;
    }
    writer->set_listener(&writer_listener);
  }
  for (std::size_t i = 0; i < subscribe.size(); ++i) {
    reader_listeners.push_back(std::make_unique<ReaderListener>(subscribe[i], matches, i));
    if (link.reader(subscribe[i], reader_listeners.back().get(), error) == nullptr) {
      std::fprintf(stderr, "ground_dds_pipe: %s\n", error.c_str());
      return 2;
    }
  }
  // The peer first: without a ground link no match can come, and this says why.
  if (!wait_peer.empty()) {
    std::unique_lock<std::mutex> lock(matches.mutex);
    if (!matches.changed.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                  [&] { return matches.peers[wait_peer] > 0; })) {
      std::fprintf(stderr, "ground_dds_pipe: no %s on DDS domain %d within %.1f s (is it running on this domain?)\n",
                   wait_peer.c_str(), link.domain(), timeout_s);
      return 3;
    }
  }
  if (wait_match > 0) {
    std::unique_lock<std::mutex> lock(matches.mutex);
    const bool ok = matches.changed.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
      if (publish && matches.writer_matches < wait_match) return false;
      for (int m : matches.reader_matches) {
        if (m < wait_match) return false;
      }
      return true;
    });
    if (!ok) {
      std::fprintf(stderr,
                   "ground_dds_pipe: no match within %.1f s on DDS domain %d (is ground_link running on "
                   "this domain?)\n",
                   timeout_s, link.domain());
      return 1;
    }
  }
  out_line("ready domain=%d", link.domain());

  int rc = 0;
  if (!publish) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
    while (!g_stop && (duration_s < 0 || std::chrono::steady_clock::now() < end)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return 0;
  }
  std::uint64_t sequence = 0;
  std::string pending, text;
  while (!g_stop) {
    const int got = read_line(pending, text, 100);
    if (got < 0) break;
    if (got == 0) continue;
    const char* line = text.c_str();
    if (std::strncmp(line, "quit", 4) == 0) break;
    if (line[0] == '\0' || line[0] == '#') continue;
    std::uint32_t id = 0, flags = default_flags;
    std::uint8_t length = 0, data[8] = {0};
    if (!parse_line(line, id, length, data, flags)) {
      std::fprintf(stderr, "ground_dds_pipe: bad line (want '<id hex> <data hex> [flags]'): %s\n", line);
      rc = 1;
      continue;
    }
    pixelrig::ground::LinkFrame frame;
    pixelrig::ground::fill_link_frame(frame, id, length, data, 0, ++sequence, flags);
    if (!writer->write(&frame)) {
      std::fprintf(stderr, "ground_dds_pipe: write failed (history full for more than 1 s?)\n");
      rc = 1;
      continue;
    }
    out_line("sent %llu", static_cast<unsigned long long>(sequence));
  }
  if (writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0)) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "ground_dds_pipe: not every frame was acknowledged by the readers within 5 s\n");
    rc = 1;
  }
  return rc;
}
