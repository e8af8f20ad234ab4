#include "core/export/constant_rate_mp4_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <utility>

#include "core/errors.hpp"

namespace seedumi::lerobot {

namespace {

std::string quoted(const std::filesystem::path& path) {
  return "'" + path.string() + "'";
}

std::string av_text(int err) {
  char buffer[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(err, buffer, sizeof buffer);
  return buffer;
}

bool has_private_option(AVCodecContext* context, const char* name) {
  return context->priv_data != nullptr &&
         av_opt_find(context->priv_data, name, nullptr, 0, 0) != nullptr;
}

struct CodecDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwsDeleter {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};
struct MuxerDeleter {
  void operator()(AVFormatContext* f) const {
    if (f->pb != nullptr) avio_closep(&f->pb);
    avformat_free_context(f);
  }
};

enum class State { Open = 1, Finished = 2, Failed = 3 };

}  // namespace

struct ConstantRateMp4Writer::Impl {
  std::filesystem::path path;
  int width_px = 0;
  int height_px = 0;
  int fps = 0;
  Mp4EncoderSettings settings;
  std::unique_ptr<AVCodecContext, CodecDeleter> encoder;
  std::unique_ptr<AVFormatContext, MuxerDeleter> muxer;
  std::unique_ptr<AVFrame, FrameDeleter> frame;
  std::unique_ptr<AVPacket, PacketDeleter> packet;
  std::unique_ptr<SwsContext, SwsDeleter> converter;
  AVStream* stream = nullptr;
  State state = State::Open;
  std::int64_t frames_written = 0;
  std::int64_t final_bytes = 0;

  [[noreturn]] void fail(const std::string& what, int err) {
    state = State::Failed;
    throw IoError(what + " video file " + quoted(path) + ": " + av_text(err));
  }

  void mux_ready_packets() {
    AVPacket* p = packet.get();
    for (;;) {
      const int err = avcodec_receive_packet(encoder.get(), p);
      if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
      if (err < 0) fail("cannot encode a frame for", err);
      p->duration = 1;  // one frame period in the encoder's 1/fps time base
      av_packet_rescale_ts(p, encoder->time_base, stream->time_base);
      p->stream_index = stream->index;
      const int write_err = av_interleaved_write_frame(muxer.get(), p);
      av_packet_unref(p);
      if (write_err < 0) fail("cannot write to", write_err);
    }
  }
};

ConstantRateMp4Writer::ConstantRateMp4Writer(std::filesystem::path path, int width_px,
                                             int height_px, int fps, Mp4EncoderSettings settings)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = std::move(path);
  m.width_px = width_px;
  m.height_px = height_px;
  m.fps = fps;
  m.settings = std::move(settings);
  // yuv420p halves the chroma planes: odd sizes cannot be encoded exactly.
  if (width_px <= 0 || height_px <= 0 || width_px % 2 != 0 || height_px % 2 != 0) {
    throw ConfigError("video " + quoted(m.path) + ": size " + std::to_string(width_px) + "x" +
                      std::to_string(height_px) + " must be even and positive");
  }
  if (fps < 1) throw ConfigError("video " + quoted(m.path) + ": fps must be >= 1");
  if (m.settings.gop_frames < 1) {
    throw ConfigError("video " + quoted(m.path) + ": gop_frames must be >= 1");
  }

  const AVCodec* codec = avcodec_find_encoder_by_name(m.settings.codec.c_str());
  if (codec == nullptr || codec->type != AVMEDIA_TYPE_VIDEO) {
    throw ConfigError("video encoder '" + m.settings.codec + "' for " + quoted(m.path) +
                      " is not in this FFmpeg build (" + av_version_info() + ")");
  }
  m.encoder.reset(avcodec_alloc_context3(codec));
  if (!m.encoder) throw ConfigError("cannot allocate encoder '" + m.settings.codec + "'");
  AVCodecContext* c = m.encoder.get();
  c->width = width_px;
  c->height = height_px;
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->time_base = AVRational{1, fps};
  c->framerate = AVRational{fps, 1};
  c->gop_size = m.settings.gop_frames;
  c->max_b_frames = 0;  // pts == dts: no reordering, no edit list
  c->thread_count = m.settings.threads;
  c->colorspace = AVCOL_SPC_SMPTE170M;
  c->color_primaries = AVCOL_PRI_SMPTE170M;
  c->color_trc = AVCOL_TRC_SMPTE170M;
  c->color_range = AVCOL_RANGE_MPEG;
  c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;  // MP4 keeps SPS/PPS in avcC

  AVDictionary* options = nullptr;
  if (!m.settings.preset.empty() && has_private_option(c, "preset")) {
    av_dict_set(&options, "preset", m.settings.preset.c_str(), 0);
  }
  if (has_private_option(c, "crf")) av_dict_set_int(&options, "crf", m.settings.crf, 0);
  // A forced keyframe must be an IDR, so an episode's first frame decodes on its own.
  if (has_private_option(c, "forced-idr")) av_dict_set(&options, "forced-idr", "1", 0);
  // x264 prints its encode summary at info level on every close; an export of
  // many files would flood stderr with it.
  if (has_private_option(c, "x264-params")) av_dict_set(&options, "x264-params", "log=-1", 0);
  int err = avcodec_open2(c, codec, &options);
  av_dict_free(&options);
  if (err < 0) {
    throw ConfigError("cannot open video encoder '" + m.settings.codec + "' for " + quoted(m.path) +
                      ": " + av_text(err));
  }

  AVFormatContext* raw = nullptr;
  err = avformat_alloc_output_context2(&raw, nullptr, "mp4", m.path.c_str());
  if (err < 0 || raw == nullptr) {
    throw ConfigError("cannot create an MP4 muxer for " + quoted(m.path) + ": " + av_text(err));
  }
  m.muxer.reset(raw);
  m.stream = avformat_new_stream(raw, nullptr);
  if (m.stream == nullptr) throw ConfigError("cannot add a video stream to " + quoted(m.path));
  m.stream->time_base = c->time_base;  // the muxer raises it to a multiple of fps
  m.stream->avg_frame_rate = c->framerate;
  err = avcodec_parameters_from_context(m.stream->codecpar, c);
  if (err < 0) throw ConfigError("cannot copy encoder parameters: " + av_text(err));
  err = avio_open(&raw->pb, m.path.c_str(), AVIO_FLAG_WRITE);
  if (err < 0) {
    raw->pb = nullptr;
    throw IoError("cannot create video file " + quoted(m.path) + ": " + av_text(err));
  }
  AVDictionary* mux_options = nullptr;
  if (m.settings.faststart) av_dict_set(&mux_options, "movflags", "+faststart", 0);
  err = avformat_write_header(raw, &mux_options);
  av_dict_free(&mux_options);
  if (err < 0) m.fail("cannot write the header of", err);
  if (m.stream->time_base.den % fps != 0 || m.stream->time_base.num != 1) {
    // Never seen with FFmpeg's MP4 muxer; if it happens pts would not be exact.
    throw FormatError("the MP4 muxer chose time base " + std::to_string(m.stream->time_base.num) +
                      "/" + std::to_string(m.stream->time_base.den) + " for " + quoted(m.path) +
                      ", not a multiple of 1/" + std::to_string(fps));
  }

  m.frame.reset(av_frame_alloc());
  m.packet.reset(av_packet_alloc());
  if (!m.frame || !m.packet) throw IoError("out of memory opening " + quoted(m.path));
  AVFrame* f = m.frame.get();
  f->format = AV_PIX_FMT_YUV420P;
  f->width = width_px;
  f->height = height_px;
  if (av_frame_get_buffer(f, 0) < 0) throw IoError("out of memory opening " + quoted(m.path));
  m.converter.reset(sws_getContext(width_px, height_px, AV_PIX_FMT_RGB24, width_px, height_px,
                                   AV_PIX_FMT_YUV420P, SWS_BILINEAR | SWS_ACCURATE_RND, nullptr,
                                   nullptr, nullptr));
  if (!m.converter) throw ConfigError("no RGB24 to yuv420p conversion for " + quoted(m.path));
}

ConstantRateMp4Writer::~ConstantRateMp4Writer() = default;

std::int64_t ConstantRateMp4Writer::write_rgb(std::span<const std::uint8_t> rgb, KeyFrame key) {
  Impl& m = *impl_;
  if (m.state == State::Finished) {
    throw ConfigError("video file " + quoted(m.path) + " is already finished");
  }
  if (m.state == State::Failed) {
    throw IoError("video file " + quoted(m.path) + " is unusable after an earlier error");
  }
  const auto expected =
      static_cast<std::size_t>(m.width_px) * static_cast<std::size_t>(m.height_px) * 3;
  if (rgb.size() != expected) {
    throw ConfigError("frame of " + std::to_string(rgb.size()) + " bytes for video file " +
                      quoted(m.path) + ", which takes " + std::to_string(m.width_px) + "x" +
                      std::to_string(m.height_px) + " RGB (" + std::to_string(expected) +
                      " bytes)");
  }
  AVFrame* f = m.frame.get();
  int err = av_frame_make_writable(f);
  if (err < 0) m.fail("cannot allocate a frame for", err);
  const std::uint8_t* src[1] = {rgb.data()};
  const int src_stride[1] = {3 * m.width_px};
  sws_scale(m.converter.get(), src, src_stride, 0, m.height_px, f->data, f->linesize);
  f->pts = m.frames_written;  // exactly frame_index / fps in the 1/fps time base
  f->pict_type = key == KeyFrame::Force ? AV_PICTURE_TYPE_I : AV_PICTURE_TYPE_NONE;
  err = avcodec_send_frame(m.encoder.get(), f);
  if (err < 0) m.fail("cannot encode a frame for", err);
  m.mux_ready_packets();
  return m.frames_written++;
}

void ConstantRateMp4Writer::finish() {
  Impl& m = *impl_;
  if (m.state == State::Finished) return;
  if (m.state == State::Failed) {
    m.muxer.reset();
    m.state = State::Finished;
    return;
  }
  int err = avcodec_send_frame(m.encoder.get(), nullptr);
  if (err < 0 && err != AVERROR_EOF) m.fail("cannot drain the encoder of", err);
  m.mux_ready_packets();
  err = av_write_trailer(m.muxer.get());
  if (err < 0) m.fail("cannot finish", err);
  m.final_bytes = avio_size(m.muxer->pb);
  err = avio_closep(&m.muxer->pb);
  if (err < 0) m.fail("cannot close", err);
  m.state = State::Finished;
}

const std::filesystem::path& ConstantRateMp4Writer::path() const {
  return impl_->path;
}
std::int64_t ConstantRateMp4Writer::frames_written() const {
  return impl_->frames_written;
}
std::int64_t ConstantRateMp4Writer::bytes_written() const {
  const Impl& m = *impl_;
  if (m.muxer && m.muxer->pb != nullptr) return avio_tell(m.muxer->pb);
  return m.final_bytes;
}

}  // namespace seedumi::lerobot
