#include "haptics/udp.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "core/check.hpp"

namespace pav::haptics {
namespace {

// The option's text clipped: a pasted wall of text must not become the message.
[[noreturn]] void bad(const std::string& option, const std::string& value, const std::string& rule) {
  core::rejectField(option, value.substr(0, 80), rule);
}

struct AddrInfo {
  addrinfo* list = nullptr;
  ~AddrInfo() {
    if (list) freeaddrinfo(list);
  }
};

void resolve(AddrInfo& out, const std::string& host, int port, bool passive, const std::string& option,
             const std::string& text) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  if (passive) hints.ai_flags = AI_PASSIVE;
  const std::string service = std::to_string(port);
  const int rc = getaddrinfo(host.c_str(), service.c_str(), &hints, &out.list);
  if (rc != 0 || !out.list)
    bad(option, text, "the host \"" + host + "\" does not resolve (" + gai_strerror(rc) + ")");
}

}  // namespace

Endpoint parseEndpoint(const std::string& text, const std::string& option) {
  Endpoint e;
  std::string port_text = text;
  if (!text.empty() && text[0] == '[') {
    const auto close = text.find("]:");
    if (close == std::string::npos) bad(option, text, "must be HOST:PORT, [IPV6]:PORT or PORT");
    e.host = text.substr(1, close - 1);
    port_text = text.substr(close + 2);
  } else if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    e.host = text.substr(0, colon);
    port_text = text.substr(colon + 1);
    if (e.host.empty() || e.host.find(':') != std::string::npos)
      bad(option, text, "must be HOST:PORT, [IPV6]:PORT or PORT");
  }
  long long port = -1;
  const auto* end = port_text.data() + port_text.size();
  const auto [p, ec] = std::from_chars(port_text.data(), end, port);
  if (port_text.empty() || ec != std::errc() || p != end || port < 1 || port > 65535)
    bad(option, text, "the port must be an integer in [1, 65535]");
  e.port = static_cast<int>(port);
  return e;
}

UdpSender::UdpSender(const Endpoint& to, const std::string& option) {
  const std::string text = to.host + ":" + std::to_string(to.port);
  if (to.port < 1 || to.port > 65535) bad(option, text, "the port must be an integer in [1, 65535]");
  AddrInfo ai;
  resolve(ai, to.host, to.port, false, option, text);
  for (addrinfo* a = ai.list; a; a = a->ai_next) {
    fd_ = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd_ < 0) continue;
    // Connected: send() needs no address, and the kernel filters replies; a missing listener is an error
    // on a later send (ECONNREFUSED), counted, never fatal.
    if (::connect(fd_, a->ai_addr, a->ai_addrlen) == 0) break;
    ::close(fd_);
    fd_ = -1;
  }
  if (fd_ < 0) bad(option, text, std::string("cannot open a UDP socket to it: ") + std::strerror(errno));
  describe_ = text;
}

UdpSender::~UdpSender() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSender::send(std::span<const std::uint8_t> bytes) {
  const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(bytes.size())) {
    ++sent_;
    return true;
  }
  ++errors_;
  return false;
}

UdpReceiver::UdpReceiver(const std::string& bind_host, int port, const std::string& option) {
  const std::string text = std::to_string(port);
  if (port < 1 || port > 65535) bad(option, text, "must be an integer in [1, 65535]");
  AddrInfo ai;
  resolve(ai, bind_host, port, true, "--bind", bind_host);
  int err = 0;
  for (addrinfo* a = ai.list; a; a = a->ai_next) {
    fd_ = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd_ < 0) {
      err = errno;
      continue;
    }
    // A receive buffer for bursts (a session flown faster than real time sends thousands a second).
    const int size = 4 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
    if (::bind(fd_, a->ai_addr, a->ai_addrlen) == 0) break;
    err = errno;
    ::close(fd_);
    fd_ = -1;
  }
  if (fd_ < 0) {
    bad(option, text,
        err == EADDRINUSE ? "the port is already taken on " + bind_host
                          : "cannot bind it on " + bind_host + ": " + std::strerror(err));
  }
  port_ = port;
}

UdpReceiver::~UdpReceiver() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<std::size_t> UdpReceiver::receive(std::span<std::uint8_t> buf, double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1000.0));
  if (::poll(&p, 1, ms) <= 0) return std::nullopt;
  const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT | MSG_TRUNC);
  if (n < 0) return std::nullopt;
  return static_cast<std::size_t>(n);  // MSG_TRUNC: the datagram's real size, so an oversized one is refused
}

std::uint64_t realtimeNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

double monotonicS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace pav::haptics
