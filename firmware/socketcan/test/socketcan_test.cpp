// socketcan against the kernel's real vcan driver: needs vcan0 and vcan1 up and root
// (for `ip link`), which ./pixelrig test provides by running this under bus/vcan-run.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <sys/utsname.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <ctime>

#include "heap_guard.hpp"
#include "socketcan.hpp"

using namespace pixelrig::socketcan;

namespace {

std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000u + static_cast<std::uint64_t>(ts.tv_nsec);
}

Frame make_frame(std::uint32_t id, std::uint8_t length, std::uint8_t seed = 0) {
  Frame f;
  f.id = id;
  f.length = length;
  for (std::uint8_t i = 0; i < length; ++i) f.data[i] = static_cast<std::uint8_t>(seed + i * 17);
  return f;
}

// Drains frames already queued (other tests' traffic) so each test sees only its own.
void drain(Socket& s) {
  Frame f;
  while (s.receive(f, 0) == Error::none) {
  }
}

class VcanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(tx_.open("vcan0", nullptr, 0, Options{}), Error::none)
        << "vcan0 is needed: run under ./pixelrig bus run -- ... (" << describe(Error::no_such_interface) << ")";
  }
  Socket tx_;
};

}  // namespace

TEST(SocketcanKernel, NamesTheKernelThatRunsTheBusTests) {
  utsname u{};
  ASSERT_EQ(uname(&u), 0);
  ::testing::Test::RecordProperty("kernel", u.release);
  std::printf("vcan tests run on kernel %s\n", u.release);
}

TEST_F(VcanTest, SendsAndReceivesWithKernelTimestamp) {
  Socket rx;
  ASSERT_EQ(rx.open("vcan0", nullptr, 0, Options{}), Error::none);
  drain(rx);
  const std::uint64_t before = realtime_ns();
  const Frame sent = make_frame(0x123, 8, 3);
  ASSERT_EQ(tx_.send(sent), Error::none);
  Frame got;
  ASSERT_EQ(rx.receive(got, 1000), Error::none);
  const std::uint64_t after = realtime_ns();
  EXPECT_EQ(got.id, 0x123u);
  EXPECT_EQ(got.length, 8u);
  EXPECT_EQ(got.data, sent.data);
  EXPECT_FALSE(got.extended);
  EXPECT_GE(got.timestamp_ns, before);
  EXPECT_LE(got.timestamp_ns, after);
}

TEST_F(VcanTest, ExtendedAndShortFramesKeepTheirShape) {
  Socket rx;
  ASSERT_EQ(rx.open("vcan0", nullptr, 0, Options{}), Error::none);
  drain(rx);
  Frame ext = make_frame(0x1abcdef, 3, 9);
  ext.extended = true;
  ASSERT_EQ(tx_.send(ext), Error::none);
  ASSERT_EQ(tx_.send(make_frame(0x7ff, 0)), Error::none);
  Frame got;
  ASSERT_EQ(rx.receive(got, 1000), Error::none);
  EXPECT_TRUE(got.extended);
  EXPECT_EQ(got.id, 0x1abcdefu);
  EXPECT_EQ(got.length, 3u);
  EXPECT_EQ(got.data, ext.data);
  ASSERT_EQ(rx.receive(got, 1000), Error::none);
  EXPECT_EQ(got.id, 0x7ffu);
  EXPECT_EQ(got.length, 0u);
}

TEST_F(VcanTest, FiltersAcceptOnlyMatchingIdentifiers) {
  const Filter sensors[] = {{0x100, 0x780, false}};  // 0x100-0x17f
  Socket rx;
  ASSERT_EQ(rx.open("vcan0", sensors, 1, Options{}), Error::none);
  drain(rx);
  for (std::uint32_t id : {0x050u, 0x100u, 0x17fu, 0x180u, 0x200u}) {
    ASSERT_EQ(tx_.send(make_frame(id, 2)), Error::none);
  }
  Frame ext = make_frame(0x100, 1);
  ext.extended = true;  // same low bits, but a 29-bit frame: must not pass an 11-bit filter
  ASSERT_EQ(tx_.send(ext), Error::none);
  Frame got;
  ASSERT_EQ(rx.receive(got, 1000), Error::none);
  EXPECT_EQ(got.id, 0x100u);
  ASSERT_EQ(rx.receive(got, 1000), Error::none);
  EXPECT_EQ(got.id, 0x17fu);
  EXPECT_EQ(rx.receive(got, 100), Error::timeout);
}

TEST_F(VcanTest, ReceiveTimesOutWhenTheBusIsIdle) {
  const Filter nothing[] = {{0x5a5, 0x7ff, false}};
  Socket rx;
  ASSERT_EQ(rx.open("vcan0", nothing, 1, Options{}), Error::none);
  Frame got;
  EXPECT_EQ(rx.receive(got, 0), Error::timeout);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(rx.receive(got, 50), Error::timeout);
  const auto waited = std::chrono::steady_clock::now() - start;
  EXPECT_GE(waited, std::chrono::milliseconds(45));  // it did wait (lower bound only)
}

TEST_F(VcanTest, OversizeFrameAndBadIdentifierAreRefusedBeforeSending) {
  Socket rx;
  ASSERT_EQ(rx.open("vcan0", nullptr, 0, Options{}), Error::none);
  drain(rx);
  Frame big = make_frame(0x123, 8);
  big.length = 9;
  EXPECT_EQ(tx_.send(big), Error::frame_too_long);
  EXPECT_EQ(tx_.send(make_frame(0x800, 1)), Error::invalid_identifier);
  Frame got;
  EXPECT_EQ(rx.receive(got, 100), Error::timeout) << "a refused frame must not reach the bus";
}

TEST(SocketcanInterface, MissingInterfaceIsATypedError) {
  Socket s;
  EXPECT_EQ(s.open("vcan9", nullptr, 0, Options{}), Error::no_such_interface);
  EXPECT_FALSE(s.is_open());
  EXPECT_EQ(s.open("an-interface-name-too-long", nullptr, 0, Options{}), Error::invalid_argument);
  Frame f;
  EXPECT_EQ(s.send(f), Error::not_open);
  EXPECT_EQ(s.receive(f, 0), Error::not_open);
}

TEST(SocketcanInterface, ClosedInterfaceIsReportedOnOpenAndSend) {
  Socket s;
  ASSERT_EQ(s.open("vcan1", nullptr, 0, Options{}), Error::none);
  ASSERT_EQ(std::system("ip link set dev vcan1 down"), 0);
  const Error on_send = s.send(make_frame(0x10, 1));
  Socket late;
  const Error on_open = late.open("vcan1", nullptr, 0, Options{});
  ASSERT_EQ(std::system("ip link set dev vcan1 up"), 0);
  EXPECT_EQ(on_send, Error::interface_down);
  EXPECT_EQ(on_open, Error::interface_down);
  EXPECT_EQ(s.send(make_frame(0x10, 1)), Error::none) << "works again once the link is up";
}

TEST(SocketcanErrors, ControllerErrorFramesArriveAsTypedErrors) {
  // vcan has no controller, so an error frame is injected the way a controller driver
  // would deliver it; the receiver must report it as bus-off, not as data.
  Socket rx;
  ASSERT_EQ(rx.open("vcan0", nullptr, 0, Options{}), Error::none);
  EXPECT_TRUE(rx.error_frames_reported()) << "a real kernel accepts the error filter";
  drain(rx);
  Socket tx;
  ASSERT_EQ(tx.open("vcan0", nullptr, 0, Options{}), Error::none);
  can_frame raw{};
  raw.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  raw.can_dlc = CAN_ERR_DLC;
  ASSERT_EQ(::send(tx.native_handle(), &raw, sizeof raw, 0), static_cast<ssize_t>(sizeof raw));
  raw.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  raw.data[1] = CAN_ERR_CRTL_RX_PASSIVE;
  ASSERT_EQ(::send(tx.native_handle(), &raw, sizeof raw, 0), static_cast<ssize_t>(sizeof raw));
  Frame got;
  EXPECT_EQ(rx.receive(got, 1000), Error::bus_off);
  EXPECT_EQ(rx.last_error_frame().error_class, static_cast<std::uint32_t>(CAN_ERR_BUSOFF));
  EXPECT_EQ(rx.receive(got, 1000), Error::controller_problem);
  EXPECT_EQ(rx.last_error_frame().data[1], CAN_ERR_CRTL_RX_PASSIVE);

  // The same through the API, as the plant injects a bus fault: one alone and in a batch.
  Frame error;
  error.error = true;
  error.id = CAN_ERR_PROT;
  error.length = CAN_ERR_DLC;
  ASSERT_EQ(tx.send(error), Error::none);
  EXPECT_EQ(rx.receive(got, 1000), Error::protocol_violation);
  const Frame batch[] = {make_frame(0x10, 1), error};
  Error batch_error = Error::none;
  ASSERT_EQ(tx.send_batch(batch, 2, batch_error), 2u) << describe(batch_error);
  EXPECT_EQ(rx.receive(got, 1000), Error::none);
  EXPECT_EQ(rx.receive(got, 1000), Error::protocol_violation);
  error.id = CAN_ERR_MASK + 1;
  EXPECT_EQ(tx.send(error), Error::invalid_identifier);

  Socket quiet;  // a socket that did not ask for error frames never sees them
  Options no_errors;
  no_errors.report_error_frames = false;
  ASSERT_EQ(quiet.open("vcan0", nullptr, 0, no_errors), Error::none);
  EXPECT_FALSE(quiet.error_frames_reported());
  ASSERT_EQ(::send(tx.native_handle(), &raw, sizeof raw, 0), static_cast<ssize_t>(sizeof raw));
  EXPECT_EQ(quiet.receive(got, 100), Error::timeout);
}

TEST_F(VcanTest, BatchArrivesWholeAndInOrderAcrossChunks) {
  Options big_buffer;
  big_buffer.receive_buffer_bytes = 1 << 20;
  Socket rx;
  ASSERT_EQ(rx.open("vcan0", nullptr, 0, big_buffer), Error::none);
  drain(rx);
  std::array<Frame, 70> batch{};  // more than one sendmmsg chunk (32)
  for (std::size_t i = 0; i < batch.size(); ++i) batch[i] = make_frame(0x200 + static_cast<std::uint32_t>(i), 8, static_cast<std::uint8_t>(i));
  batch[5].extended = true;
  batch[5].id = 0x1ABCDEF;
  pixelrig::testing::HeapGuard guard;
  Error e = Error::io_error;
  ASSERT_EQ(tx_.send_batch(batch.data(), batch.size(), e), batch.size());
  EXPECT_EQ(e, Error::none);
  EXPECT_EQ(guard.allocations(), 0u);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    Frame got;
    ASSERT_EQ(rx.receive(got, 1000), Error::none) << "frame " << i;
    EXPECT_EQ(got.id, batch[i].id);
    EXPECT_EQ(got.extended, batch[i].extended);
    EXPECT_EQ(got.data, batch[i].data);
  }
}

TEST_F(VcanTest, BatchStopsBeforeABadFrameAndSaysWhy) {
  Socket rx;
  ASSERT_EQ(rx.open("vcan0", nullptr, 0, Options{}), Error::none);
  drain(rx);
  std::array<Frame, 4> batch{make_frame(0x101, 2), make_frame(0x102, 2), make_frame(0x800, 2), make_frame(0x104, 2)};
  Error e = Error::none;
  EXPECT_EQ(tx_.send_batch(batch.data(), batch.size(), e), 2u);
  EXPECT_EQ(e, Error::invalid_identifier);
  Frame got;
  ASSERT_EQ(rx.receive(got, 1000), Error::none);
  EXPECT_EQ(got.id, 0x101u);
  ASSERT_EQ(rx.receive(got, 1000), Error::none);
  EXPECT_EQ(got.id, 0x102u);
  EXPECT_EQ(rx.receive(got, 100), Error::timeout) << "nothing after the refused frame";
  Socket closed;
  EXPECT_EQ(closed.send_batch(batch.data(), 1, e), 0u);
  EXPECT_EQ(e, Error::not_open);
}

TEST_F(VcanTest, SendAndReceiveDoNotAllocate) {
  Options big_buffer;
  big_buffer.receive_buffer_bytes = 1 << 20;
  Socket rx;
  ASSERT_EQ(rx.open("vcan0", nullptr, 0, big_buffer), Error::none);
  drain(rx);
  pixelrig::testing::HeapGuard guard;
  Frame got;
  for (int i = 0; i < 200; ++i) {
    ASSERT_EQ(tx_.send(make_frame(0x321, 8, static_cast<std::uint8_t>(i)), 100), Error::none);
    ASSERT_EQ(rx.receive(got, 1000), Error::none);
    ASSERT_EQ(got.data[0], static_cast<std::uint8_t>(i));
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

TEST_F(VcanTest, MovedSocketKeepsWorking) {
  Socket a;
  ASSERT_EQ(a.open("vcan0", nullptr, 0, Options{}), Error::none);
  drain(a);
  Socket b = std::move(a);
  EXPECT_FALSE(a.is_open());
  ASSERT_EQ(tx_.send(make_frame(0x42, 1)), Error::none);
  Frame got;
  EXPECT_EQ(b.receive(got, 1000), Error::none);
  EXPECT_EQ(got.id, 0x42u);
}

TEST_F(VcanTest, OwnFramesArriveOnlyWhenAskedFor) {
  // receive_own_frames = false sets nothing (the kernel's default): it must still hold.
  Socket plain;
  ASSERT_EQ(plain.open("vcan0", nullptr, 0, Options{}), Error::none);
  Options own;
  own.receive_own_frames = true;
  Socket echo;
  ASSERT_EQ(echo.open("vcan0", nullptr, 0, own), Error::none);
  drain(plain);
  drain(echo);
  Frame got;
  ASSERT_EQ(plain.send(make_frame(0x321, 2)), Error::none);
  EXPECT_EQ(plain.receive(got, 100), Error::timeout) << "a plain socket got its own frame back";
  ASSERT_EQ(echo.receive(got, 1000), Error::none);  // another socket sees it
  EXPECT_EQ(got.id, 0x321u);
  ASSERT_EQ(echo.send(make_frame(0x322, 2)), Error::none);
  ASSERT_EQ(echo.receive(got, 1000), Error::none) << "receive_own_frames: its own frame comes back";
  EXPECT_EQ(got.id, 0x322u);
}
