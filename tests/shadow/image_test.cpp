// SPDX-License-Identifier: GPL-3.0-or-later
// PNG reading and writing, and the pixel comparison.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "shadow/image.hpp"

namespace {

namespace fs = std::filesystem;

class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("shadowkit-image-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

shadow::Image gradient(int width, int height, int channels) {
  shadow::Image image{.width = width, .height = height, .channels = channels};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < channels; ++c) {
        image.pixels.push_back(static_cast<uint8_t>((x * 37 + y * 11 + c * 71) % 256));
      }
    }
  }
  return image;
}

TEST_F(ImageIo, RoundTripsEveryChannelCount) {
  for (int channels = 1; channels <= 4; ++channels) {
    const shadow::Image image = gradient(13, 7, channels);
    const fs::path path = dir_ / ("c" + std::to_string(channels) + ".png");
    ASSERT_TRUE(shadow::write_png(image, path).ok());
    geom::Result<shadow::Image> back = shadow::read_png(path);
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    EXPECT_EQ(back->width, 13);
    EXPECT_EQ(back->height, 7);
    EXPECT_EQ(back->channels, channels);
    EXPECT_EQ(back->pixels, image.pixels);
  }
}

TEST_F(ImageIo, MaskWritesAsGreyWithRowZeroFirst) {
  shadow::Mask mask{.width = 2,
                    .height = 2,
                    .pixels = {shadow::kMaskBackground, shadow::kMaskFacingAway,
                               shadow::kMaskShadowed, shadow::kMaskLit}};
  const fs::path path = dir_ / "mask.png";
  ASSERT_TRUE(shadow::write_png(mask, path).ok());
  geom::Result<shadow::Image> back = shadow::read_png(path);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->channels, 1);
  EXPECT_EQ(back->pixels, mask.pixels);
  // No temporary is left beside the file.
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1u);
}

TEST_F(ImageIo, MissingFileIsAnIoErrorNamingIt) {
  geom::Result<shadow::Image> image = shadow::read_png(dir_ / "absent.png");
  ASSERT_FALSE(image.ok());
  EXPECT_EQ(image.error().code, geom::ErrorCode::kIo);
  EXPECT_NE(image.error().to_string().find("absent.png"), std::string::npos);
}

TEST_F(ImageIo, GarbageAndTruncatedFilesAreFormatErrors) {
  std::ofstream(dir_ / "garbage.png") << "this is not a png";
  geom::Result<shadow::Image> garbage = shadow::read_png(dir_ / "garbage.png");
  ASSERT_FALSE(garbage.ok());
  EXPECT_EQ(garbage.error().code, geom::ErrorCode::kFormat);

  std::ofstream(dir_ / "empty.png").close();
  EXPECT_FALSE(shadow::read_png(dir_ / "empty.png").ok());

  ASSERT_TRUE(shadow::write_png(gradient(32, 32, 3), dir_ / "whole.png").ok());
  std::ifstream in(dir_ / "whole.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir_ / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  geom::Result<shadow::Image> cut = shadow::read_png(dir_ / "cut.png");
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.error().code, geom::ErrorCode::kFormat);
}

TEST_F(ImageIo, UnwritablePathFailsWithoutLeavingAFile) {
  const fs::path path = dir_ / "no" / "such" / "dir" / "x.png";
  geom::Status status = shadow::write_png(gradient(4, 4, 1), path);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, geom::ErrorCode::kIo);
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(ImageIo, MalformedImageIsRefused) {
  shadow::Image bad{.width = 4, .height = 4, .channels = 1};
  bad.pixels.resize(15);
  EXPECT_FALSE(shadow::write_png(bad, dir_ / "bad.png").ok());
  EXPECT_FALSE(fs::exists(dir_ / "bad.png"));
}

TEST(ImageCompare, IdenticalImagesDoNotDiffer) {
  const shadow::Image a = gradient(16, 9, 3);
  geom::Result<shadow::Comparison> result = shadow::compare(a, a);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->pixel_count, 16u * 9u);
  EXPECT_EQ(result->differing_count, 0u);
  EXPECT_EQ(result->differing_percent(), 0.0);
  EXPECT_EQ(result->diff.width, 16);
  EXPECT_EQ(result->diff.channels, 3);
}

TEST(ImageCompare, CountsSidesAndColoursTheDiff) {
  shadow::Image a{.width = 4, .height = 1, .channels = 1, .pixels = {0, 64, 128, 255}};
  shadow::Image b{.width = 4, .height = 1, .channels = 1, .pixels = {0, 128, 64, 255}};
  geom::Result<shadow::Comparison> result = shadow::compare(a, b);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->differing_count, 2u);
  EXPECT_DOUBLE_EQ(result->differing_percent(), 50.0);
  EXPECT_EQ(result->b_brighter_count, 1u);
  EXPECT_EQ(result->a_brighter_count, 1u);
  EXPECT_EQ(result->max_difference, 64);
  const auto& d = result->diff.pixels;
  // Pixel 1: B brighter (blue); pixel 2: A brighter (red); pixels 0, 3 grey.
  EXPECT_GT(d[3 * 1 + 2], d[3 * 1 + 0]);
  EXPECT_GT(d[3 * 2 + 0], d[3 * 2 + 2]);
  EXPECT_EQ(d[0], d[1]);
  EXPECT_EQ(d[1], d[2]);
  EXPECT_EQ(d[9], d[10]);
}

TEST(ImageCompare, ToleranceAndChannelCounts) {
  shadow::Image grey{.width = 2, .height = 1, .channels = 1, .pixels = {100, 200}};
  shadow::Image rgb{
      .width = 2, .height = 1, .channels = 3, .pixels = {100, 100, 100, 202, 199, 200}};
  geom::Result<shadow::Comparison> strict = shadow::compare(grey, rgb);
  ASSERT_TRUE(strict.ok());
  EXPECT_EQ(strict->differing_count, 1u);
  geom::Result<shadow::Comparison> loose = shadow::compare(grey, rgb, {.tolerance = 2});
  ASSERT_TRUE(loose.ok());
  EXPECT_EQ(loose->differing_count, 0u);
  // Alpha counts: the same colour, transparent, differs.
  shadow::Image rgba{
      .width = 2, .height = 1, .channels = 4, .pixels = {100, 100, 100, 0, 200, 200, 200, 255}};
  geom::Result<shadow::Comparison> alpha = shadow::compare(grey, rgba);
  ASSERT_TRUE(alpha.ok());
  EXPECT_EQ(alpha->differing_count, 1u);
}

TEST(ImageCompare, SizeMismatchIsAnError) {
  geom::Result<shadow::Comparison> result = shadow::compare(gradient(4, 4, 1), gradient(4, 5, 1));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, geom::ErrorCode::kRange);
  EXPECT_NE(result.error().message.find("4x5"), std::string::npos);
}

}  // namespace
