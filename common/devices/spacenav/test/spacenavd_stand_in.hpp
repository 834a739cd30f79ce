#pragma once
// A stand-in for the spacenavd daemon for tests without hardware: listens on an AF_UNIX stream
// socket and speaks the daemon's protocol as libspnav 1.x expects it -- the client's protocol
// change request (one int32 0x7faa5500 | version) is answered with the version granted (1), then
// every event is eight native int32: type (0 motion, 1 press, 2 release), then for motion the
// six axes x y z rx ry rz and the period [ms], for buttons the button number. The real libspnav
// is the client. One client per stand-in (a restarted daemon is a new stand-in on the same
// path). It can misbehave on purpose: hang up at a chosen point of the handshake, send raw
// bytes (short or misaligned records) and records of any type.

#include <array>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace teleop::devices::test {

// Where the stand-in closes the client's connection during the handshake.
enum class HangUp { kNever, kOnAccept, kAfterRequest, kMidReply, kAfterReply };

class SpacenavdStandIn {
 public:
  explicit SpacenavdStandIn(std::string socket_path, HangUp hang_up = HangUp::kNever);
  ~SpacenavdStandIn();
  SpacenavdStandIn(const SpacenavdStandIn&) = delete;
  SpacenavdStandIn& operator=(const SpacenavdStandIn&) = delete;

  // True once a client connected and negotiated; `protocol()` is then what it asked for.
  bool await_client(std::chrono::milliseconds timeout);
  int requested_protocol() const;

  void motion(const std::array<int, 6>& axes, int period_ms = 16);
  void button(int bnum, bool press);
  // One record of eight int32 as given (any type), and raw bytes (part of a record).
  void record(const std::array<int, 8>& packet) { send_packet(packet); }
  void raw(const void* bytes, std::size_t size);
  // True once the hang-up point was reached (the client's connection is closed).
  bool await_hang_up(std::chrono::milliseconds timeout);
  // The daemon goes away: closes the client's connection and the listening socket.
  void stop();

  const std::string& socket_path() const { return path_; }

 private:
  void accept_one();
  void send_packet(const std::array<int, 8>& packet);

  std::string path_;
  int listen_fd_ = -1;
  int client_fd_ = -1;
  int requested_protocol_ = -1;
  HangUp hang_up_ = HangUp::kNever;
  bool hung_up_ = false;
  mutable std::mutex mutex_;
  std::condition_variable negotiated_;
  std::thread acceptor_;
};

}  // namespace teleop::devices::test
