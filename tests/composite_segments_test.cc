// Placeholder: the composite-scene segment F1 regression test is being written.
#include <gtest/gtest.h>

TEST(CompositeSegmentsTest, Pending) { GTEST_SKIP() << "being written"; }
