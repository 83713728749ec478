#include <gtest/gtest.h>

#include "radiosity/memory.h"

namespace penumbra {
namespace {

TEST(Memory, DenseMatrixThatDoesNotFitIsRefusedWithAdvice) {
  const double gib = 1024.0 * 1024.0 * 1024.0;
  const Status s = checkDenseFormFactorsFit(100000, 8 * gib);  // 1e10 floats = 37.25 GiB
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("37.25 GiB"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("max_element_area"), std::string::npos);
  EXPECT_NE(s.message().find("southwell"), std::string::npos);
  EXPECT_NE(s.message().find("hierarchical"), std::string::npos);
}

TEST(Memory, SmallMatrixFits) {
  EXPECT_TRUE(checkDenseFormFactorsFit(1000, 1e9).ok());  // 4 MB of 800 MB
  EXPECT_FALSE(checkDenseFormFactorsFit(16384, 1e9).ok());  // 1 GiB
}

TEST(Memory, AvailableMemoryIsReadable) {
  const std::optional<double> available = availableMemoryBytes();
  ASSERT_TRUE(available.has_value());
  EXPECT_GT(*available, 0.0);
}

}  // namespace
}  // namespace penumbra
