#include "render/video_encoder.hpp"

#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <filesystem>

#include "tests/render/decode.hpp"

namespace quadsim::render {
namespace {

Image gradient(int w, int h, int shift) {
  Image img{w, h, std::vector<std::uint8_t>(static_cast<size_t>(w) * h * 3)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.rgb.data() + 3 * (static_cast<size_t>(y) * w + x);
      p[0] = static_cast<std::uint8_t>(x + shift);
      p[1] = static_cast<std::uint8_t>(y);
      p[2] = 128;
    }
  return img;
}

TEST(VideoEncoder, WritesH264Yuv420pThatDecodesToEveryFrame) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "quadsim_encoder_test.mp4").string();
  {
    VideoEncoder enc(path, 320, 240, 30.0);
    for (int i = 0; i < 45; ++i) enc.addFrame(gradient(320, 240, i));
    enc.finish();
    EXPECT_EQ(enc.frames(), 45);
  }
  const testing::DecodedVideo v = testing::decodeVideo(path);
  EXPECT_EQ(v.codec, "h264");
  EXPECT_EQ(v.pixel_format, "yuv420p");
  EXPECT_EQ(v.width, 320);
  EXPECT_EQ(v.height, 240);
  EXPECT_EQ(v.frames, 45);
  EXPECT_NEAR(v.fps, 30.0, 1e-6);
  std::filesystem::remove(path);
}

TEST(VideoEncoder, ReportsFailures) {
  EXPECT_THROW(VideoEncoder("/nonexistent-dir/x.mp4", 320, 240, 30.0), std::runtime_error);
  EXPECT_THROW(VideoEncoder("/tmp/x.mp4", 321, 240, 30.0), std::invalid_argument);
  const std::string path =
      (std::filesystem::temp_directory_path() / "quadsim_encoder_size.mp4").string();
  VideoEncoder enc(path, 320, 240, 30.0);
  EXPECT_THROW(enc.addFrame(gradient(160, 120, 0)), std::invalid_argument);
  enc.finish();
  std::filesystem::remove(path);
}

TEST(Png, WritesAFileWithThePngSignature) {
  const std::string path = (std::filesystem::temp_directory_path() / "quadsim_test.png").string();
  writePng(path, gradient(64, 32, 0));
  FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  unsigned char sig[8] = {0};
  ASSERT_EQ(std::fread(sig, 1, 8, f), 8u);
  std::fclose(f);
  EXPECT_EQ(sig[1], 'P');
  EXPECT_EQ(sig[2], 'N');
  EXPECT_EQ(sig[3], 'G');
  std::filesystem::remove(path);
  EXPECT_THROW(writePng("/nonexistent-dir/x.png", gradient(8, 8, 0)), std::runtime_error);
}

}  // namespace
}  // namespace quadsim::render
