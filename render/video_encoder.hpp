#pragma once
// H.264 MP4 video through the FFmpeg libraries (libx264, yuv420p), and PNG stills.

#include <memory>
#include <string>

#include "render/scene_renderer.hpp"

namespace quadsim::render {

/// Writes frames of one size to an MP4 file. Every failure throws std::runtime_error with
/// FFmpeg's message; nothing fails silently.
class VideoEncoder {
 public:
  /// `width` and `height` must be even (yuv420p); `fps` > 0; `crf` in [0, 51].
  VideoEncoder(const std::string& path, int width, int height, double fps, int crf = 23);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// Encodes one frame (must match the encoder's size).
  void addFrame(const Image& image);

  /// Flushes the encoder and writes the MP4 trailer. Called by the destructor if not called
  /// (errors there are swallowed: call finish() to see them).
  void finish();

  long frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes an image as PNG through FFmpeg's PNG encoder. Throws std::runtime_error on failure.
void writePng(const std::string& path, const Image& image);

}  // namespace quadsim::render
