#include "core/crc32.h"

#include <string>

#include <gtest/gtest.h>

namespace vidx {
namespace {

TEST(Crc32Test, StandardCheckValues) {
  const std::string check = "123456789";  // The CRC-32/ISO-HDLC check input.
  EXPECT_EQ(Crc32(check.data(), check.size()), 0xCBF43926u);
  EXPECT_EQ(Crc32("", 0), 0u);
  EXPECT_EQ(Crc32("a", 1), 0xE8B7BE43u);
}

}  // namespace
}  // namespace vidx
