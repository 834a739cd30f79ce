// A scripted stand-in spacenavd for end-to-end runs without hardware:
//   spacenavd_stand_in <socket> <seconds> <device axis 0..5> <counts>
// waits for a client, then for <seconds> streams motion every 8 ms with one axis deflected by
// <counts> and presses button 0 ("arm" by default) every 500 ms (arming needs a live vehicle,
// which may come later), then exits with the handle still deflected, printing when
// (gone_ns=<CLOCK_MONOTONIC ns>): the station sees the daemon gone, not ok, and must hold.
//   spacenavd_stand_in --hang-up <on_accept|after_request|mid_reply|after_reply> <socket>
// accepts one client, closes its connection at that point of the handshake, and exits.

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "spacenavd_stand_in.hpp"

namespace {

int hang_up(const char* point, const char* socket) {
  using teleop::devices::test::HangUp;
  const struct { const char* name; HangUp point; } points[] = {{"on_accept", HangUp::kOnAccept},
                                                                {"after_request", HangUp::kAfterRequest},
                                                                {"mid_reply", HangUp::kMidReply},
                                                                {"after_reply", HangUp::kAfterReply}};
  for (const auto& p : points) {
    if (std::strcmp(point, p.name) != 0) continue;
    teleop::devices::test::SpacenavdStandIn daemon(socket, p.point);
    std::printf("listening\n");
    std::fflush(stdout);
    if (daemon.await_hang_up(std::chrono::seconds(30))) return 0;
    std::fprintf(stderr, "spacenavd_stand_in: no client within 30 s\n");
    return 1;
  }
  std::fprintf(stderr, "spacenavd_stand_in: unknown hang-up point '%s'\n", point);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--hang-up") == 0) return hang_up(argv[2], argv[3]);
  if (argc != 5) {
    std::fprintf(stderr, "usage: spacenavd_stand_in <socket> <seconds> <device axis 0..5> <counts>\n");
    return 2;
  }
  {
    teleop::devices::test::SpacenavdStandIn daemon(argv[1]);
    if (!daemon.await_client(std::chrono::seconds(30))) {
      std::fprintf(stderr, "spacenavd_stand_in: no client within 30 s\n");
      return 1;
    }
    std::array<int, 6> axes{};
    axes[static_cast<std::size_t>(std::atoi(argv[3]))] = std::atoi(argv[4]);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::atof(argv[2]));
    for (int i = 0; std::chrono::steady_clock::now() < end; ++i) {
      if (i % 62 == 0) {
        daemon.button(0, true);
        daemon.button(0, false);
      }
      daemon.motion(axes, 8);
      std::this_thread::sleep_for(std::chrono::milliseconds(8));  // the device's report period
    }
  }  // the daemon goes: its sockets close here, with the handle still deflected
  // When it went, on CLOCK_MONOTONIC (the clock the services' logs use).
  std::printf("gone_ns=%lld\n", static_cast<long long>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                         std::chrono::steady_clock::now().time_since_epoch())
                                                         .count()));
  return 0;
}
