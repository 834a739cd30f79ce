// A scripted stand-in spacenavd for end-to-end runs without hardware:
//   spacenavd_stand_in <socket> <seconds> <device axis 0..5> <counts>
// waits for a client, then for <seconds> streams motion every 8 ms with one axis deflected by
// <counts> and presses button 0 ("arm" by default) every 500 ms (arming needs a live vehicle,
// which may come later), then returns the handle to rest and exits (the station then sees the
// daemon gone: not ok, hold).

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
  daemon.motion({}, 8);
  return 0;
}
