#pragma once
// A stand-in for the spacenavd daemon for tests without hardware: listens on an AF_UNIX stream
// socket and speaks the daemon's protocol as libspnav 1.x expects it -- the client's protocol
// change request (one int32 0x7faa5500 | version) is answered with the version granted (1), then
// every event is eight native int32: type (0 motion, 1 press, 2 release), then for motion the
// six axes x y z rx ry rz and the period [ms], for buttons the button number. The real libspnav
// is the client. One client at a time.

#include <array>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace teleop::devices::test {

class SpacenavdStandIn {
 public:
  explicit SpacenavdStandIn(std::string socket_path);
  ~SpacenavdStandIn();
  SpacenavdStandIn(const SpacenavdStandIn&) = delete;
  SpacenavdStandIn& operator=(const SpacenavdStandIn&) = delete;

  // True once a client connected and negotiated; `protocol()` is then what it asked for.
  bool await_client(std::chrono::milliseconds timeout);
  int requested_protocol() const;

  void motion(const std::array<int, 6>& axes, int period_ms = 16);
  void button(int bnum, bool press);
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
  mutable std::mutex mutex_;
  std::condition_variable negotiated_;
  std::thread acceptor_;
};

}  // namespace teleop::devices::test
