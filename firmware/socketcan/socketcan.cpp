#include "socketcan.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>

namespace pixelrig::socketcan {

namespace {

Error from_errno(int err) noexcept {
  switch (err) {
    case EAFNOSUPPORT:
    case EPROTONOSUPPORT: return Error::no_can_support;
    case ENODEV:
    case ENXIO: return Error::no_such_interface;
    case ENETDOWN: return Error::interface_down;
    case EACCES:
    case EPERM: return Error::permission_denied;
    case EINVAL: return Error::invalid_argument;
    case EAGAIN: return Error::would_block;
    case ENOBUFS: return Error::buffer_full;
    case EMSGSIZE: return Error::frame_too_long;
    default: return Error::io_error;
  }
}

// The most severe condition an error frame reports comes first: bus-off silences the node.
Error classify(canid_t error_class) noexcept {
  if (error_class & CAN_ERR_BUSOFF) return Error::bus_off;
  if (error_class & CAN_ERR_RESTARTED) return Error::restarted;
  if (error_class & CAN_ERR_TRX) return Error::transceiver_fault;
  if (error_class & CAN_ERR_CRTL) return Error::controller_problem;
  if (error_class & CAN_ERR_PROT) return Error::protocol_violation;
  if (error_class & CAN_ERR_ACK) return Error::no_ack;
  if (error_class & CAN_ERR_LOSTARB) return Error::lost_arbitration;
  if (error_class & CAN_ERR_TX_TIMEOUT) return Error::tx_timeout;
  return Error::bus_error;
}

}  // namespace

const char* describe(Error error) noexcept {
  switch (error) {
    case Error::none: return "no error";
    case Error::timeout: return "timed out";
    case Error::would_block: return "transmit queue full (would block)";
    case Error::no_can_support:
      return "this kernel has no CAN support (AF_CAN unavailable): run the command under "
             "./pixelrig bus run -- ..., which provides vcan0/vcan1 natively or in a VM";
    case Error::no_such_interface:
      return "no such CAN interface (is vcan0 set up? ./pixelrig bus run -- ... does it)";
    case Error::interface_down: return "CAN interface is down";
    case Error::permission_denied: return "permission denied";
    case Error::invalid_argument: return "invalid argument (interface name or filters)";
    case Error::frame_too_long: return "frame longer than 8 data bytes: classic CAN only";
    case Error::invalid_identifier: return "identifier does not fit 11 bits (29 if extended)";
    case Error::buffer_full: return "no buffer space: the kernel dropped the frame";
    case Error::not_open: return "socket is not open";
    case Error::io_error: return "system error on the CAN socket";
    case Error::bus_off: return "controller is bus-off";
    case Error::controller_problem: return "controller problem (error-passive, warning or overflow)";
    case Error::protocol_violation: return "CAN protocol violation";
    case Error::transceiver_fault: return "transceiver fault";
    case Error::no_ack: return "no acknowledgement on the bus";
    case Error::lost_arbitration: return "lost arbitration";
    case Error::bus_error: return "bus error";
    case Error::restarted: return "controller restarted after bus-off";
    case Error::tx_timeout: return "transmit timeout";
  }
  return "unknown error";
}

Socket::~Socket() { close(); }

Socket::Socket(Socket&& other) noexcept
    : fd_(other.fd_), last_errno_(other.last_errno_), last_error_frame_(other.last_error_frame_) {
  other.fd_ = -1;
}

Socket& Socket::operator=(Socket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    last_errno_ = other.last_errno_;
    last_error_frame_ = other.last_error_frame_;
    other.fd_ = -1;
  }
  return *this;
}

Error Socket::fail(int err) noexcept {
  last_errno_ = err;
  return from_errno(err);
}

void Socket::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Error Socket::open(const char* interface, const Filter* filters, std::size_t filter_count,
                   const Options& options) noexcept {
  close();
  if (interface == nullptr || std::strlen(interface) >= IFNAMSIZ || filter_count > kMaxFilters) {
    return Error::invalid_argument;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return fail(errno);

  // Look the interface up on the CAN socket itself: if_nametoindex would need another socket.
  ifreq request{};
  std::strncpy(request.ifr_name, interface, IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &request) < 0) {
    const int err = errno;
    ::close(fd);
    return fail(err == ENODEV ? ENODEV : err);
  }

  can_filter kernel_filters[kMaxFilters];
  for (std::size_t i = 0; i < filter_count; ++i) {
    kernel_filters[i].can_id = filters[i].id | (filters[i].extended ? CAN_EFF_FLAG : 0u);
    // Matching the EFF flag keeps an 11-bit filter from accepting 29-bit frames.
    kernel_filters[i].can_mask = filters[i].mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  const int one = 1;
  const can_err_mask_t error_mask = CAN_ERR_MASK;
  const int own = 1;
  // CAN_RAW options are set only where they differ from a new raw socket's (no error frames,
  // no own frames, receive everything), because qemu-user, which runs the aarch64 flight
  // build on the rig, refuses every SOL_CAN_RAW option with ENOPROTOOPT. Error frames are
  // then the one thing lost, and error_frames_reported() says so; a real kernel never refuses.
  error_frames_reported_ = false;
  bool ok = (filter_count == 0 ||
             ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kernel_filters,
                          static_cast<socklen_t>(filter_count * sizeof(can_filter))) == 0) &&
            (!options.receive_own_frames ||
             ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) == 0);
  // Nanosecond receive stamps; qemu-user knows only the microsecond SO_TIMESTAMP.
  if (ok && ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) != 0) {
    ok = errno == ENOPROTOOPT && ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof one) == 0;
  }
  if (ok && options.report_error_frames) {
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &error_mask, sizeof error_mask) == 0) {
      error_frames_reported_ = true;
    } else {
      ok = errno == ENOPROTOOPT;
    }
  }
  if (ok && options.count_drops) {
    ok = ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) == 0;
  }
  if (ok && options.receive_buffer_bytes > 0) {
    // SO_RCVBUFFORCE (root) passes rmem_max; fall back to the capped SO_RCVBUF.
    ok = ::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &options.receive_buffer_bytes,
                      sizeof options.receive_buffer_bytes) == 0 ||
         ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes,
                      sizeof options.receive_buffer_bytes) == 0;
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = request.ifr_ifindex;
  if (ok) ok = ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  if (!ok) {
    const int err = errno;
    ::close(fd);
    return fail(err);
  }
  // A bound socket on a down interface only fails at the first send: say so now.
  if (::ioctl(fd, SIOCGIFFLAGS, &request) == 0 && (request.ifr_flags & IFF_UP) == 0) {
    ::close(fd);
    return fail(ENETDOWN);
  }
  fd_ = fd;
  return Error::none;
}

namespace {

// The kernel's frame for one of ours; Error::none, or why it cannot be sent.
Error encode(const Frame& frame, can_frame& raw) noexcept {
  if (frame.length > CAN_MAX_DLEN) return Error::frame_too_long;
  const std::uint32_t max_id = frame.error ? CAN_ERR_MASK : (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (frame.id > max_id) return Error::invalid_identifier;
  raw = can_frame{};
  raw.can_id = frame.error ? (frame.id | CAN_ERR_FLAG)
                           : frame.id | (frame.extended ? CAN_EFF_FLAG : 0u) | (frame.remote ? CAN_RTR_FLAG : 0u);
  raw.can_dlc = frame.length;
  std::memcpy(raw.data, frame.data.data(), frame.length);
  return Error::none;
}

}  // namespace

Error Socket::send(const Frame& frame) noexcept {
  if (fd_ < 0) return Error::not_open;
  can_frame raw;
  if (const Error e = encode(frame, raw); e != Error::none) return e;
  const ssize_t n = ::send(fd_, &raw, sizeof raw, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(sizeof raw)) return Error::none;
  return n < 0 ? fail(errno) : Error::io_error;
}

std::size_t Socket::send_batch(const Frame* frames, std::size_t count, Error& error) noexcept {
  error = Error::none;
  if (fd_ < 0) {
    error = Error::not_open;
    return 0;
  }
  constexpr std::size_t kChunk = 32;
  std::size_t sent = 0;
  while (sent < count) {
    can_frame raw[kChunk];
    iovec io[kChunk];
    mmsghdr messages[kChunk];
    std::size_t n = 0;
    Error invalid = Error::none;
    for (; n < kChunk && sent + n < count; ++n) {
      invalid = encode(frames[sent + n], raw[n]);
      if (invalid != Error::none) break;  // the frames before it still go
      io[n] = iovec{&raw[n], sizeof raw[n]};
      messages[n] = mmsghdr{};
      messages[n].msg_hdr.msg_iov = &io[n];
      messages[n].msg_hdr.msg_iovlen = 1;
    }
    if (n > 0) {
      const int r = ::sendmmsg(fd_, messages, static_cast<unsigned>(n), MSG_DONTWAIT);
      if (r < 0) {
        error = fail(errno);
        return sent;
      }
      sent += static_cast<std::size_t>(r);
      if (static_cast<std::size_t>(r) < n) {
        error = Error::would_block;  // the queue filled; a single send says more if it is worse
        return sent;
      }
    }
    if (invalid != Error::none) {
      error = invalid;
      return sent;
    }
  }
  return sent;
}

Error Socket::send(const Frame& frame, int timeout_ms) noexcept {
  Error e = send(frame);
  if (e != Error::would_block && e != Error::buffer_full) return e;
  pollfd p{fd_, POLLOUT, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  if (ready == 0) return Error::timeout;
  if (ready < 0) return fail(errno);
  return send(frame);
}

Error Socket::receive(Frame& frame, int timeout_ms) noexcept {
  if (fd_ < 0) return Error::not_open;
  Error e = receive_now(frame);
  if (e != Error::would_block) return e;
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  if (ready == 0) return Error::timeout;
  if (ready < 0) return errno == EINTR ? Error::timeout : fail(errno);
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) {
    int err = 0;
    socklen_t len = sizeof err;
    ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
    if (err != 0) return fail(err);
  }
  e = receive_now(frame);
  return e == Error::would_block ? Error::timeout : e;
}

namespace {

// Room for one receive time stamp and one drop count (SO_RXQ_OVFL) per frame, on the stack.
constexpr std::size_t kControlBytes =
    CMSG_SPACE(sizeof(timespec) > sizeof(timeval) ? sizeof(timespec) : sizeof(timeval)) +
    CMSG_SPACE(sizeof(std::uint32_t));

// The stamp (ns, CLOCK_REALTIME) and drop count a received message carries.
void read_control(msghdr& message, std::uint64_t& stamp, std::uint32_t& dropped) noexcept {
  for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      stamp = static_cast<std::uint64_t>(ts.tv_sec) * 1000000000u + static_cast<std::uint64_t>(ts.tv_nsec);
    } else if (c->cmsg_type == SCM_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      stamp = static_cast<std::uint64_t>(tv.tv_sec) * 1000000000u + static_cast<std::uint64_t>(tv.tv_usec) * 1000u;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
    }
  }
}

// One of ours from the kernel's frame, error frames as frames (error = true).
void decode(const can_frame& raw, std::uint64_t stamp, Frame& frame) noexcept {
  frame.error = (raw.can_id & CAN_ERR_FLAG) != 0;
  frame.extended = !frame.error && (raw.can_id & CAN_EFF_FLAG) != 0;
  frame.remote = !frame.error && (raw.can_id & CAN_RTR_FLAG) != 0;
  frame.id = raw.can_id & (frame.error ? CAN_ERR_MASK : frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  frame.length = raw.can_dlc > CAN_MAX_DLEN ? CAN_MAX_DLEN : raw.can_dlc;
  frame.data = {};
  std::memcpy(frame.data.data(), raw.data, frame.length);
  frame.timestamp_ns = stamp;
}

}  // namespace

std::size_t Socket::receive_batch(Frame* frames, std::size_t max, Error& error) noexcept {
  error = Error::none;
  if (fd_ < 0) {
    error = Error::not_open;
    return 0;
  }
  constexpr std::size_t kChunk = 32;
  std::size_t got = 0;
  while (got < max) {
    can_frame raw[kChunk];
    iovec io[kChunk];
    alignas(cmsghdr) unsigned char control[kChunk][kControlBytes];
    mmsghdr messages[kChunk];
    const std::size_t n = std::min(kChunk, max - got);
    for (std::size_t i = 0; i < n; ++i) {
      io[i] = iovec{&raw[i], sizeof raw[i]};
      messages[i] = mmsghdr{};
      messages[i].msg_hdr.msg_iov = &io[i];
      messages[i].msg_hdr.msg_iovlen = 1;
      messages[i].msg_hdr.msg_control = control[i];
      messages[i].msg_hdr.msg_controllen = sizeof control[i];
    }
    const int r = ::recvmmsg(fd_, messages, static_cast<unsigned>(n), MSG_DONTWAIT, nullptr);
    if (r < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK) error = fail(errno);
      return got;
    }
    for (int i = 0; i < r; ++i) {
      if (messages[i].msg_len != sizeof(can_frame)) {  // not a classic frame
        error = Error::io_error;
        return got;
      }
      std::uint64_t stamp = 0;
      read_control(messages[i].msg_hdr, stamp, dropped_);
      decode(raw[i], stamp, frames[got++]);
    }
    if (static_cast<std::size_t>(r) < n) return got;  // drained
  }
  return got;
}

Error Socket::receive_now(Frame& frame) noexcept {
  can_frame raw{};
  iovec io{&raw, sizeof raw};
  alignas(cmsghdr) unsigned char control[kControlBytes];
  msghdr message{};
  message.msg_iov = &io;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &message, MSG_DONTWAIT);
  if (n < 0) return fail(errno);
  if (n != static_cast<ssize_t>(sizeof raw)) return Error::io_error;  // not a classic frame

  std::uint64_t stamp = 0;
  read_control(message, stamp, dropped_);
  if (raw.can_id & CAN_ERR_FLAG) {
    last_error_frame_.error_class = raw.can_id & CAN_ERR_MASK;
    std::memcpy(last_error_frame_.data.data(), raw.data, sizeof raw.data);
    last_error_frame_.timestamp_ns = stamp;
    return classify(raw.can_id & CAN_ERR_MASK);
  }
  decode(raw, stamp, frame);
  return Error::none;
}

}  // namespace pixelrig::socketcan
