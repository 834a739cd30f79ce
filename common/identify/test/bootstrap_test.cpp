#include <gtest/gtest.h>
TEST(Bootstrap, Todo) {}
