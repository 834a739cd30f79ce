// A scripted stand-in spacenavd for end-to-end runs without hardware:
//   spacenavd_stand_in <socket> <seconds> <device axis 0..5> <counts>
// waits for a client, then for <seconds> streams motion every 8 ms with one axis deflected by
// <counts> and presses button 0 ("arm" by default) every 500 ms (arming needs a live vehicle,
// which may come later), then exits with the handle still deflected, printing when
// (gone_ns=<CLOCK_MONOTONIC ns>): the station sees the daemon gone, not ok, and must hold.

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "spacenavd_stand_in.hpp"

int main(int argc, char** argv) {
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
