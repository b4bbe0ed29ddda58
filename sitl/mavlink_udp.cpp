#include "sitl/mavlink_udp.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "modules/mavlink/link_modes.h"

namespace nnfc::sitl {

UdpEndpoint parse_udp_endpoint(const std::string& spec) {
  const std::string prefix = "udp:";
  const auto bad = [&]() { return std::invalid_argument("expected udp:HOST:PORT, got '" + spec + "'"); };
  if (spec.compare(0, prefix.size(), prefix) != 0) throw bad();
  const std::string rest = spec.substr(prefix.size());
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0) throw bad();
  UdpEndpoint e;
  e.host = rest.substr(0, colon);
  if (e.host == "localhost") e.host = "127.0.0.1";
  in_addr a{};
  if (inet_pton(AF_INET, e.host.c_str(), &a) != 1) throw bad();
  const std::string port = rest.substr(colon + 1);
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) throw bad();
  const unsigned long p = std::stoul(port);
  if (p == 0 || p > 65535) throw bad();
  e.port = static_cast<uint16_t>(p);
  return e;
}

UdpLinkSpec parse_udp_link(const std::string& spec) {
  UdpLinkSpec l;
  const auto comma = spec.find(',');
  l.remote = parse_udp_endpoint(spec.substr(0, comma));
  for (size_t at = comma; at != std::string::npos;) {
    const auto next = spec.find(',', at + 1);
    const std::string opt = spec.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
    at = next;
    const auto bad = [&](const std::string& why) {
      return std::invalid_argument("--mavlink " + spec + ": " + why +
                                   " (expected udp:HOST:PORT[,local=PORT][,mode=normal|onboard])");
    };
    if (opt.rfind("local=", 0) == 0) {
      const std::string p = opt.substr(6);
      if (p.empty() || p.size() > 5 || p.find_first_not_of("0123456789") != std::string::npos || std::stoul(p) > 65535)
        throw bad("local port '" + p + "' is not 0..65535");
      l.local_port = static_cast<int>(std::stoul(p));
    } else if (opt == "mode=normal") {
      l.mode = mavlink::LinkMode::kNormal;
    } else if (opt == "mode=onboard") {
      l.mode = mavlink::LinkMode::kOnboard;
    } else {
      throw bad("unknown option '" + opt + "'");
    }
  }
  return l;
}

UdpStream::UdpStream(const UdpEndpoint& remote, uint16_t local_port) {
  static_assert(sizeof remote_ >= sizeof(sockaddr_in), "room for the remote address");
  sockaddr_in r{};
  r.sin_family = AF_INET;
  r.sin_port = htons(remote.port);
  if (inet_pton(AF_INET, remote.host.c_str(), &r.sin_addr) != 1)
    throw std::runtime_error("mavlink: bad remote address " + remote.host);
  std::memcpy(remote_, &r, sizeof r);
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("mavlink: socket: ") + std::strerror(errno));
  sockaddr_in l{};
  l.sin_family = AF_INET;
  l.sin_port = htons(local_port);
  const bool loopback = (ntohl(r.sin_addr.s_addr) >> 24) == 127;
  l.sin_addr.s_addr = htonl(loopback ? INADDR_LOOPBACK : INADDR_ANY);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&l), sizeof l) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("mavlink: bind to local port " + std::to_string(local_port) + ": " + why);
  }
  socklen_t len = sizeof l;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&l), &len);
  local_port_ = ntohs(l.sin_port);
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
}

UdpStream::~UdpStream() {
  if (fd_ >= 0) ::close(fd_);
}

size_t UdpStream::read(uint8_t* buf, size_t capacity) {
  sockaddr_in from{};
  socklen_t len = sizeof from;
  const ssize_t n = ::recvfrom(fd_, buf, capacity, MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &len);
  if (n <= 0) return 0;  // nothing (EAGAIN), or an empty datagram
  last_peer_ = 0;
  if (len >= sizeof from && from.sin_family == AF_INET) {
    for (const Peer& p : peers_) {
      sockaddr_in a;
      std::memcpy(&a, p.addr, sizeof a);
      if (p.id != 0 && a.sin_addr.s_addr == from.sin_addr.s_addr && a.sin_port == from.sin_port) last_peer_ = p.id;
    }
    if (last_peer_ == 0) {
      Peer& p = peers_[next_slot_];
      next_slot_ = (next_slot_ + 1) % kPeers;
      std::memcpy(p.addr, &from, sizeof from);
      p.id = next_id_++;
      if (next_id_ == 0) next_id_ = 1;
      last_peer_ = p.id;
    }
  }
  ++datagrams_in_;
  return static_cast<size_t>(n) < capacity ? static_cast<size_t>(n) : capacity;
}

size_t UdpStream::write(const uint8_t* data, size_t size) {
  const ssize_t n = ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(remote_), sizeof(sockaddr_in));
  return n < 0 ? 0 : static_cast<size_t>(n);  // nobody listening (ECONNREFUSED) is not an error here
}

size_t UdpStream::write_to(uint32_t peer, const uint8_t* data, size_t size) {
  for (const Peer& p : peers_) {
    if (peer == 0 || p.id != peer) continue;
    const ssize_t n = ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(p.addr), sizeof(sockaddr_in));
    return n < 0 ? 0 : static_cast<size_t>(n);
  }
  return write(data, size);  // not one of the last kPeers senders any more: the remote
}

std::array<uint8_t, 32> parse_signing_key(const std::string& hex) {
  std::array<uint8_t, 32> key{};
  if (hex.size() != 2 * key.size())
    throw std::invalid_argument("--signing-key: expected 64 hex digits (32 bytes), got " + std::to_string(hex.size()) +
                                " characters");
  const auto digit = [&](size_t i) {
    const char c = hex[i];
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    throw std::invalid_argument(std::string("--signing-key: '") + c + "' at position " + std::to_string(i) +
                                " is not a hex digit");
  };
  for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(digit(2 * i) << 4 | digit(2 * i + 1));
  return key;
}

uint64_t signing_timestamp_now() {
  constexpr int64_t kUnix2015 = 1420070400;  // s, 2015-01-01 00:00 UTC
  const auto us =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count();
  return static_cast<uint64_t>((us - kUnix2015 * 1000000) / 10);
}

std::unique_ptr<mavlink::Link> add_mavlink_link(Sitl& sitl, mavlink::ByteStream& stream,
                                                const mavlink::LinkConfig& config) {
  auto link = std::make_unique<mavlink::Link>(sitl.context(), stream, config);
  if (!link->init()) throw std::runtime_error("mavlink: the link module did not start");
  mavlink::add_commander_modes(*link, sitl.commander());
  return link;
}

}  // namespace nnfc::sitl
