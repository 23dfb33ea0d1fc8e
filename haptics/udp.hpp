// The haptic stream's sockets (POSIX UDP, IPv4 and IPv6): the trainer's sender and the listener's socket.
// Bad endpoints fail before anything runs, with std::invalid_argument "OPTION = VALUE: RULE" (exit status 2);
// inside the tick a send never throws (it counts its failures).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace pav::haptics {

struct Endpoint {
  std::string host = "127.0.0.1";
  int port = 0;
};

/// "HOST:PORT", "PORT" (host 127.0.0.1) or "[IPV6]:PORT"; port in [1, 65535]. Throws std::invalid_argument
/// naming option and text.
Endpoint parseEndpoint(const std::string& text, const std::string& option);

/// Sends datagrams to one endpoint. The host is resolved once, at construction (getaddrinfo): an unresolvable
/// host throws std::invalid_argument naming it.
class UdpSender {
 public:
  UdpSender(const Endpoint& to, const std::string& option);
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  /// One datagram; false (counted) when the kernel refused it (no listener is not an error for UDP).
  bool send(std::span<const std::uint8_t> bytes);
  std::int64_t sent() const { return sent_; }
  std::int64_t errors() const { return errors_; }
  const std::string& describe() const { return describe_; }  // "127.0.0.1:9000"

 private:
  int fd_ = -1;
  std::int64_t sent_ = 0, errors_ = 0;
  std::string describe_;
};

/// A bound UDP socket for the listener. A port out of range, taken, or a bind address that does not resolve
/// throws std::invalid_argument naming option and value.
class UdpReceiver {
 public:
  UdpReceiver(const std::string& bind_host, int port, const std::string& option);
  ~UdpReceiver();
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;
  /// Waits up to timeout_s for one datagram into buf; its size, or none on timeout.
  std::optional<std::size_t> receive(std::span<std::uint8_t> buf, double timeout_s);
  int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

/// CLOCK_REALTIME in ns (the packet's send time; the listener's latency estimate).
std::uint64_t realtimeNs();
/// CLOCK_MONOTONIC in s (the listener's arrival times and fade).
double monotonicS();

}  // namespace pav::haptics
