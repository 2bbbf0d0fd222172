#include <gtest/gtest.h>

#include "firmware/self_test.hpp"

namespace radavoid::fw {
namespace {

TEST(SelfTest, PassesOnTheHost) {
  EXPECT_EQ(run_self_test(), 0U);
}

}  // namespace
}  // namespace radavoid::fw
