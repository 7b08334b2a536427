// socketcan: the one CAN transport of every C++ part of pixelrig (fsw, sim_bridge,
// cage_node, tools). A thin, strict layer over Linux SocketCAN raw sockets:
//
//   pixelrig::socketcan::Socket bus;
//   const Filter filters[] = {{0x100, 0x700}};            // accept 0x100-0x1ff only
//   if (Error e = bus.open("vcan0", filters, 1, Options{}); e != Error::none) {
//     fprintf(stderr, "%s\n", describe(e));               // e.g. no CAN in this kernel
//   }
//   Frame f;
//   Error e = bus.receive(f, /*timeout_ms=*/100);          // Error::timeout when idle
//
// Design rules, because flight code calls this from its control cycle:
// - never blocks longer than the timeout given; send() never blocks at all;
// - never allocates and never throws: every failure is an Error value;
// - every received frame carries the kernel's receive timestamp (SO_TIMESTAMPNS; SO_TIMESTAMP,
//   microseconds, where the socket layer refuses it, as qemu-user does);
// - controller error frames and bus-off arrive as typed errors, not as data frames;
// - there is no other transport: when the kernel has no CAN, open() says so
//   (Error::no_can_support) instead of silently falling back to something else.
// Classic CAN only (8-byte frames), as the bus definition in msgs/ requires.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace pixelrig::socketcan {

enum class Error : std::uint8_t {
  none,
  timeout,              // nothing arrived (receive) / no room appeared (send) in time
  would_block,          // send: the interface's transmit queue is full right now
  no_can_support,       // the kernel has no AF_CAN: run under ./pixelrig bus run
  no_such_interface,    // no network interface of that name
  interface_down,       // the interface exists but is down
  permission_denied,
  invalid_argument,     // e.g. an interface name too long, or too many filters
  frame_too_long,       // more than 8 data bytes for classic CAN: refused before sending
  invalid_identifier,   // identifier does not fit 11 (or 29) bits
  buffer_full,          // the kernel dropped the frame for lack of buffer (ENOBUFS)
  not_open,
  io_error,             // any other system error; see Socket::last_errno()
  // Typed controller errors, reported from CAN error frames (receive only):
  bus_off,
  controller_problem,   // error-passive / warning levels, overflows (see ErrorFrame)
  protocol_violation,
  transceiver_fault,
  no_ack,               // the frame was not acknowledged by any node
  lost_arbitration,
  bus_error,
  restarted,            // controller restarted after bus-off
  tx_timeout,
};

// Human-readable, with what to do where that is useful. Never nullptr.
const char* describe(Error error) noexcept;

struct Frame {
  std::uint32_t id = 0;        // 11-bit (or 29-bit if extended) identifier, no flag bits
  bool extended = false;
  bool remote = false;
  // An error frame, id = its CAN_ERR_* class bits, data = the detail bytes. A controller
  // makes its own; the rig sends them to inject bus faults. receive() gives them as typed
  // errors, never as frames; receive_batch(), for recorders of the whole bus, as frames.
  bool error = false;
  std::uint8_t length = 0;     // 0..8
  std::array<std::uint8_t, 8> data{};
  std::uint64_t timestamp_ns = 0;  // kernel receive time, CLOCK_REALTIME [ns]; 0 on send
};

// Details of the last controller error frame (valid after a typed controller error).
struct ErrorFrame {
  std::uint32_t error_class = 0;          // CAN_ERR_* bits of the error frame's id
  std::array<std::uint8_t, 8> data{};     // controller/protocol detail bytes
  std::uint64_t timestamp_ns = 0;
};

// Accept frames where (received_id & mask) == (id & mask), as SocketCAN's can_filter.
struct Filter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
};

struct Options {
  int receive_buffer_bytes = 0;   // 0: kernel default; a flood needs ~4 MiB
  bool receive_own_frames = false;
  bool report_error_frames = true;
  bool count_drops = false;       // SO_RXQ_OVFL: dropped() counts what the full buffer lost
};

class Socket {
 public:
  static constexpr std::size_t kMaxFilters = 32;

  Socket() noexcept = default;
  ~Socket();
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  Socket(Socket&& other) noexcept;
  Socket& operator=(Socket&& other) noexcept;

  // Opens a raw CAN socket bound to interface. filter_count == 0 accepts every frame.
  [[nodiscard]] Error open(const char* interface, const Filter* filters, std::size_t filter_count,
                           const Options& options) noexcept;
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }

  // Non-blocking: Error::would_block when the transmit queue is full.
  [[nodiscard]] Error send(const Frame& frame) noexcept;
  // Waits up to timeout_ms for room in the transmit queue.
  [[nodiscard]] Error send(const Frame& frame, int timeout_ms) noexcept;
  // Non-blocking, in order, in as few system calls as it can (sendmmsg, 32 frames each):
  // a step's frames cost one call, not one each. Returns how many were sent; when fewer
  // than count, error says why the next one was not (would_block when the queue filled).
  [[nodiscard]] std::size_t send_batch(const Frame* frames, std::size_t count, Error& error) noexcept;
  // Waits up to timeout_ms (0: poll once; negative: wait indefinitely) for one frame.
  // A controller error frame is returned as its typed Error (see last_error_frame()).
  [[nodiscard]] Error receive(Frame& frame, int timeout_ms) noexcept;
  // Non-blocking: every frame the socket holds, up to max, in as few system calls as it can
  // (recvmmsg, 32 each), error frames included as frames (error = true). For a recorder
  // that drains on a timer rather than waking for each frame. Returns how many; error is
  // none when the socket is empty (or max was reached), else why it stopped.
  [[nodiscard]] std::size_t receive_batch(Frame* frames, std::size_t max, Error& error) noexcept;
  // With Options::count_drops: frames the kernel dropped for this socket (its receive
  // buffer full) since it opened, as of the last frame received.
  std::uint32_t dropped() const noexcept { return dropped_; }

  const ErrorFrame& last_error_frame() const noexcept { return last_error_frame_; }
  int last_errno() const noexcept { return last_errno_; }
  int native_handle() const noexcept { return fd_; }
  //! After open() with report_error_frames: false if the socket layer refused the error
  //! filter (ENOPROTOOPT: qemu-user's, never a real kernel's); data frames still flow.
  bool error_frames_reported() const noexcept { return error_frames_reported_; }

 private:
  Error fail(int err) noexcept;
  Error receive_now(Frame& frame) noexcept;

  int fd_ = -1;
  int last_errno_ = 0;
  bool error_frames_reported_ = false;
  std::uint32_t dropped_ = 0;
  ErrorFrame last_error_frame_{};
};

}  // namespace pixelrig::socketcan
