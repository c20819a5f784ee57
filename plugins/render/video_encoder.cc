#include "plugins/render/video_encoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}
#include <libyuv/convert.h>

#include <filesystem>
#include <stdexcept>

#include "plugins/base/atomic_file.h"
#include "plugins/base/field_error.h"

namespace gymsim {
namespace {

std::string av_error(int error) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(error, text, sizeof text);
  return text;
}

// libswscale's converter from the frames' pixels to the codec's
SwsContext* swscale_to_yuv420p(const EncoderSettings& s, AVPixelFormat out) {
  const AVPixelFormat in = s.pixels == FramePixels::rgba ? AV_PIX_FMT_RGBA : AV_PIX_FMT_RGB24;
  return sws_getContext(s.width, s.height, in, s.width, s.height, out, SWS_BILINEAR, nullptr,
                        nullptr, nullptr);
}

}  // namespace

void AvFormatDeleter::operator()(AVFormatContext* fc) const {
  if (fc->pb && !(fc->oformat->flags & AVFMT_NOFILE)) avio_closep(&fc->pb);
  avformat_free_context(fc);
}
void AvCodecDeleter::operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
void AvFrameDeleter::operator()(AVFrame* f) const { av_frame_free(&f); }
void AvPacketDeleter::operator()(AVPacket* p) const { av_packet_free(&p); }
void SwsDeleter::operator()(SwsContext* s) const { sws_freeContext(s); }

void validate_frame_size(int width, int height) {
  if (width <= 0 || height <= 0) {
    throw FieldError("size", std::to_string(width) + "x" + std::to_string(height) +
                                 ": width and height must be positive");
  }
  if (width % 2 || height % 2) {
    throw FieldError("size", std::to_string(width) + "x" + std::to_string(height) +
                                 ": width and height must be even (H.264 yuv420p)");
  }
}

void EncoderSettings::validate() const {
  validate_frame_size(width, height);
  if (fps <= 0 || fps > 1000) throw FieldError("fps", "must be in [1, 1000]");
  if (crf < 0 || crf > 51) throw FieldError("crf", "must be in [0, 51]");
  if (threads < 0) throw FieldError("threads", "must be >= 0");
  if (converter != "libyuv" && converter != "swscale")
    throw FieldError("converter", "'" + converter + "': expected libyuv or swscale");
}

void check_video_path(const std::string& path) {
  check_output_file(path);
  const AVOutputFormat* format = av_guess_format(nullptr, path.c_str(), nullptr);
  if (!format)
    throw std::invalid_argument("cannot write " + path + ": unknown container (use .mp4)");
  // image muxers (.png, .jpg) write one file per frame, and some containers cannot hold H.264
  if ((format->flags & AVFMT_NOFILE) ||
      avformat_query_codec(format, AV_CODEC_ID_H264, FF_COMPLIANCE_NORMAL) != 1)
    throw std::invalid_argument("cannot write " + path + ": " + format->name +
                                " is not a container for H.264 video (use .mp4 or .mkv)");
}

void VideoEncoder::fail(const std::string& what, int error) const {
  throw std::runtime_error("cannot write " + path_ + ": " + what +
                           (error ? ": " + av_error(error) : std::string()));
}

VideoEncoder::VideoEncoder(std::string path, const EncoderSettings& settings)
    : path_(std::move(path)), settings_(settings) {
  settings_.validate();
  check_output_file(path_);
  remove_stale_temporaries(path_);
  partial_ = temporary_name(path_);
  // errors reach the user through fail(), as one line; FFmpeg's and x264's logs would add more
  av_log_set_level(AV_LOG_QUIET);

  // container from the final name (the partial name has no known extension)
  const AVOutputFormat* oformat = av_guess_format(nullptr, path_.c_str(), nullptr);
  if (!oformat) fail("unknown container (use .mp4)", 0);
  AVFormatContext* fc = nullptr;
  int e = avformat_alloc_output_context2(&fc, oformat, nullptr, partial_.c_str());
  if (e < 0 || !fc) fail("avformat_alloc_output_context2", e);
  format_.reset(fc);

  // H.264: libx264 if this libavcodec has it, else any H.264 encoder
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (!codec) fail("this libavcodec has no H.264 encoder (libx264)", 0);

  AVStream* stream = avformat_new_stream(fc, nullptr);
  if (!stream) fail("avformat_new_stream", 0);
  stream_index_ = stream->index;
  codec_.reset(avcodec_alloc_context3(codec));
  if (!codec_) fail("avcodec_alloc_context3", 0);
  AVCodecContext* c = codec_.get();
  c->width = settings_.width;
  c->height = settings_.height;
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->time_base = AVRational{1, settings_.fps};
  c->framerate = AVRational{settings_.fps, 1};
  c->gop_size = 2 * settings_.fps;
  c->thread_count = settings_.threads;
  // libyuv's and libswscale's RGB => yuv420p are BT.601, limited range: say so in the stream
  c->color_range = AVCOL_RANGE_MPEG;
  c->colorspace = AVCOL_SPC_SMPTE170M;
  c->color_primaries = AVCOL_PRI_SMPTE170M;
  c->color_trc = AVCOL_TRC_SMPTE170M;
  if (fc->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (std::string(codec->name) == "libx264") {
    if ((e = av_opt_set(c->priv_data, "preset", settings_.preset.c_str(), 0)) < 0)
      fail("libx264 preset '" + settings_.preset + "'", e);
    if (!settings_.tune.empty() &&
        (e = av_opt_set(c->priv_data, "tune", settings_.tune.c_str(), 0)) < 0)
      fail("libx264 tune '" + settings_.tune + "'", e);
    if ((e = av_opt_set_double(c->priv_data, "crf", settings_.crf, 0)) < 0) fail("libx264 crf", e);
  }
  if ((e = avcodec_open2(c, codec, nullptr)) < 0) fail("avcodec_open2", e);
  if ((e = avcodec_parameters_from_context(stream->codecpar, c)) < 0)
    fail("avcodec_parameters_from_context", e);
  stream->time_base = c->time_base;
  stream->avg_frame_rate = c->framerate;

  frame_.reset(av_frame_alloc());
  packet_.reset(av_packet_alloc());
  if (!frame_ || !packet_) fail("out of memory", 0);
  frame_->format = c->pix_fmt;
  frame_->width = c->width;
  frame_->height = c->height;
  if ((e = av_frame_get_buffer(frame_.get(), 0)) < 0) fail("av_frame_get_buffer", e);
  if (settings_.converter == "swscale") {
    sws_.reset(swscale_to_yuv420p(settings_, c->pix_fmt));
    if (!sws_) fail("sws_getContext", 0);
  }

  // the file, then the header (the moov atom moves to the front when finished)
  if (!(fc->oformat->flags & AVFMT_NOFILE) &&
      (e = avio_open(&fc->pb, partial_.c_str(), AVIO_FLAG_WRITE)) < 0)
    fail("avio_open", e);
  AVDictionary* options = nullptr;
  if (std::string(fc->oformat->name).find("mp4") != std::string::npos)
    av_dict_set(&options, "movflags", "+faststart", 0);
  e = avformat_write_header(fc, &options);
  av_dict_free(&options);
  if (e < 0) fail("avformat_write_header", e);
}

VideoEncoder::~VideoEncoder() {
  if (finished_) return;
  // reverse order of construction, the file closed before it is removed
  sws_.reset();
  packet_.reset();
  frame_.reset();
  codec_.reset();
  format_.reset();
  std::error_code ec;
  std::filesystem::remove(partial_, ec);
}

std::string VideoEncoder::encoder_name() const { return codec_->codec->name; }

size_t VideoEncoder::frame_bytes() const {
  return gymsim::frame_bytes(settings_.pixels, settings_.width, settings_.height);
}

void VideoEncoder::add_frame(const unsigned char* pixels, bool bottom_up) {
  if (finished_) throw std::logic_error("VideoEncoder: add_frame after finish");
  AVFrame* f = frame_.get();
  int e = av_frame_make_writable(f);
  if (e < 0) fail("av_frame_make_writable", e);
  const int stride = bytes_per_pixel(settings_.pixels) * settings_.width;
  if (sws_) {
    const uint8_t* src[1] = {
        bottom_up ? pixels + static_cast<size_t>(stride) * (settings_.height - 1) : pixels};
    const int src_stride[1] = {bottom_up ? -stride : stride};
    sws_scale(sws_.get(), src, src_stride, 0, settings_.height, f->data, f->linesize);
  } else {
    // libyuv names formats by the word, little-endian: its RAW is bytes R, G, B and its ABGR is
    // bytes R, G, B, A; a negative height reads the rows bottom first
    const int rows = bottom_up ? -settings_.height : settings_.height;
    const auto convert =
        settings_.pixels == FramePixels::rgba ? libyuv::ABGRToI420 : libyuv::RAWToI420;
    if (convert(pixels, stride, f->data[0], f->linesize[0], f->data[1], f->linesize[1], f->data[2],
                f->linesize[2], settings_.width, rows) != 0)
      fail("RGB => yuv420p (libyuv)", 0);
  }
  f->pts = frames_++;
  if ((e = avcodec_send_frame(codec_.get(), f)) < 0) fail("avcodec_send_frame", e);
  write_packets(false);
}

void VideoEncoder::write_packets(bool flushing) {
  AVPacket* p = packet_.get();
  AVStream* stream = format_->streams[stream_index_];
  while (true) {
    const int e = avcodec_receive_packet(codec_.get(), p);
    if (e == AVERROR(EAGAIN) || (flushing && e == AVERROR_EOF)) return;
    if (e < 0) fail("avcodec_receive_packet", e);
    if (p->duration == 0) p->duration = 1;  // one frame, in the codec's time base
    av_packet_rescale_ts(p, codec_->time_base, stream->time_base);
    p->stream_index = stream_index_;
    const int w = av_interleaved_write_frame(format_.get(), p);  // takes the packet's data
    if (w < 0) fail("av_interleaved_write_frame", w);
  }
}

void VideoEncoder::finish() {
  if (finished_) return;
  int e = avcodec_send_frame(codec_.get(), nullptr);
  if (e < 0) fail("avcodec_send_frame (flush)", e);
  write_packets(true);
  if ((e = av_write_trailer(format_.get())) < 0) fail("av_write_trailer", e);
  AVFormatContext* fc = format_.get();
  if (fc->pb && (e = avio_closep(&fc->pb)) < 0) fail("avio_close", e);
  finished_ = true;  // the temporary is gone either way
  publish_file(partial_, path_);
}

}  // namespace gymsim
