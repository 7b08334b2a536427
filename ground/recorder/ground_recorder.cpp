// ground_recorder: the recorder's ingest path. Taps CAN interfaces and/or subscribes the
// ground link's DDS topics and stores every frame with its receive time in the ground store
// (ground/store/schema.sql: SQLite parts in WAL mode, rolled by size or time, resumed after
// a restart). Started by `pixelrig_ground record`, or by hand:
//
//   ground_recorder --store DIR [--can IFACE]... [--dds] [options]
//
// stdout, for the program that started it (one line each):
//   ready part=<path>                         every source is open
//   ack <frames> <part> <last_frame_id> dropped=<n>
//                                             a commit: these <frames> (counted since start)
//                                             are stored and survive kill -9 from now on; <n>
//                                             frames were dropped before it (ingest queue full)
//   stopped <frames> dropped=<n> duplicates=<d> gaps=<g>
//                                             clean end (SIGINT or SIGTERM); <d> link frames
//                                             the store held already (a writer's history, sent
//                                             again after a restart), <g> gaps recorded
// stderr: progress once a second (--progress), drops as they happen (at most a line a
// second), and errors with their reason.
//
// Drops are counted in the store too (session.ingest_dropped), in the transaction of the
// frames: a store left by a kill -9 says how many frames were dropped up to its last commit.
// Exit status: 0 clean stop; 1 a store error; 2 usage or setup error.
//
// Receivers (a thread per CAN interface, the DDS listener) only queue records; one writer
// thread commits them every --commit-ms, so a slow commit never stalls a receiver.
#include <pthread.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "ingest_queue.hpp"
#include "link_topics.hpp"
#include "socketcan.hpp"
#include "stop_signals.hpp"
#include "store.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace sc = pixelrig::socketcan;
using pixelrig::ground::IngestQueue;
using pixelrig::ground::Record;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

struct CanSource {
  std::string interface;
  std::uint16_t source = 0;
  sc::Socket socket;
  std::thread thread;
  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint64_t> errors{0};
};

void receive_can(CanSource& can, IngestQueue& queue, int rt_priority) {
  if (rt_priority > 0) {
    // The receivers must never wait behind the store writer: a real-time priority keeps the
    // socket drained while a commit or a checkpoint runs.
    sched_param param{};
    param.sched_priority = rt_priority;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) != 0) {
      std::fprintf(stderr, "ground_recorder: --rt-priority: not permitted, receiving at normal priority\n");
    }
  }
  sc::Frame frame;
  while (!g_stop) {
    const sc::Error e = can.socket.receive(frame, 100);
    if (e == sc::Error::timeout) continue;
    Record r;
    r.source = can.source;
    if (e == sc::Error::none) {
      r.t_ns = static_cast<std::int64_t>(frame.timestamp_ns);
      r.can_id = frame.id;
      r.flags = (frame.extended ? pixelrig::ground::kFlagExtended : 0u) |
                (frame.remote ? pixelrig::ground::kFlagRemote : 0u);
      r.dlc = frame.length;
      r.size = frame.remote ? 0 : frame.length;
      r.data = frame.data;
    } else if (e >= sc::Error::bus_off) {
      // A controller error frame: stored as what it is (error class as id, detail bytes).
      const sc::ErrorFrame& ef = can.socket.last_error_frame();
      r.t_ns = static_cast<std::int64_t>(ef.timestamp_ns);
      r.can_id = ef.error_class;
      r.flags = pixelrig::ground::kFlagError;
      r.dlc = 8;
      r.size = 8;
      r.data = ef.data;
    } else {
      ++can.errors;
      std::fprintf(stderr, "ground_recorder: %s: %s\n", can.interface.c_str(), sc::describe(e));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    if (r.t_ns == 0) r.t_ns = realtime_ns();
    ++can.received;
    queue.push(r);
  }
}

class DdsSource : public fdds::DataReaderListener {
 public:
  DdsSource(IngestQueue& queue, std::uint16_t source) : queue_(queue), source_(source) {}
  void on_data_available(fdds::DataReader* reader) override {
    pixelrig::ground::LinkFrame sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      Record r;
      const auto& t = info.reception_timestamp;
      r.t_ns = t.seconds() > 0 ? static_cast<std::int64_t>(t.seconds()) * 1000000000 + t.nanosec() : realtime_ns();
      r.origin_ns = static_cast<std::int64_t>(sample.bus_time_ns());
      r.can_id = sample.frame_id();
      r.flags = (sample.flags() & pixelrig::ground::FLAG_REPLAYED) ? pixelrig::ground::kFlagReplayed : 0u;
      r.dlc = std::min<std::uint8_t>(sample.length(), 8);
      r.size = r.dlc;
      r.data = sample.data();
      r.source = source_;
      // Who wrote it and its number: the store keeps a frame once however often a writer
      // sends it (its history, to a recorder started again) and records a jump as a gap.
      const auto& guid = info.sample_identity.writer_guid();
      std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), r.link_writer.begin());
      std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), r.link_writer.begin() + 12);
      r.link_sequence = sample.link_sequence();
      r.link_started = (sample.flags() & pixelrig::ground::FLAG_LINK_STARTED) != 0;
      ++received;
      queue_.push(r);
    }
  }
  std::atomic<std::uint64_t> received{0};

 private:
  IngestQueue& queue_;
  std::uint16_t source_;
};

void usage(FILE* to) {
  std::fputs(
      "usage: ground_recorder --store DIR [--can IFACE]... [--dds] [options]\n"
      "  --store DIR          store directory (created; its last part is resumed)\n"
      "  --can IFACE          tap this CAN interface (repeatable); source name = IFACE\n"
      "  --dds                subscribe pixelrig/downlink and pixelrig/uplink (sources dds:downlink, dds:uplink)\n"
      "  --roll-size-mb N     new part when a part reaches N MiB (default 1024; 0 never)\n"
      "  --roll-time-s S      new part every S seconds (default 0: never)\n"
      "  --commit-ms MS       commit (= acknowledge) every MS milliseconds (default 50)\n"
      "  --sync normal|full   full: fsync each commit, survives power loss (default normal:\n"
      "                       survives kill -9 and crashes of this process)\n"
      "  --rcvbuf-bytes N     CAN socket receive buffer (default 8388608)\n"
      "  --queue N            records held between receivers and writer (default 4000000)\n"
      "  --progress           a progress line on stderr every second\n"
      "  --rt-priority P      SCHED_FIFO priority P for the CAN receiver threads (default 0: off)\n"
      "  --domain D, --profile FILE   DDS domain and Fast DDS profile (see ground/README.md)\n",
      to);
}

}  // namespace

int main(int argc, char** argv) {
  pixelrig::ground::StoreOptions store;
  store.roll_bytes = 1024ull << 20;
  store.dbc_path = std::string(PIXELRIG_SOURCE_DIR) + "/msgs/pixelrig.dbc";
  std::vector<std::string> interfaces;
  bool use_dds = false, progress = false;
  int commit_ms = 50, rcvbuf = 8 << 20, rt_priority = 0;
  std::size_t queue_capacity = 4000000;
  pixelrig::ground::ParticipantOptions dds_options;
  dds_options.participant_name = "ground_recorder";
  std::string writer = "ground_recorder";
  for (int i = 1; i < argc; ++i) writer += std::string(" ") + argv[i];
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "ground_recorder: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      usage(stdout);
      return 0;
    } else if (a == "--store") {
      store.directory = value();
    } else if (a == "--can") {
      interfaces.emplace_back(value());
    } else if (a == "--dds") {
      use_dds = true;
    } else if (a == "--roll-size-mb") {
      store.roll_bytes = static_cast<std::uint64_t>(std::atof(value()) * 1048576.0);
    } else if (a == "--roll-time-s") {
      store.roll_seconds = std::atof(value());
    } else if (a == "--commit-ms") {
      commit_ms = std::max(1, std::atoi(value()));
    } else if (a == "--sync") {
      const std::string mode = value();
      if (mode != "normal" && mode != "full") {
        std::fprintf(stderr, "ground_recorder: --sync must be normal or full\n");
        return 2;
      }
      store.synchronous_full = mode == "full";
    } else if (a == "--rcvbuf-bytes") {
      rcvbuf = std::atoi(value());
    } else if (a == "--queue") {
      queue_capacity = static_cast<std::size_t>(std::atol(value()));
    } else if (a == "--rt-priority") {
      rt_priority = std::atoi(value());
    } else if (a == "--progress") {
      progress = true;
    } else if (a == "--domain") {
      dds_options.domain = std::atoi(value());
    } else if (a == "--profile") {
      dds_options.profile_path = value();
    } else {
      std::fprintf(stderr, "ground_recorder: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (store.directory.empty() || (interfaces.empty() && !use_dds)) {
    std::fprintf(stderr, "ground_recorder: give --store DIR and at least one of --can IFACE, --dds (see --help)\n");
    return 2;
  }
  store.writer = writer;

  // Signals are taken by the main thread only (blocked in the others, which it starts).
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  std::string error;
  pixelrig::ground::StoreWriter writer_store;
  if (!writer_store.open(store, error)) {
    std::fprintf(stderr, "ground_recorder: %s\n", error.c_str());
    return 2;
  }
  IngestQueue queue(queue_capacity);

  std::vector<std::unique_ptr<CanSource>> cans;
  for (const std::string& name : interfaces) {
    auto can = std::make_unique<CanSource>();
    can->interface = name;
    can->source = writer_store.add_source(name);
    sc::Options o;
    o.receive_buffer_bytes = rcvbuf;
    o.report_error_frames = true;
    if (sc::Error e = can->socket.open(name.c_str(), nullptr, 0, o); e != sc::Error::none) {
      std::fprintf(stderr, "ground_recorder: %s: %s\n", name.c_str(), sc::describe(e));
      return 2;
    }
    cans.push_back(std::move(can));
  }
  std::unique_ptr<pixelrig::ground::DdsLink> link;
  std::unique_ptr<DdsSource> downlink, uplink;
  std::vector<std::pair<fdds::DataReader*, DdsSource*>> dds_readers;
  if (use_dds) {
    link = std::make_unique<pixelrig::ground::DdsLink>();
    if (!link->open(dds_options, error)) {
      std::fprintf(stderr, "ground_recorder: %s\n", error.c_str());
      return 2;
    }
    downlink = std::make_unique<DdsSource>(queue, writer_store.add_source("dds:downlink"));
    uplink = std::make_unique<DdsSource>(queue, writer_store.add_source("dds:uplink"));
    // With the writers' history: started again after a crash, the recorder gets what was
    // written while it was down (the store skips what it holds already).
    using pixelrig::ground::Durability;
    fdds::DataReader* down_reader =
        link->reader(pixelrig::ground::LinkTopic::downlink, downlink.get(), error, Durability::history);
    fdds::DataReader* up_reader =
        down_reader ? link->reader(pixelrig::ground::LinkTopic::uplink, uplink.get(), error, Durability::history)
                    : nullptr;
    if (down_reader == nullptr || up_reader == nullptr) {
      std::fprintf(stderr, "ground_recorder: %s\n", error.c_str());
      return 2;
    }
    dds_readers = {{down_reader, downlink.get()}, {up_reader, uplink.get()}};
  }
  {
    const pixelrig::ground::StopSignalsBlocked in_the_receivers;  // stop_signals.hpp (DdsLink does its own)
    for (auto& can : cans) can->thread = std::thread(receive_can, std::ref(*can), std::ref(queue), rt_priority);
  }
  std::printf("ready part=%s\n", writer_store.part_path().c_str());
  std::fflush(stdout);

  // The writer: this thread. One transaction per batch; the ack follows the commit.
  std::vector<Record> batch;
  batch.reserve(1 << 16);
  int rc = 0;
  auto last_progress = std::chrono::steady_clock::now();
  std::uint64_t frames_at_last_progress = 0;
  auto next_commit = std::chrono::steady_clock::now();
  auto last_drop_warning = std::chrono::steady_clock::time_point{};
  std::uint64_t dropped_warned = 0;
  bool draining = false;
  while (true) {
    if (g_stop && !draining) {
      // Stop the receivers, then store what they queued.
      draining = true;
      for (auto& can : cans) {
        if (can->thread.joinable()) can->thread.join();
      }
      // What the readers hold but no callback has taken yet is stored too: the ground link
      // is stopped first and waits for our acknowledgement of everything it wrote, so at
      // this point the tail of the run is in the readers' history, not yet in the queue.
      for (auto& [reader, source] : dds_readers) source->on_data_available(reader);
      link.reset();  // no more DDS callbacks
    }
    next_commit += std::chrono::milliseconds(commit_ms);
    const auto now = std::chrono::steady_clock::now();
    if (next_commit > now && !draining) std::this_thread::sleep_until(next_commit);
    if (next_commit < now) next_commit = now;
    std::uint64_t dropped = 0;
    const std::size_t n = queue.pop(batch, 200000, draining ? 0 : 1, dropped);
    // A batch, or only a grown drop count: both are committed (and acknowledged) at once.
    if (n > 0 || dropped > writer_store.ingest_dropped()) {
      if (!writer_store.write(batch.data(), batch.size(), dropped, error)) {
        std::fprintf(stderr, "ground_recorder: store error, stopping: %s\n", error.c_str());
        rc = 1;
        g_stop = true;
        draining = true;
        break;
      }
      std::printf("ack %llu %d %lld dropped=%llu\n", static_cast<unsigned long long>(writer_store.frames_written()),
                  writer_store.part_index(), static_cast<long long>(writer_store.last_frame_id()),
                  static_cast<unsigned long long>(writer_store.ingest_dropped()));
      std::fflush(stdout);
    } else if (draining) {
      break;
    }
    if (dropped > dropped_warned && std::chrono::steady_clock::now() - last_drop_warning >= std::chrono::seconds(1)) {
      std::fprintf(stderr, "ground_recorder: %llu frames DROPPED so far: the store cannot keep up (queue full)\n",
                   static_cast<unsigned long long>(dropped));
      last_drop_warning = std::chrono::steady_clock::now();
      dropped_warned = dropped;
    }
    if (progress && std::chrono::steady_clock::now() - last_progress >= std::chrono::seconds(1)) {
      const auto t = std::chrono::steady_clock::now();
      const double dt = std::chrono::duration<double>(t - last_progress).count();
      const std::uint64_t total = writer_store.frames_written();
      std::fprintf(stderr, "ground_recorder: %llu frames stored (%.0f/s), queued %zu, dropped %llu, part %s\n",
                   static_cast<unsigned long long>(total), static_cast<double>(total - frames_at_last_progress) / dt,
                   queue.size(), static_cast<unsigned long long>(queue.dropped()), writer_store.part_path().c_str());
      last_progress = t;
      frames_at_last_progress = total;
    }
  }
  g_stop = true;
  for (auto& can : cans) {
    if (can->thread.joinable()) can->thread.join();
  }
  writer_store.close();
  if (queue.dropped() > 0) {
    std::fprintf(stderr, "ground_recorder: %llu frames DROPPED: the store could not keep up (queue full)\n",
                 static_cast<unsigned long long>(queue.dropped()));
  }
  std::printf("stopped %llu dropped=%llu duplicates=%llu gaps=%llu\n",
              static_cast<unsigned long long>(writer_store.frames_written()),
              static_cast<unsigned long long>(queue.dropped()),
              static_cast<unsigned long long>(writer_store.duplicates_skipped()),
              static_cast<unsigned long long>(writer_store.gaps_recorded()));
  std::fflush(stdout);
  return rc;
}
