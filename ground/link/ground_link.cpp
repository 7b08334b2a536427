// ground_link: the spacecraft's radio on the rig. On the CAN bus it takes fsw's telemetry
// and events (every frame the DBC has sent by Fsw to GroundLink) and publishes them on the
// DDS topic pixelrig/downlink; it takes telecommand frames from pixelrig/uplink (frames the
// DBC has sent by GroundLink, of their defined length: anything else is refused and said)
// and puts them on the bus, in the order they came. Payloads are never touched.
//
//   ground_link --can vcan0 [--latency-ms 250] [--loss 0.01] [--contact 5400:600] [--seed 7]
//
// stdout: "ready can=<iface> domain=<d>", at the end "stopped down=<n> up=<n> lost=<n> refused=<n> flushed=<n>"
// (flushed: frames still in the socket or held by the latency model at the stop, delivered).
// Exit status: 0 after SIGINT/SIGTERM; 2 usage or setup error.
#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "catalog_lookup.hpp"
#include "limits.hpp"
#include "link_model.hpp"
#include "link_topics.hpp"
#include "socketcan.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace sc = pixelrig::socketcan;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using Clock = std::chrono::steady_clock;

struct Pending {
  double arrival_s;
  sc::Frame frame;
};

class Link : public fdds::DataReaderListener {
 public:
  Link(const pixelrig::ground::LinkModelConfig& model, sc::Socket& tx)
      : down_model_(model), up_model_(model), tx_(tx), immediate_(model.latency_s <= 0.0), start_(Clock::now()) {
    // Uplink and downlink draw their losses from separate streams.
    pixelrig::ground::LinkModelConfig up_config = model;
    up_config.seed = model.seed + 1;
    up_model_ = pixelrig::ground::LinkModel(up_config);
  }

  double now_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  // DDS thread: a telecommand frame from the ground.
  void on_data_available(fdds::DataReader* reader) override {
    pixelrig::ground::LinkFrame sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const pixelrig::msgs::MessageInfo* message = pixelrig::msgs::find_message(sample.frame_id());
      if (!pixelrig::ground::is_uplink_frame(sample.frame_id()) || message == nullptr ||
          sample.length() != message->length) {
        ++refused;
        std::fprintf(stderr,
                     "ground_link: refused uplink frame 0x%03x with %u bytes: not a telecommand frame of "
                     "msgs/pixelrig.dbc with its defined length\n",
                     sample.frame_id(), static_cast<unsigned>(sample.length()));
        continue;
      }
      sc::Frame f;
      f.id = sample.frame_id();
      f.length = sample.length();
      f.data = sample.data();
      double arrival = 0;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!up_model_.pass(now_s(), arrival)) {
        ++lost;
        continue;
      }
      if (immediate_) {
        send(f);
      } else {
        uplink_.push_back({arrival, f});
      }
    }
  }

  // Main thread: send the uplink frames that are due; returns the time of the next one.
  double send_due_uplink(double now) {
    std::lock_guard<std::mutex> lock(mutex_);
    while (!uplink_.empty() && uplink_.front().arrival_s <= now) {
      send(uplink_.front().frame);
      uplink_.pop_front();
    }
    return uplink_.empty() ? 1e300 : uplink_.front().arrival_s;
  }

  pixelrig::ground::LinkModel down_model_;
  std::atomic<std::uint64_t> up{0}, lost{0}, refused{0};

 private:
  void send(const sc::Frame& f) {  // with mutex_ held
    const sc::Error e = tx_.send(f, 100);
    if (e == sc::Error::none) {
      ++up;
    } else {
      std::fprintf(stderr, "ground_link: cannot send uplink frame 0x%03x: %s\n", f.id, sc::describe(e));
    }
  }

  pixelrig::ground::LinkModel up_model_;
  sc::Socket& tx_;
  const bool immediate_;
  const Clock::time_point start_;
  std::mutex mutex_;
  std::deque<Pending> uplink_;
};

void usage(FILE* to) {
  std::fputs(
      "usage: ground_link --can IFACE [--latency-ms MS] [--loss FRACTION] [--contact PERIOD:OPEN]\n"
      "                   [--seed N] [--domain D] [--profile FILE]\n"
      "  --can IFACE           the bus fsw is on (vcan0 in the rig)\n"
      "  --latency-ms MS       one-way link latency (default 0)\n"
      "  --loss FRACTION       probability that a frame is lost, each way (default 0)\n"
      "  --contact PERIOD:OPEN contact windows: up for the first OPEN s of every PERIOD s\n"
      "                        (default: always in contact); frames outside a window are lost\n"
      "  --seed N              seed of the loss draws (default 1)\n"
      "  --domain D, --profile FILE   DDS domain and Fast DDS profile (see ground/README.md)\n",
      to);
}

}  // namespace

int main(int argc, char** argv) {
  std::string interface;
  pixelrig::ground::LinkModelConfig model;
  pixelrig::ground::ParticipantOptions dds_options;
  dds_options.participant_name = "ground_link";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "ground_link: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      usage(stdout);
      return 0;
    } else if (a == "--can") {
      interface = value();
    } else if (a == "--latency-ms") {
      model.latency_s = std::atof(value()) * 1e-3;
    } else if (a == "--loss") {
      model.loss_fraction = std::atof(value());
    } else if (a == "--contact") {
      if (!pixelrig::ground::parse_contact(value(), model)) {
        std::fprintf(stderr, "ground_link: --contact wants PERIOD:OPEN in seconds, e.g. 5400:600\n");
        return 2;
      }
    } else if (a == "--seed") {
      model.seed = static_cast<std::uint32_t>(std::strtoul(value(), nullptr, 10));
    } else if (a == "--domain") {
      dds_options.domain = std::atoi(value());
    } else if (a == "--profile") {
      dds_options.profile_path = value();
    } else {
      std::fprintf(stderr, "ground_link: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (interface.empty()) {
    std::fprintf(stderr, "ground_link: give --can IFACE (see --help)\n");
    return 2;
  }
  if (std::string problem = pixelrig::ground::check(model); !problem.empty()) {
    std::fprintf(stderr, "ground_link: link model: %s\n", problem.c_str());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  // The downlink frames only: the kernel filters out everything else on the bus.
  std::vector<sc::Filter> filters;
  for (std::size_t i = 0; i < pixelrig::ground::kDownlinkFrameCount; ++i) {
    filters.push_back({pixelrig::ground::kDownlinkFrameIds[i], 0x7FF, false});
  }
  sc::Socket rx, tx;
  sc::Options rx_options;
  rx_options.receive_buffer_bytes = 4 << 20;
  rx_options.report_error_frames = false;
  if (sc::Error e = rx.open(interface.c_str(), filters.data(), filters.size(), rx_options); e != sc::Error::none) {
    std::fprintf(stderr, "ground_link: %s: %s\n", interface.c_str(), sc::describe(e));
    return 2;
  }
  sc::Options tx_options;
  tx_options.report_error_frames = false;
  const sc::Filter none{0x1FFFFFFF, 0x1FFFFFFF, true};  // tx only: matches no frame of ours
  if (sc::Error e = tx.open(interface.c_str(), &none, 1, tx_options); e != sc::Error::none) {
    std::fprintf(stderr, "ground_link: %s: %s\n", interface.c_str(), sc::describe(e));
    return 2;
  }

  Link link(model, tx);
  std::string error;
  pixelrig::ground::DdsLink dds_link;
  if (!dds_link.open(dds_options, error)) {
    std::fprintf(stderr, "ground_link: %s\n", error.c_str());
    return 2;
  }
  fdds::DataWriter* downlink = dds_link.writer(pixelrig::ground::LinkTopic::downlink, error);
  if (downlink == nullptr || dds_link.reader(pixelrig::ground::LinkTopic::uplink, &link, error) == nullptr) {
    std::fprintf(stderr, "ground_link: %s\n", error.c_str());
    return 2;
  }
  std::printf("ready can=%s domain=%d\n", interface.c_str(), dds_link.domain());
  std::fflush(stdout);

  std::deque<Pending> pending_down;
  std::uint64_t down = 0, sequence = 0, lost_down = 0;
  pixelrig::ground::LinkFrame sample;
  auto publish = [&](const sc::Frame& f) {
    // The first frame says the link has (re)started: a recorder that held frames of an
    // earlier link records a gap there, since what the bus carried meanwhile never reached us.
    const std::uint32_t flags = sequence == 0 ? pixelrig::ground::FLAG_LINK_STARTED : 0u;
    pixelrig::ground::fill_link_frame(sample, f.id, f.length, f.data.data(), f.timestamp_ns, ++sequence, flags);
    if (downlink->write(&sample)) {
      ++down;
    } else {
      std::fprintf(stderr, "ground_link: downlink write failed (no room for 1 s)\n");
    }
  };
  sc::Frame frame;
  while (!g_stop) {
    const double now = link.now_s();
    while (!pending_down.empty() && pending_down.front().arrival_s <= now) {
      publish(pending_down.front().frame);
      pending_down.pop_front();
    }
    const double next_up = link.send_due_uplink(now);
    double next = std::min(next_up, pending_down.empty() ? 1e300 : pending_down.front().arrival_s);
    const int timeout_ms = static_cast<int>(std::clamp((next - now) * 1000.0, 0.0, 10.0));
    const sc::Error e = rx.receive(frame, timeout_ms);
    if (e == sc::Error::timeout) continue;
    if (e != sc::Error::none) {
      std::fprintf(stderr, "ground_link: %s: %s\n", interface.c_str(), sc::describe(e));
      continue;
    }
    double arrival = 0;
    if (!link.down_model_.pass(link.now_s(), arrival)) {
      ++lost_down;
      continue;
    }
    if (model.latency_s <= 0.0) {
      publish(frame);
    } else {
      pending_down.push_back({arrival, frame});
    }
  }
  // Stopped at the end of a run: every frame fsw put on the bus before it stopped is still
  // delivered. Under load this process runs behind the bus by up to a few seconds of flight
  // (the socket holds them), and a frame held back by the latency model was already sent.
  // The recorder is stopped after us and stores what we wrote once acknowledged.
  std::uint64_t flushed = 0;
  while (rx.receive(frame, 0) == sc::Error::none) {
    double arrival = 0;
    if (!link.down_model_.pass(link.now_s(), arrival)) {
      ++lost_down;
      continue;
    }
    pending_down.push_back({arrival, frame});
  }
  for (const Pending& p : pending_down) {
    publish(p.frame);
    ++flushed;
  }
  pending_down.clear();
  // A link started again late in a run can be stopped before the recorder's reader has
  // matched its writer (discovery takes seconds on a loaded machine): what it wrote is in
  // the writer's history, and only a matched reader is sent it, while acknowledgements
  // are waited for from matched readers only. So first wait, bounded, for a reader. CI
  // lost the 88 s of flight after cubedealps_rig_faults' link restart this way.
  if (down > 0) {
    if (pixelrig::ground::wait_for_readers(downlink, 1, 10.0) == 0) {
      std::fprintf(stderr, "ground_link: no reader of the downlink within 10 s: %llu frames written, none delivered\n",
                   static_cast<unsigned long long>(down));
    }
  }
  if (downlink->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "ground_link: the downlink's readers did not acknowledge every frame within 10 s\n");
  }
  std::printf("stopped down=%llu up=%llu lost=%llu refused=%llu flushed=%llu\n", static_cast<unsigned long long>(down),
              static_cast<unsigned long long>(link.up.load()),
              static_cast<unsigned long long>(lost_down + link.lost.load()),
              static_cast<unsigned long long>(link.refused.load()), static_cast<unsigned long long>(flushed));
  std::fflush(stdout);
  return 0;
}
