// The double-buffered frame hand-over (hal/frame_buffers.hpp): which buffer
// fills, which one waits, and the overrun rules.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "hal/frame_buffers.hpp"

namespace radavoid::hal {
namespace {

TEST(FrameBuffers, CompleteFrameWaitsAndTheOtherBufferFills) {
  std::array<std::uint16_t, 4> a{}, b{};
  FrameBuffers fb(a, b);
  EXPECT_EQ(fb.fill_buffer().data(), a.data());
  EXPECT_EQ(fb.complete(), FrameHandOver::kWaiting);
  EXPECT_EQ(fb.fill_buffer().data(), b.data());
  EXPECT_EQ(fb.acquire().data(), a.data());
  EXPECT_EQ(fb.overruns(), 0U);
}

TEST(FrameBuffers, UnreadFrameIsReplacedByTheNewerOneAndCounted) {
  std::array<std::uint16_t, 4> a{}, b{};
  FrameBuffers fb(a, b);
  (void)fb.complete();                                      // a waits
  EXPECT_EQ(fb.complete(), FrameHandOver::kReplacedOlder);  // b waits, a dropped
  EXPECT_EQ(fb.acquire().data(), b.data());
  EXPECT_EQ(fb.fill_buffer().data(), a.data());
  EXPECT_EQ(fb.overruns(), 1U);
}

TEST(FrameBuffers, HeldFrameIsNeverOverwritten) {
  std::array<std::uint16_t, 4> a{}, b{};
  FrameBuffers fb(a, b);
  (void)fb.complete();
  ASSERT_EQ(fb.acquire().data(), a.data());  // held
  EXPECT_EQ(fb.complete(), FrameHandOver::kDroppedNew);
  EXPECT_EQ(fb.complete(), FrameHandOver::kDroppedNew);
  EXPECT_EQ(fb.fill_buffer().data(), b.data());
  EXPECT_EQ(fb.overruns(), 2U);
  fb.release();
  EXPECT_TRUE(fb.acquire().empty());
  EXPECT_EQ(fb.complete(), FrameHandOver::kWaiting);
  EXPECT_EQ(fb.acquire().data(), b.data());
}

}  // namespace
}  // namespace radavoid::hal
