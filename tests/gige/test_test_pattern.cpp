#include <gtest/gtest.h>

#include <vector>
#include <vigor/gige_sim/test_pattern.hpp>

namespace {

using vigor::gige_sim::fill_diagonal_ramp;
using vigor::gige_sim::match_diagonal_ramp;

TEST(DiagonalRamp, IsTheStockFakeCameraFormula) {
  const int w = 300, h = 40;
  std::vector<std::uint8_t> image(w * h);
  fill_diagonal_ramp(65000 + 3, image.data(), w, h, w);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      ASSERT_EQ(image[y * w + x], (x + 65003 + y) % 255) << x << "," << y;
    }
  }
  EXPECT_EQ(match_diagonal_ramp(image.data(), w, h, w), 65003 % 255);
}

TEST(DiagonalRamp, HonoursTheStride) {
  const int w = 17, h = 5, stride = 32;
  std::vector<std::uint8_t> image(stride * h, 255);
  fill_diagonal_ramp(254, image.data(), w, h, stride);
  EXPECT_EQ(match_diagonal_ramp(image.data(), w, h, stride), 254);
  EXPECT_EQ(image[w], 255);  // padding untouched
}

TEST(DiagonalRamp, ACorruptPixelIsFoundAndNamed) {
  const int w = 64, h = 64;
  std::vector<std::uint8_t> image(w * h);
  fill_diagonal_ramp(10, image.data(), w, h, w);
  image[40 * w + 33] ^= 0x10;
  std::string why;
  EXPECT_FALSE(match_diagonal_ramp(image.data(), w, h, w, &why));
  EXPECT_NE(why.find("pixel (33,40)"), std::string::npos) << why;
}

TEST(DiagonalRamp, ZeroedTailIsNotARamp) {
  // What a frame with a missing last packet would look like if it were passed on.
  const int w = 512, h = 512;
  std::vector<std::uint8_t> image(w * h);
  fill_diagonal_ramp(1, image.data(), w, h, w);
  std::fill(image.end() - 1400, image.end(), 0);
  EXPECT_FALSE(match_diagonal_ramp(image.data(), w, h, w));
}

}  // namespace
