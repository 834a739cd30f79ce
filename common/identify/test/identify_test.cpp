#include <gtest/gtest.h>

#include "identify/test/synthetic.hpp"

using namespace teleop::identify;

TEST(Identify, Placeholder) { SUCCEED(); }
