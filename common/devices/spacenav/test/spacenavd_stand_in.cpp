#include "spacenavd_stand_in.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace teleop::devices::test {
namespace {

// spacenavd protocol constants (libspnav src/proto.h, protocol v1).
constexpr std::uint32_t kRequestTag = 0x7faa0000u;
constexpr std::uint32_t kChangeProtocol = 0x5500u;
constexpr int kMaxProtocol = 1;
constexpr int kEventMotion = 0, kEventPress = 1, kEventRelease = 2;

}  // namespace

SpacenavdStandIn::SpacenavdStandIn(std::string socket_path, HangUp hang_up)
    : path_(std::move(socket_path)), hang_up_(hang_up) {
  ::unlink(path_.c_str());
  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path_.c_str(), sizeof addr.sun_path - 1);
  if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(listen_fd_, 1) != 0) {
    throw std::runtime_error("stand-in spacenavd: cannot listen on " + path_ + ": " + std::strerror(errno));
  }
  acceptor_ = std::thread([this] { accept_one(); });
}

SpacenavdStandIn::~SpacenavdStandIn() { stop(); }

void SpacenavdStandIn::accept_one() {
  const int fd = ::accept(listen_fd_, nullptr, nullptr);
  if (fd < 0) return;  // stop() before a client came
  const auto hang_up_at = [&](HangUp point) {
    if (hang_up_ != point) return false;
    ::close(fd);
    std::lock_guard<std::mutex> lock(mutex_);
    hung_up_ = true;
    negotiated_.notify_all();
    return true;
  };
  if (hang_up_at(HangUp::kOnAccept)) return;
  std::uint32_t request = 0;
  if (::read(fd, &request, sizeof request) != static_cast<ssize_t>(sizeof request) ||
      (request & 0xffffff00u) != (kRequestTag | kChangeProtocol)) {
    ::close(fd);
    return;
  }
  if (hang_up_at(HangUp::kAfterRequest)) return;
  const int asked = static_cast<int>(request & 0xffu);
  const std::uint32_t granted = kRequestTag | kChangeProtocol | static_cast<std::uint32_t>(std::min(asked, kMaxProtocol));
  const bool half = hang_up_ == HangUp::kMidReply;
  (void)!::write(fd, &granted, half ? 2 : sizeof granted);
  if (hang_up_at(HangUp::kMidReply) || hang_up_at(HangUp::kAfterReply)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  client_fd_ = fd;
  requested_protocol_ = asked;
  negotiated_.notify_all();
}

bool SpacenavdStandIn::await_hang_up(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return negotiated_.wait_for(lock, timeout, [this] { return hung_up_; });
}

void SpacenavdStandIn::raw(const void* bytes, std::size_t size) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (client_fd_ < 0 || ::write(client_fd_, bytes, size) != static_cast<ssize_t>(size)) {
    throw std::runtime_error("stand-in spacenavd: no client to send to");
  }
}

bool SpacenavdStandIn::await_client(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return negotiated_.wait_for(lock, timeout, [this] { return client_fd_ >= 0; });
}

int SpacenavdStandIn::requested_protocol() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return requested_protocol_;
}

void SpacenavdStandIn::send_packet(const std::array<int, 8>& packet) {
  std::int32_t data[8];
  for (int i = 0; i < 8; ++i) data[i] = packet[i];
  std::lock_guard<std::mutex> lock(mutex_);
  if (client_fd_ < 0 || ::write(client_fd_, data, sizeof data) != static_cast<ssize_t>(sizeof data)) {
    throw std::runtime_error("stand-in spacenavd: no client to send to");
  }
}

void SpacenavdStandIn::motion(const std::array<int, 6>& axes, int period_ms) {
  send_packet({kEventMotion, axes[0], axes[1], axes[2], axes[3], axes[4], axes[5], period_ms});
}

void SpacenavdStandIn::button(int bnum, bool press) {
  send_packet({press ? kEventPress : kEventRelease, bnum, 0, 0, 0, 0, 0, 0});
}

void SpacenavdStandIn::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (client_fd_ >= 0) ::close(client_fd_);
    client_fd_ = -1;
    if (listen_fd_ >= 0) ::shutdown(listen_fd_, SHUT_RDWR);  // wakes the acceptor
  }
  if (acceptor_.joinable()) acceptor_.join();
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    ::unlink(path_.c_str());
  }
  listen_fd_ = -1;
}

}  // namespace teleop::devices::test
