#include "line_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace pixelrig::cage {

bool ScpiLineServer::start(std::uint16_t port, Handler handler, std::function<void()> idle, int poll_ms) {
  handler_ = std::move(handler);
  idle_ = std::move(idle);
  poll_ms_ = poll_ms;
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) {
    error_ = std::strerror(errno);
    return false;
  }
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // 127.0.0.1 only, never a routable address
  socklen_t len = sizeof addr;
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 || ::listen(listen_fd_, 1) != 0 ||
      ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    error_ = "127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno);
    ::close(listen_fd_);
    listen_fd_ = -1;
    return false;
  }
  port_ = ntohs(addr.sin_port);
  running_ = true;
  thread_ = std::thread([this] { serve(); });
  return true;
}

void ScpiLineServer::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  listen_fd_ = -1;
}

void ScpiLineServer::serve() {
  int client = -1;
  std::string buffer;
  while (running_) {
    if (drop_ && client >= 0) {
      ::close(client);
      client = -1;
      buffer.clear();
    }
    drop_ = false;
    if (idle_) idle_();
    pollfd p[2] = {{listen_fd_, POLLIN, 0}, {client, POLLIN, 0}};
    if (::poll(p, client >= 0 ? 2 : 1, poll_ms_) <= 0) continue;
    if (p[0].revents & POLLIN) {
      const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd >= 0) {
        if (client >= 0) ::close(client);  // one client: a reconnecting driver wins
        client = fd;
        buffer.clear();
        continue;
      }
    }
    if (client < 0 || !(p[1].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    char chunk[512];
    const ssize_t n = ::recv(client, chunk, sizeof chunk, 0);
    if (n <= 0) {
      ::close(client);
      client = -1;
      buffer.clear();
      continue;
    }
    buffer.append(chunk, static_cast<std::size_t>(n));
    std::size_t eol;
    while ((eol = buffer.find('\n')) != std::string::npos) {
      const std::string line = buffer.substr(0, eol);
      buffer.erase(0, eol + 1);
      if (!responding_) continue;  // hung: swallow
      const std::string reply = handler_(line);
      if (!reply.empty()) {
        const std::string out = reply + "\n";
        if (::send(client, out.data(), out.size(), MSG_NOSIGNAL) < 0) break;
      }
    }
  }
  if (client >= 0) ::close(client);
}

}  // namespace pixelrig::cage
