#include <arv.h>
#include <gtest/gtest.h>

#include <vigor/camera_gige/pixel_format.hpp>

namespace {

using vigor::camera_gige::find_pixel_format;

TEST(PixelFormat, GenicamNamesMapToRosEncodings) {
  const std::pair<const char*, const char*> expected[] = {{"Mono8", "mono8"},
                                                          {"Mono16", "mono16"},
                                                          {"BayerRG8", "bayer_rggb8"},
                                                          {"BayerGR8", "bayer_grbg8"},
                                                          {"BayerGB8", "bayer_gbrg8"},
                                                          {"BayerBG8", "bayer_bggr8"},
                                                          {"BayerRG16", "bayer_rggb16"},
                                                          {"RGB8", "rgb8"},
                                                          {"BGR8", "bgr8"},
                                                          {"RGB8Packed", "rgb8"}};
  for (const auto& [name, encoding] : expected) {
    const auto f = find_pixel_format(name);
    ASSERT_TRUE(f) << name;
    EXPECT_EQ(f->ros_encoding, encoding) << name;
  }
  EXPECT_FALSE(find_pixel_format("YUV422Packed"));
  EXPECT_FALSE(find_pixel_format(""));
}

TEST(PixelFormat, CodesAreAravisPfncCodes) {
  const std::pair<ArvPixelFormat, const char*> expected[] = {
      {ARV_PIXEL_FORMAT_MONO_8, "mono8"},
      {ARV_PIXEL_FORMAT_MONO_16, "mono16"},
      {ARV_PIXEL_FORMAT_BAYER_RG_8, "bayer_rggb8"},
      {ARV_PIXEL_FORMAT_BAYER_GR_8, "bayer_grbg8"},
      {ARV_PIXEL_FORMAT_BAYER_GB_8, "bayer_gbrg8"},
      {ARV_PIXEL_FORMAT_BAYER_BG_8, "bayer_bggr8"},
      {ARV_PIXEL_FORMAT_BAYER_RG_16, "bayer_rggb16"},
      {ARV_PIXEL_FORMAT_BAYER_GR_16, "bayer_grbg16"},
      {ARV_PIXEL_FORMAT_BAYER_GB_16, "bayer_gbrg16"},
      {ARV_PIXEL_FORMAT_BAYER_BG_16, "bayer_bggr16"},
      {ARV_PIXEL_FORMAT_RGB_8_PACKED, "rgb8"},
      {ARV_PIXEL_FORMAT_BGR_8_PACKED, "bgr8"},
      {ARV_PIXEL_FORMAT_RGBA_8_PACKED, "rgba8"},
      {ARV_PIXEL_FORMAT_BGRA_8_PACKED, "bgra8"}};
  for (const auto& [code, encoding] : expected) {
    const auto f = find_pixel_format(static_cast<std::uint32_t>(code));
    ASSERT_TRUE(f) << std::hex << code;
    EXPECT_EQ(f->ros_encoding, encoding);
    // Bytes per pixel agree with the PFNC code's bits-per-pixel field.
    EXPECT_EQ(f->bytes_per_pixel * 8, static_cast<int>(ARV_PIXEL_FORMAT_BIT_PER_PIXEL(code)));
  }
  EXPECT_FALSE(find_pixel_format(static_cast<std::uint32_t>(ARV_PIXEL_FORMAT_YUV_422_PACKED)));
}

}  // namespace
