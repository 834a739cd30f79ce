// Setup errors of the live server name the address and the reason. Traffic is tested with
// the real npm client in tests/live.
#include "live/live_server.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace teleop::live {
namespace {

TEST(LiveServer, PortInUseIsReportedWithTheAddress) {
  LiveConfig c;
  c.enabled = true;
  c.port = 0;
  const auto first = LiveServer::start(c, "first");
  ASSERT_NE(first->port(), 0);
  c.port = first->port();
  try {
    LiveServer::start(c, "second");
    FAIL() << "a second server on the same port must not start";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "live view: cannot listen on 127.0.0.1:" + std::to_string(c.port) + ": Address already in use");
  }
}

TEST(LiveServer, BadSettingsAreNamed) {
  LiveConfig c;
  c.port = 0;
  c.bind = "localhost";  // a name, not an address: refused rather than resolved
  EXPECT_THROW(
      {
        try {
          LiveServer::start(c, "x");
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "live view: 'bind' = 'localhost' is not an IP address");
          throw;
        }
      },
      std::invalid_argument);
  c.bind = "127.0.0.1";
  c.rate_hz = 0.0;
  EXPECT_THROW(LiveServer::start(c, "x"), std::invalid_argument);
}

TEST(LiveServer, DefaultsAreLoopbackAndOff) {
  const LiveConfig c;
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.bind, "127.0.0.1");
  EXPECT_EQ(c.rate_hz, 50.0);
}

}  // namespace
}  // namespace teleop::live
