#include "render/video_encoder.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace quadsim::render {
namespace {

std::string avError(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof(buf));
  return buf;
}

void check(int code, const std::string& what) {
  if (code < 0) throw std::runtime_error("video: " + what + ": " + avError(code));
}

}  // namespace

struct VideoEncoder::Impl {
  std::string path;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  long frames = 0;
  bool finished = false;
  bool header_written = false;

  void drain(bool flushing) {
    while (true) {
      const int r = avcodec_receive_packet(codec, packet);
      if (r == AVERROR(EAGAIN) || (flushing && r == AVERROR_EOF)) return;
      check(r, "encoding a frame of " + path);
      packet->duration = 1;  // one frame in the codec's time base, so the last frame has a length
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(format, packet), "writing " + path);
    }
  }

  ~Impl() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
};

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, double fps, int crf)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  av_log_set_level(AV_LOG_ERROR);  // the library never prints: errors come back as exceptions
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw std::invalid_argument("video: width and height must be positive and even");
  if (!(fps > 0)) throw std::invalid_argument("video: fps must be positive");

  // container and H.264 encoder
  check(avformat_alloc_output_context2(&m.format, nullptr, "mp4", path.c_str()),
        "creating " + path);
  const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
  if (!h264) h264 = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (!h264) throw std::runtime_error("video: no H.264 encoder in this FFmpeg build");
  m.stream = avformat_new_stream(m.format, nullptr);
  m.codec = avcodec_alloc_context3(h264);
  if (!m.stream || !m.codec) throw std::runtime_error("video: out of memory");
  const int fps_num = static_cast<int>(std::lround(fps * 1000));
  m.codec->width = width;
  m.codec->height = height;
  m.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  m.codec->time_base = AVRational{1000, fps_num};
  m.codec->framerate = AVRational{fps_num, 1000};
  m.codec->gop_size = static_cast<int>(std::lround(fps * 2));
  if (m.format->oformat->flags & AVFMT_GLOBALHEADER) m.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(m.codec->priv_data, "preset", "veryfast", 0);
  av_opt_set(m.codec->priv_data, "crf", std::to_string(crf).c_str(), 0);
  check(avcodec_open2(m.codec, h264, nullptr), "opening the H.264 encoder");
  check(avcodec_parameters_from_context(m.stream->codecpar, m.codec), "configuring the stream");
  m.stream->time_base = m.codec->time_base;
  m.stream->avg_frame_rate = m.codec->framerate;

  // output file and header
  check(avio_open(&m.format->pb, path.c_str(), AVIO_FLAG_WRITE), "opening " + path);
  check(avformat_write_header(m.format, nullptr), "writing the header of " + path);
  m.header_written = true;

  // frame buffers and the RGB -> YUV converter
  m.frame = av_frame_alloc();
  m.packet = av_packet_alloc();
  if (!m.frame || !m.packet) throw std::runtime_error("video: out of memory");
  m.frame->format = AV_PIX_FMT_YUV420P;
  m.frame->width = width;
  m.frame->height = height;
  check(av_frame_get_buffer(m.frame, 0), "allocating a frame");
  m.sws = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                         SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (!m.sws) throw std::runtime_error("video: cannot create the colour converter");
}

VideoEncoder::~VideoEncoder() {
  try {
    finish();
  } catch (...) {
    // destructor: the caller who wants errors calls finish() first
  }
}

void VideoEncoder::addFrame(const Image& image) {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("video: frame added after finish()");
  if (image.width != m.codec->width || image.height != m.codec->height)
    throw std::invalid_argument("video: frame size differs from the encoder's");
  check(av_frame_make_writable(m.frame), "preparing a frame");
  const uint8_t* src[1] = {image.rgb.data()};
  const int stride[1] = {image.width * 3};
  sws_scale(m.sws, src, stride, 0, image.height, m.frame->data, m.frame->linesize);
  m.frame->pts = m.frames++;
  check(avcodec_send_frame(m.codec, m.frame), "encoding a frame of " + m.path);
  m.drain(false);
}

void VideoEncoder::finish() {
  Impl& m = *impl_;
  if (m.finished || !m.header_written) return;
  m.finished = true;
  check(avcodec_send_frame(m.codec, nullptr), "flushing the encoder");
  m.drain(true);
  check(av_write_trailer(m.format), "writing the trailer of " + m.path);
  check(avio_closep(&m.format->pb), "closing " + m.path);
}

long VideoEncoder::frames() const { return impl_->frames; }

void writePng(const std::string& path, const Image& image) {
  const AVCodec* png = avcodec_find_encoder(AV_CODEC_ID_PNG);
  if (!png) throw std::runtime_error("png: no PNG encoder in this FFmpeg build");
  AVCodecContext* c = avcodec_alloc_context3(png);
  AVFrame* f = av_frame_alloc();
  AVPacket* p = av_packet_alloc();
  auto cleanup = [&] {
    av_packet_free(&p);
    av_frame_free(&f);
    avcodec_free_context(&c);
  };
  try {
    c->width = image.width;
    c->height = image.height;
    c->pix_fmt = AV_PIX_FMT_RGB24;
    c->time_base = AVRational{1, 1};
    check(avcodec_open2(c, png, nullptr), "opening the PNG encoder");
    f->format = AV_PIX_FMT_RGB24;
    f->width = image.width;
    f->height = image.height;
    check(av_frame_get_buffer(f, 0), "allocating a frame");
    for (int r = 0; r < image.height; ++r)
      std::copy_n(image.rgb.data() + static_cast<size_t>(r) * image.width * 3, image.width * 3,
                  f->data[0] + r * f->linesize[0]);
    check(avcodec_send_frame(c, f), "encoding " + path);
    check(avcodec_receive_packet(c, p), "encoding " + path);
    FILE* out = std::fopen(path.c_str(), "wb");
    if (!out) throw std::runtime_error("png: cannot open " + path + " for writing");
    const bool ok = std::fwrite(p->data, 1, p->size, out) == static_cast<size_t>(p->size);
    if (std::fclose(out) != 0 || !ok) throw std::runtime_error("png: write failed: " + path);
  } catch (...) {
    cleanup();
    throw;
  }
  cleanup();
}

}  // namespace quadsim::render
