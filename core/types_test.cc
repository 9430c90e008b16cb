#include "core/types.h"

#include <gtest/gtest.h>

namespace vidx {
namespace {

TEST(BoxTest, IntersectionAndIoU) {
  const BoxPx a{0, 0, 10, 10};
  const BoxPx b{5, 5, 10, 10};
  EXPECT_DOUBLE_EQ(IntersectionArea(a, b), 25.0);
  // union = 100 + 100 - 25 = 175
  EXPECT_DOUBLE_EQ(IoU(a, b), 25.0 / 175.0);
  EXPECT_DOUBLE_EQ(IoU(a, BoxPx{20, 20, 5, 5}), 0.0);
  EXPECT_DOUBLE_EQ(IoU(BoxPx{}, BoxPx{}), 0.0);
}

}  // namespace
}  // namespace vidx
