#pragma once
// Test helper: decodes a video file with the FFmpeg libraries and counts its frames.

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include <cstdint>
#include <vector>

#include <stdexcept>
#include <string>

namespace quadsim::render::testing {

struct DecodedVideo {
  std::string codec, pixel_format;
  int width = 0, height = 0;
  long frames = 0;
  double fps = 0;
};

inline DecodedVideo decodeVideo(const std::string& path) {
  DecodedVideo out;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0)
    throw std::runtime_error("cannot open " + path);
  avformat_find_stream_info(fmt, nullptr);
  const int s = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (s < 0) throw std::runtime_error("no video stream in " + path);
  const AVCodecParameters* par = fmt->streams[s]->codecpar;
  const AVCodec* codec = avcodec_find_decoder(par->codec_id);
  AVCodecContext* ctx = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(ctx, par);
  ctx->thread_count = 1;
  avcodec_open2(ctx, codec, nullptr);
  out.codec = avcodec_get_name(par->codec_id);
  out.pixel_format = av_get_pix_fmt_name(static_cast<AVPixelFormat>(par->format));
  out.width = par->width;
  out.height = par->height;
  out.fps = av_q2d(fmt->streams[s]->avg_frame_rate);
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto receive = [&] {
    while (avcodec_receive_frame(ctx, frame) == 0) ++out.frames;
  };
  while (av_read_frame(fmt, pkt) >= 0) {
    if (pkt->stream_index == s) {
      int r;
      while ((r = avcodec_send_packet(ctx, pkt)) == AVERROR(EAGAIN)) receive();
      if (r < 0) throw std::runtime_error("decoding error in " + path);
      receive();
    }
    av_packet_unref(pkt);
  }
  avcodec_send_packet(ctx, nullptr);
  receive();
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&ctx);
  avformat_close_input(&fmt);
  return out;
}

/// The RGB pixels (rows top to bottom) of frame `index` (0-based) of a video file.
struct DecodedFrame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

inline DecodedFrame decodeFrame(const std::string& path, long index) {
  DecodedFrame out;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0)
    throw std::runtime_error("cannot open " + path);
  avformat_find_stream_info(fmt, nullptr);
  const int s = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (s < 0) throw std::runtime_error("no video stream in " + path);
  const AVCodecParameters* par = fmt->streams[s]->codecpar;
  AVCodecContext* ctx = avcodec_alloc_context3(avcodec_find_decoder(par->codec_id));
  avcodec_parameters_to_context(ctx, par);
  ctx->thread_count = 1;
  avcodec_open2(ctx, ctx->codec, nullptr);
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  long seen = 0;
  auto receive = [&] {
    while (out.rgb.empty() && avcodec_receive_frame(ctx, frame) == 0) {
      if (seen++ != index) continue;
      out.width = frame->width;
      out.height = frame->height;
      out.rgb.resize(static_cast<size_t>(out.width) * out.height * 3);
      SwsContext* sws = sws_getContext(out.width, out.height, static_cast<AVPixelFormat>(frame->format),
                                       out.width, out.height, AV_PIX_FMT_RGB24, SWS_POINT,
                                       nullptr, nullptr, nullptr);
      std::uint8_t* dst[1] = {out.rgb.data()};
      const int stride[1] = {out.width * 3};
      sws_scale(sws, frame->data, frame->linesize, 0, out.height, dst, stride);
      sws_freeContext(sws);
    }
  };
  while (out.rgb.empty() && av_read_frame(fmt, pkt) >= 0) {
    if (pkt->stream_index == s && avcodec_send_packet(ctx, pkt) >= 0) receive();
    av_packet_unref(pkt);
  }
  if (out.rgb.empty()) {
    avcodec_send_packet(ctx, nullptr);
    receive();
  }
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&ctx);
  avformat_close_input(&fmt);
  if (out.rgb.empty()) throw std::runtime_error(path + ": no frame " + std::to_string(index));
  return out;
}

}  // namespace quadsim::render::testing
