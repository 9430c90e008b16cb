#include "core/fnv1a.h"

#include <string>

#include <gtest/gtest.h>

namespace vidx {
namespace {

TEST(Fnv1aTest, ValuesOfThisOffsetBasis) {
  EXPECT_EQ(Fnv1a(""), kFnv1aOffset);
  EXPECT_EQ(Fnv1a("a"), 0x44bd8ad473cd9906ULL);
  EXPECT_EQ(Fnv1a("vtest.avi"), 0x8363a685fd372447ULL);
}

TEST(Fnv1aTest, ChainingHashesTheConcatenation) {
  EXPECT_EQ(Fnv1a("avi", Fnv1a("vtest.")), Fnv1a("vtest.avi"));
  const std::string text = "vtest.avi";
  EXPECT_EQ(Fnv1aBytes(text.data(), text.size()), Fnv1a(text));
}

}  // namespace
}  // namespace vidx
