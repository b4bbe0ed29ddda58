// Host side of the MAVLink link in SITL: a UDP socket as the link module's byte stream, the way PX4's
// SITL speaks to a ground station. One socket, bound to a local port (0: any free one) on loopback
// when the remote is loopback (else on all interfaces); each frame is one datagram from that socket, so
// a ground station answers to the port we send from. Telemetry (write()) goes to the remote (by default
// QGroundControl's 127.0.0.1:14550); an answer to a request (write_to() the request's last_peer()) goes
// to the address the request came from, as PX4's SITL answers its sender: the last kPeers senders are
// remembered. Datagrams from anyone are read (the parser drops what is not MAVLink).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "modules/mavlink/link.h"
#include "sitl/sitl.h"

namespace nnfc::sitl {

struct UdpEndpoint {
  std::string host = "127.0.0.1";
  uint16_t port = 14550;
};
// "udp:HOST:PORT" (HOST a dotted IPv4 address or "localhost"); throws std::invalid_argument otherwise.
UdpEndpoint parse_udp_endpoint(const std::string& spec);

// One MAVLink link of `nnfc sitl` (its --mavlink): the remote, the local port (0: any free one; -1: not
// given) and PX4's link mode. PX4's SITL opens two, and so does `nnfc sitl` by default (kDefaultLinks):
// the ground-station link to 14550 from 18570 (normal mode: QGroundControl) and the API/offboard link
// to 14540 from 14580 (onboard mode: MAVSDK, MAVROS).
struct UdpLinkSpec {
  UdpEndpoint remote;
  int local_port = -1;
  mavlink::LinkMode mode = mavlink::LinkMode::kNormal;
};
inline constexpr const char* kDefaultLinks[] = {"udp:127.0.0.1:14550,local=18570",
                                                "udp:127.0.0.1:14540,local=14580,mode=onboard"};
// "udp:HOST:PORT[,local=PORT][,mode=normal|onboard]"; throws std::invalid_argument naming what is wrong.
UdpLinkSpec parse_udp_link(const std::string& spec);

class UdpStream final : public mavlink::ByteStream {
 public:
  // Throws std::runtime_error when the socket cannot be made or bound.
  explicit UdpStream(const UdpEndpoint& remote, uint16_t local_port = 0);
  ~UdpStream();
  UdpStream(const UdpStream&) = delete;
  UdpStream& operator=(const UdpStream&) = delete;
  size_t read(uint8_t* buf, size_t capacity) override;  // one datagram (cut to capacity), 0 if none
  size_t write(const uint8_t* data, size_t size) override;
  uint32_t last_peer() const override { return last_peer_; }
  size_t write_to(uint32_t peer, const uint8_t* data, size_t size) override;
  uint16_t local_port() const { return local_port_; }
  uint64_t datagrams_in() const { return datagrams_in_; }

 private:
  int fd_ = -1;
  uint16_t local_port_ = 0;
  unsigned char remote_[16] = {};  // sockaddr_in
  static constexpr int kPeers = 8;
  struct Peer {
    unsigned char addr[16] = {};  // sockaddr_in
    uint32_t id = 0;              // 0: free
  };
  Peer peers_[kPeers];
  int next_slot_ = 0;     // the one replaced next (round robin)
  uint32_t next_id_ = 1;  // ids are never reused (0 skipped)
  uint32_t last_peer_ = 0;
  uint64_t datagrams_in_ = 0;
};

// `--signing-key HEX`: 64 hex digits, the 32-byte MAVLink 2 signing key. Throws std::invalid_argument
// naming what is wrong.
std::array<uint8_t, 32> parse_signing_key(const std::string& hex);
// Now in signing's units: 10 us since 2015-01-01 00:00 UTC (LinkConfig::signing_epoch).
uint64_t signing_timestamp_now();

// The link module on a Sitl, with every mode the commander has registered (add the neural controller
// first). Throws std::runtime_error if the module refuses to start.
std::unique_ptr<mavlink::Link> add_mavlink_link(Sitl& sitl, mavlink::ByteStream& stream,
                                                const mavlink::LinkConfig& config = {});

}  // namespace nnfc::sitl
