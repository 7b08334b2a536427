// app tests: the whole application of each mission, in-process, on a FakePort fed with the
// plant's frames at the nominal rates (testing/mission_frames.hpp).
//  - NoHeapInTheCycleAfterStartUp: after start-up, hundreds of cycles with housekeeping,
//    events, telecommands (MAC included), parameter changes handed to persistence, mode
//    changes and firing allocate nothing: neither operator new (heap_guard) nor OpenSSL
//    (CRYPTO_set_mem_functions counter).
//  - the Cube-de-ALPS telecommand flow end to end: set-mode, arm, fire-enable -> VatCommand
//    fires; a forged command does not.
//  - parameters survive a restart (the service thread's file, read by a new application).
//  - determinism: the same frames give the same output frames (bar the measured cycle times).
//  - BuildInfo in the first cycle and every 100th carries the running binary's identity and
//    the boot count; the boot counter is cleared once after boot.healthy_cycles trusted
//    cycles (BootConfirmed once), and not while a trust fault is latched.
#include "application.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "build_info.hpp"

#include "controller_rig.hpp"
#include "fake_port.hpp"
#include "heap_guard.hpp"
#include "mission_frames.hpp"
#include "openssl_allocation_counter.hpp"

namespace fsw = pixelrig::fsw;
namespace msgs = pixelrig::msgs;
using fsw::testing::FakePort;
using fsw::testing::FakeTime;

namespace {

std::string temp_params() {
  char tmpl[] = "/tmp/fsw-app-XXXXXX";
  return std::string(mkdtemp(tmpl)) + "/fsw.params";
}

struct Harness {
  explicit Harness(const std::string& mission, std::string params = temp_params(), const fsw::BootCount& boot = {},
                   std::uint32_t healthy_cycles = 0)
      : config(fsw::testing::mission_config(mission)), port(&time) {
    cl.mission = mission;
    cl.params_file = std::move(params);
    if (healthy_cycles > 0) config.healthy_cycles = healthy_cycles;
    app = std::make_unique<fsw::Application>(config, cl, fsw::testing::development_key(), port, time, boot);
    app->set_log(false);
  }
  fsw::FswConfig config;
  fsw::CommandLine cl;
  FakeTime time;
  FakePort port;
  std::unique_ptr<fsw::Application> app;
  std::uint32_t step = 0;
  std::uint32_t sequence = 1000;
  fsw::testing::StepInputs inputs;
  std::vector<fsw::Frame> extra;

  void queue_step() {
    for (const fsw::Frame& f : extra) port.queue(f);
    extra.clear();
    for (const fsw::Frame& f : fsw::testing::plant_step(config.mission_name, step++, inputs)) port.queue(f);
  }
  void tc(std::uint8_t opcode, double value = 0.0, std::uint16_t argument_id = 0) {
    for (const fsw::Frame& f : fsw::testing::signed_telecommand(++sequence, opcode, value, argument_id)) {
      extra.push_back(f);
    }
  }
  //! Runs one queued step; returns what fsw sent in it.
  std::vector<fsw::Frame> cycle() {
    port.sent.clear();
    EXPECT_TRUE(app->run_cycle(nullptr));
    return port.sent;
  }
  std::vector<fsw::Frame> run_step() {
    queue_step();
    return cycle();
  }
};

template <class M>
std::vector<M> decoded(const std::vector<fsw::Frame>& frames) {
  std::vector<M> out;
  for (const fsw::Frame& f : frames) {
    M m;
    if (f.id == M::frame_id && m.unpack(f.data.data(), f.length)) out.push_back(m);
  }
  return out;
}

}  // namespace

TEST(AppHeap, NoHeapInTheCycleAfterStartUp) {
  ASSERT_TRUE(fsw::testing::g_openssl_counter_installed);
  for (const char* mission : {"cubedealps", "hexsat", "pogsat"}) {
    Harness h(mission);
    // Start-up: the first cycles (boot, the first telecommand) may touch lazily
    // initialised state; then the steady state is measured.
    for (int k = 0; k < 20; ++k) h.run_step();
    const std::uint16_t p_id = h.app->parameters().decl(h.app->parameters().bind("bdot_gain_scale")).id;
    h.tc(0);
    h.run_step();
    // Pre-build every step's frames (the test's vectors are not the cycle's).
    const int steps = 300;
    for (int k = 0; k < steps; ++k) {
      if (k == 5) h.tc(static_cast<std::uint8_t>(fsw::Opcode::kArm));
      if (k == 6) h.tc(static_cast<std::uint8_t>(fsw::Opcode::kFireEnable));
      if (k == 7 && h.config.mission == fsw::Mission::kCubeDeAlps) h.tc(1, 3.0);
      if (k == 7 && h.config.mission == fsw::Mission::kHexSat) h.tc(1, 4.0);
      if (k == 7 && h.config.mission == fsw::Mission::kPogSat) h.tc(1, 6.0);
      if (k % 50 == 20) h.tc(2, 1.0 + 0.01 * k, p_id);             // parameter -> persistence hand-off
      if (k % 50 == 30) h.tc(0, 0.0);                              // no-op
      if (k % 50 == 40) {                                          // a forged one
        auto forged = fsw::testing::signed_telecommand(++h.sequence, 0, 0.0, 0, fsw::testing::development_key());
        forged[2].data[0] ^= 0xFF;
        for (const auto& f : forged) h.extra.push_back(f);
      }
      if (k % 25 == 0) h.extra.push_back(fsw::testing::raw(0x7F3, 8));     // unknown
      if (k % 25 == 1) h.extra.push_back(fsw::testing::raw(0x100, 3));     // wrong length
      h.queue_step();
    }
    h.port.sent.reserve(static_cast<std::size_t>(steps) * 64);
    const std::size_t openssl_before = fsw::testing::openssl_allocations();
    pixelrig::testing::HeapGuard guard;
    for (int k = 0; k < steps; ++k) ASSERT_TRUE(h.app->run_cycle(nullptr));
    EXPECT_EQ(guard.allocations(), 0u) << mission;
    EXPECT_EQ(fsw::testing::openssl_allocations() - openssl_before, 0u) << mission;
    // The window did exercise what it should have.
    EXPECT_GE(h.app->telecommands().counters().accepted, 8u) << mission;
    EXPECT_GE(h.app->telecommands().counters().rejected, 5u) << mission;
    EXPECT_TRUE(h.app->persistence().writes() == 0);  // handed over, not written (no service thread)
    EXPECT_GE(decoded<msgs::HkMode>(h.port.sent).size(), 29u) << mission;
    EXPECT_GE(decoded<msgs::Event>(h.port.sent).size(), 10u) << mission;
    EXPECT_GT(h.app->modes().transitions(), 1u) << mission;
    // ... and the thrusting paths ran inside the window.
    if (h.config.mission == fsw::Mission::kHexSat) {
      EXPECT_EQ(h.app->modes().mode(), fsw::Mode::kNadirPointing);
      EXPECT_GT(decoded<msgs::DupsFireCommand>(h.port.sent).size(), 100u);
    }
    if (h.config.mission == fsw::Mission::kCubeDeAlps) {
      std::size_t fired = 0;
      for (const auto& c : decoded<msgs::VatCommand>(h.port.sent)) fired += c.quadrant_face1 < 4;
      EXPECT_GT(fired, 100u);
    }
    if (h.config.mission == fsw::Mission::kPogSat) {
      EXPECT_EQ(h.app->modes().mode(), fsw::Mode::kOrbitLowering);
      EXPECT_GE(decoded<msgs::HallCommand>(h.port.sent).size(), static_cast<std::size_t>(steps));
    }
  }
}

TEST(AppCubeDeAlps, TelecommandFlowFiresAndForgeriesDoNot) {
  Harness h("cubedealps");
  auto fires = [](const std::vector<fsw::Frame>& sent) {
    for (const auto& c : decoded<msgs::VatCommand>(sent)) {
      if (c.quadrant_face1 < 4) return true;
    }
    return false;
  };
  for (int k = 0; k < 12; ++k) EXPECT_FALSE(fires(h.run_step()));
  EXPECT_EQ(h.app->modes().mode(), fsw::Mode::kSafe);
  auto forged = fsw::testing::signed_telecommand(5000, 1, 3.0, 0, fsw::testing::development_key());
  forged[1].data[4] ^= 1;  // altered argument
  for (const auto& f : forged) h.extra.push_back(f);
  std::vector<fsw::Frame> sent = h.run_step();
  ASSERT_EQ(decoded<msgs::TcAck>(sent).size(), 1u);
  EXPECT_EQ(decoded<msgs::TcAck>(sent)[0].result, 1);  // bad MAC
  EXPECT_EQ(h.app->modes().mode(), fsw::Mode::kSafe);
  h.tc(1, 3.0);  // set mode vat_deorbit
  h.tc(3);       // arm
  h.tc(4);       // fire enable
  sent = h.run_step();
  const auto acks = decoded<msgs::TcAck>(sent);
  ASSERT_EQ(acks.size(), 3u);
  for (const auto& a : acks) EXPECT_EQ(a.result, 0);
  EXPECT_EQ(h.app->modes().mode(), fsw::Mode::kVatDeorbit);
  EXPECT_TRUE(fires(sent));
  EXPECT_TRUE(fires(h.run_step()));
}

TEST(AppParameters, SurviveARestart) {
  const std::string params = temp_params();
  const std::uint16_t id = 1;  // sn_firing
  std::uint32_t last_sequence = 0;
  {
    Harness h("cubedealps", params);
    for (int k = 0; k < 3; ++k) h.run_step();
    h.tc(2, 2.5, id);
    h.run_step();
    EXPECT_EQ(h.app->parameters().value(0), 2.5);
    last_sequence = h.app->state().tc_sequence;
    while (h.app->service_once()) {
    }
    EXPECT_EQ(h.app->persistence().writes(), 1u);
  }
  Harness again("cubedealps", params);
  EXPECT_EQ(again.app->boot_load().main, fsw::LoadStatus::kOk);
  EXPECT_EQ(again.app->parameters().value(0), 2.5);
  EXPECT_EQ(again.app->state().tc_sequence, last_sequence);
  // A corrupt file: an event, the fault bit, and parameters and sequence from the backup.
  std::FILE* f = std::fopen(params.c_str(), "r+");
  ASSERT_NE(f, nullptr);
  std::fseek(f, 40, SEEK_SET);
  std::fputs("garbage", f);
  std::fclose(f);
  Harness corrupt("cubedealps", params);
  EXPECT_EQ(corrupt.app->boot_load().main, fsw::LoadStatus::kBadChecksum);
  EXPECT_TRUE(corrupt.app->boot_load().loaded_from_backup);
  EXPECT_EQ(corrupt.app->parameters().value(0), 2.5);
  EXPECT_EQ(corrupt.app->state().tc_sequence, last_sequence);
  EXPECT_NE(corrupt.app->modes().faults() & static_cast<std::uint8_t>(fsw::Fault::kParameters), 0);
}

TEST(AppDeterminism, SameFramesSameOutput) {
  auto run = [](const char* mission) {
    Harness h(mission, "/tmp/fsw-determinism-" + std::string(mission) + std::to_string(::getpid()));
    std::vector<std::string> out;
    for (int k = 0; k < 60; ++k) {
      if (k == 15) h.tc(3);
      if (k == 16) h.tc(4);
      for (const auto& f : h.run_step()) {
        // The measured cycle time is the one thing that differs run to run.
        if (f.id == msgs::StepAck::frame_id || f.id == msgs::HkCycle::frame_id) continue;
        out.emplace_back(reinterpret_cast<const char*>(f.data.data()), f.length);
        out.back() += std::to_string(f.id);
      }
    }
    return out;
  };
  for (const char* m : {"cubedealps", "hexsat", "pogsat"}) EXPECT_EQ(run(m), run(m)) << m;
}

namespace {
std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t events_named(const std::vector<fsw::Frame>& sent, fsw::EventId id) {
  std::size_t n = 0;
  for (const msgs::Event& e : decoded<msgs::Event>(sent)) n += e.event_id == static_cast<double>(id) ? 1 : 0;
  return n;
}
}  // namespace

TEST(AppBuildInfo, TheRunningBuildAndItsBootCountConfirmedOnce) {
  const std::string path = temp_params() + ".boot_count";
  std::ofstream(path) << "3\n";
  Harness h("pogsat", temp_params(), fsw::read_boot_count(path), 25);
  const std::vector<msgs::BuildInfo> first = decoded<msgs::BuildInfo>(h.run_step());
  ASSERT_EQ(first.size(), 1u) << "BuildInfo in the first cycle";
  const fsw::build_info::Identity id = fsw::build_info::running();
  EXPECT_EQ(first[0].build_id_prefix, fsw::build_info::prefix24(id.build_id));
  EXPECT_EQ(first[0].commit_prefix, fsw::build_info::hex_prefix(id.compiled.commit, 4));
  EXPECT_EQ(first[0].version_major, id.numbers.major);
  EXPECT_EQ(first[0].version_minor, id.numbers.minor);
  EXPECT_EQ(first[0].dirty, id.compiled.dirty ? 1 : 0);
  EXPECT_EQ(first[0].slot, 0) << "a test binary runs from no slot";
  EXPECT_EQ(first[0].boot_count, 3);
  std::size_t infos = first.size(), confirmed = 0;
  for (int k = 1; k < 250; ++k) {
    const std::vector<fsw::Frame> sent = h.run_step();
    for (const msgs::BuildInfo& b : decoded<msgs::BuildInfo>(sent)) {
      ++infos;
      EXPECT_EQ(b.boot_count, 3) << "the count this boot started with, also after clearing";
    }
    confirmed += events_named(sent, fsw::EventId::kBootConfirmed);
    if (k < 24) {
      EXPECT_EQ(file_text(path), "3\n") << k;
    }
    while (h.app->service_once()) {
    }
  }
  EXPECT_EQ(infos, 3u) << "cycles 0, 100 and 200";
  EXPECT_EQ(confirmed, 1u);
  EXPECT_EQ(file_text(path), "0\n");
  EXPECT_TRUE(h.app->boot_confirmation().confirmed());
}

TEST(AppBuildInfo, NoConfirmationWhileATrustFaultIsLatched) {
  const std::string params = temp_params();
  std::ofstream(params) << "format 1\ngarbage\n";  // a corrupt parameter file: Fault::kParameters
  const std::string path = params + ".boot_count";
  std::ofstream(path) << "1\n";
  Harness h("cubedealps", params, fsw::read_boot_count(path), 20);
  ASSERT_NE(h.app->modes().faults() & static_cast<std::uint8_t>(fsw::Fault::kParameters), 0);
  for (int k = 0; k < 60; ++k) {
    h.run_step();
    while (h.app->service_once()) {
    }
  }
  EXPECT_EQ(file_text(path), "1\n") << "a build that could not read its own state is not confirmed";
  h.tc(static_cast<std::uint8_t>(fsw::Opcode::kClearFaults));
  std::size_t confirmed = 0;
  for (int k = 0; k < 40; ++k) {
    confirmed += events_named(h.run_step(), fsw::EventId::kBootConfirmed);
    while (h.app->service_once()) {
    }
  }
  EXPECT_EQ(confirmed, 1u);
  EXPECT_EQ(file_text(path), "0\n");
}

// The propellant book survives a restart: what the DupsStatus reports made of the book is
// in the parameter file within kBookIntervalS, a new fsw starts from it (PropellantBookLoaded)
// and the same reports then agree with it -- where an fsw that forgot would take every one
// of them for a mismatch. A book of another plate is refused and the table starts full.
TEST(AppPropellantBook, AHexSatRestartKeepsWhatWasSpent) {
  const std::string params = temp_params();
  const double full_kg = fsw::testing::mission_config("hexsat").dups->scheduler.spacecraft.pixel_mass_kg;
  const std::size_t steps = 120;  // past one book interval at 10 Hz
  std::size_t mismatches_first = 0;
  {
    Harness h("hexsat", params);
    h.inputs.dups_fuel_pct = 90.0;
    for (std::size_t k = 0; k < steps; ++k) mismatches_first += events_named(h.run_step(), fsw::EventId::kPropellantMismatch);
    while (h.app->service_once()) {
    }
    EXPECT_GE(h.app->persistence().writes(), 1u);
    h.app->flush();  // as fsw's SIGTERM: the book of the last step
    EXPECT_NEAR(h.app->dups()->scheduler().table().pixel(13).fuel_kg, 0.90 * full_kg, 1e-12);
  }
  EXPECT_GT(mismatches_first, 10u) << "the reports (90 %) disagree with a full book";
  std::ifstream file(params);  // 90 % everywhere the reports reached
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_NE(text.str().find("\npixel 13 0.899999976 0\n"), std::string::npos) << text.str().substr(0, 400);
  Harness again("hexsat", params);
  again.inputs.dups_fuel_pct = 90.0;
  EXPECT_EQ(again.app->boot_load().main, fsw::LoadStatus::kOk);
  const auto& table = again.app->dups()->scheduler().table();
  EXPECT_NEAR(table.pixel(13).fuel_kg, 0.90 * full_kg, 1e-7 * full_kg);  // a float of a full pixel
  std::size_t loaded = 0, mismatches_again = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    const std::vector<fsw::Frame> sent = again.run_step();
    loaded += events_named(sent, fsw::EventId::kPropellantBookLoaded);
    mismatches_again += events_named(sent, fsw::EventId::kPropellantMismatch);
  }
  EXPECT_EQ(loaded, 1u);
  EXPECT_EQ(mismatches_again, 0u);

  // Another plate's book (10 pixels): refused, the table full.
  const std::string other = temp_params();
  std::string body = "format 2\nmission hexsat\ntc_sequence 0\nhall_deorbit 0\nbook 10 1\npixel 3 0.5 0\nend 0\n";
  char crc[32];
  std::snprintf(crc, sizeof crc, "crc32 %08x\n", fsw::crc32(body.data(), body.size()));
  std::ofstream(other) << body << crc;
  Harness refused("hexsat", other);
  EXPECT_EQ(refused.app->boot_load().main, fsw::LoadStatus::kOk);
  EXPECT_EQ(refused.app->dups()->scheduler().table().pixel(3).fuel_kg, full_kg);
  EXPECT_EQ(events_named(refused.run_step(), fsw::EventId::kPropellantBookRefused), 1u);
}
