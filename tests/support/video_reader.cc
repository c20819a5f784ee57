#include "tests/support/video_reader.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include <memory>
#include <stdexcept>

#include "plugins/render/video_encoder.h"

namespace gymsim::testing {
namespace {

// an input file is closed, not freed as the encoder's output context is
struct InputDeleter {
  void operator()(AVFormatContext* fc) const { avformat_close_input(&fc); }
};

// decoding goes back through libswscale: a check of the encoder's colours by other code
struct SwsDeleter {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

}  // namespace

VideoInfo read_video(const std::string& path, bool keep_frames) {
  auto fail = [&](const std::string& what, int e) -> std::runtime_error {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    if (e) av_strerror(e, text, sizeof text);
    return std::runtime_error("cannot read " + path + ": " + what +
                              (e ? std::string(": ") + text : ""));
  };
  AVFormatContext* raw = nullptr;
  int e = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (e < 0) throw fail("avformat_open_input", e);
  std::unique_ptr<AVFormatContext, InputDeleter> fc(raw);
  if ((e = avformat_find_stream_info(fc.get(), nullptr)) < 0)
    throw fail("avformat_find_stream_info", e);
  const AVCodec* codec = nullptr;
  const int index = av_find_best_stream(fc.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  if (index < 0 || !codec) throw fail("no video stream", index < 0 ? index : 0);
  AVStream* stream = fc->streams[index];

  std::unique_ptr<AVCodecContext, AvCodecDeleter> c(avcodec_alloc_context3(codec));
  if (!c) throw fail("avcodec_alloc_context3", 0);
  if ((e = avcodec_parameters_to_context(c.get(), stream->codecpar)) < 0)
    throw fail("avcodec_parameters_to_context", e);
  if ((e = avcodec_open2(c.get(), codec, nullptr)) < 0) throw fail("avcodec_open2", e);

  VideoInfo info;
  info.codec = avcodec_get_name(stream->codecpar->codec_id);
  const char* pix = av_get_pix_fmt_name(static_cast<AVPixelFormat>(stream->codecpar->format));
  info.pix_fmt = pix ? pix : "";
  info.width = stream->codecpar->width;
  info.height = stream->codecpar->height;
  info.duration = fc->duration > 0 ? static_cast<double>(fc->duration) / AV_TIME_BASE : 0;
  info.fps = av_q2d(stream->avg_frame_rate);

  std::unique_ptr<AVFrame, AvFrameDeleter> frame(av_frame_alloc());
  std::unique_ptr<AVPacket, AvPacketDeleter> packet(av_packet_alloc());
  if (!frame || !packet) throw fail("out of memory", 0);
  std::unique_ptr<SwsContext, SwsDeleter> sws;
  auto receive = [&] {
    while ((e = avcodec_receive_frame(c.get(), frame.get())) >= 0) {
      ++info.frames;
      if (keep_frames) {
        if (!sws) {
          sws.reset(sws_getContext(
              frame->width, frame->height, static_cast<AVPixelFormat>(frame->format), frame->width,
              frame->height, AV_PIX_FMT_RGB24, SWS_BILINEAR, nullptr, nullptr, nullptr));
          if (!sws) throw fail("sws_getContext", 0);
        }
        std::vector<unsigned char> rgb(static_cast<size_t>(3) * frame->width * frame->height);
        uint8_t* dst[1] = {rgb.data()};
        const int stride[1] = {3 * frame->width};
        sws_scale(sws.get(), frame->data, frame->linesize, 0, frame->height, dst, stride);
        info.rgb.push_back(std::move(rgb));
      }
      av_frame_unref(frame.get());
    }
    if (e != AVERROR(EAGAIN) && e != AVERROR_EOF) throw fail("avcodec_receive_frame", e);
  };
  while ((e = av_read_frame(fc.get(), packet.get())) >= 0) {
    if (packet->stream_index == index) {
      const int s = avcodec_send_packet(c.get(), packet.get());
      av_packet_unref(packet.get());
      if (s < 0) throw fail("avcodec_send_packet", s);
      receive();
    } else {
      av_packet_unref(packet.get());
    }
  }
  if (e != AVERROR_EOF) throw fail("av_read_frame", e);
  if ((e = avcodec_send_packet(c.get(), nullptr)) < 0) throw fail("avcodec_send_packet", e);
  receive();
  return info;
}

}  // namespace gymsim::testing
