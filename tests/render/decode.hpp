#pragma once
// Test helpers: decode a video file with the FFmpeg libraries, to count its frames or to look at
// one of them.

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadsim::render::testing {

/// The video stream of a file, decoded frame after frame.
class VideoReader {
 public:
  explicit VideoReader(const std::string& path) : path_(path) {
    if (avformat_open_input(&fmt_, path.c_str(), nullptr, nullptr) < 0)
      throw std::runtime_error("cannot open " + path);
    avformat_find_stream_info(fmt_, nullptr);
    stream_ = av_find_best_stream(fmt_, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (stream_ < 0) throw std::runtime_error("no video stream in " + path);
    const AVCodecParameters* par = parameters();
    const AVCodec* codec = avcodec_find_decoder(par->codec_id);
    ctx_ = avcodec_alloc_context3(codec);
    avcodec_parameters_to_context(ctx_, par);
    ctx_->thread_count = 1;
    avcodec_open2(ctx_, codec, nullptr);
    packet_ = av_packet_alloc();
    frame_ = av_frame_alloc();
  }
  ~VideoReader() {
    av_frame_free(&frame_);
    av_packet_free(&packet_);
    avcodec_free_context(&ctx_);
    avformat_close_input(&fmt_);
  }
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  const AVCodecParameters* parameters() const { return fmt_->streams[stream_]->codecpar; }
  double fps() const { return av_q2d(fmt_->streams[stream_]->avg_frame_rate); }

  /// The next decoded frame (owned by the reader, valid until the next call), or nullptr at the
  /// end of the stream.
  const AVFrame* next() {
    for (;;) {
      if (avcodec_receive_frame(ctx_, frame_) == 0) return frame_;
      if (flushed_) return nullptr;
      if (av_read_frame(fmt_, packet_) < 0) {
        avcodec_send_packet(ctx_, nullptr);
        flushed_ = true;
        continue;
      }
      if (packet_->stream_index == stream_ && avcodec_send_packet(ctx_, packet_) < 0) {
        av_packet_unref(packet_);
        throw std::runtime_error("decoding error in " + path_);
      }
      av_packet_unref(packet_);
    }
  }

 private:
  std::string path_;
  AVFormatContext* fmt_ = nullptr;
  AVCodecContext* ctx_ = nullptr;
  AVPacket* packet_ = nullptr;
  AVFrame* frame_ = nullptr;
  int stream_ = -1;
  bool flushed_ = false;
};

struct DecodedVideo {
  std::string codec, pixel_format;
  int width = 0, height = 0;
  long frames = 0;
  double fps = 0;
};

inline DecodedVideo decodeVideo(const std::string& path) {
  VideoReader reader(path);
  const AVCodecParameters* par = reader.parameters();
  DecodedVideo out;
  out.codec = avcodec_get_name(par->codec_id);
  out.pixel_format = av_get_pix_fmt_name(static_cast<AVPixelFormat>(par->format));
  out.width = par->width;
  out.height = par->height;
  out.fps = reader.fps();
  while (reader.next()) ++out.frames;
  return out;
}

/// The RGB pixels (rows top to bottom) of frame `index` (0-based) of a video file.
struct DecodedFrame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

inline DecodedFrame decodeFrame(const std::string& path, long index) {
  VideoReader reader(path);
  const AVFrame* frame = nullptr;
  for (long k = 0; k <= index; ++k)
    if (!(frame = reader.next()))
      throw std::runtime_error(path + ": no frame " + std::to_string(index));
  DecodedFrame out;
  out.width = frame->width;
  out.height = frame->height;
  out.rgb.resize(static_cast<size_t>(out.width) * out.height * 3);
  SwsContext* sws =
      sws_getContext(out.width, out.height, static_cast<AVPixelFormat>(frame->format), out.width,
                     out.height, AV_PIX_FMT_RGB24, SWS_POINT, nullptr, nullptr, nullptr);
  std::uint8_t* dst[1] = {out.rgb.data()};
  const int stride[1] = {out.width * 3};
  sws_scale(sws, frame->data, frame->linesize, 0, out.height, dst, stride);
  sws_freeContext(sws);
  return out;
}

}  // namespace quadsim::render::testing
