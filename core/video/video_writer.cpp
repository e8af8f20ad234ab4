#include "core/video/video_writer.hpp"

#include <cmath>
#include <deque>
#include <set>
#include <utility>

#include "core/errors.hpp"
#include "core/video/ffmpeg_internal.hpp"

namespace seedumi {

using namespace video_detail;

namespace {

enum class WriterState { Open = 0, Finished, Failed };

std::string quoted(const std::filesystem::path& path) {
  return "'" + path.string() + "'";
}

// The H.264 and MPEG-4 part 2 encoders this FFmpeg build has, for error messages.
std::string available_encoders() {
  std::set<std::string> names;
  void* iterator = nullptr;
  while (const AVCodec* codec = av_codec_iterate(&iterator)) {
    if (!av_codec_is_encoder(codec)) continue;
    if (codec->id == AV_CODEC_ID_H264 || codec->id == AV_CODEC_ID_MPEG4) names.insert(codec->name);
  }
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text.empty() ? "none" : text;
}

void validate(const VideoEncoderConfig& config) {
  // 4:2:0 chroma needs even sizes; every encoder we use works in 4:2:0.
  if (config.width <= 0 || config.height <= 0 || config.width % 2 != 0 || config.height % 2 != 0) {
    throw ConfigError("video size " + std::to_string(config.width) + "x" +
                      std::to_string(config.height) +
                      " is invalid: width and height must be even "
                      "and positive");
  }
  if (!std::isfinite(config.nominal_fps) || config.nominal_fps <= 0.0) {
    throw ConfigError("video nominal_fps must be positive, got " +
                      std::to_string(config.nominal_fps));
  }
  if (config.gop_frames < 1) throw ConfigError("video gop_frames must be >= 1");
  if (config.max_fragment_ms < 1) throw ConfigError("video max_fragment_ms must be >= 1");
  if (config.threads < 0) throw ConfigError("video threads must be >= 0 (0 = automatic)");
  if (config.bitrate_kbps < 0) throw ConfigError("video bitrate_kbps must be >= 0");
  if (config.qscale < 1 || config.qscale > 31) throw ConfigError("video qscale must be in 1..31");
}

AVPixelFormat choose_pixel_format(const AVCodec* codec) {
  if (codec->pix_fmts == nullptr) return AV_PIX_FMT_YUV420P;
  for (const AVPixelFormat* f = codec->pix_fmts; *f != AV_PIX_FMT_NONE; ++f) {
    if (*f == AV_PIX_FMT_YUV420P) return *f;
  }
  for (const AVPixelFormat* f = codec->pix_fmts; *f != AV_PIX_FMT_NONE; ++f) {
    if (*f == AV_PIX_FMT_YUVJ420P) return *f;  // mjpeg
  }
  return codec->pix_fmts[0];
}

bool has_private_option(AVCodecContext* context, const char* name) {
  return context->priv_data != nullptr &&
         av_opt_find(context->priv_data, name, nullptr, 0, 0) != nullptr;
}

}  // namespace

struct FragmentedMp4Writer::Impl {
  std::filesystem::path path;
  VideoEncoderConfig config;
  CodecContextPtr encoder;
  OutputFormatPtr muxer;
  AVStream* stream = nullptr;
  SwsPtr converter;
  FramePtr frame;
  PacketPtr packet;
  WriterState state = WriterState::Open;

  TimeNs first_t_ns = 0;
  std::int64_t last_pts_us = -1;
  std::int64_t last_key_pts_us = 0;
  std::int64_t frames_since_key = 0;
  std::int64_t frames_written = 0;
  std::int64_t packets_muxed = 0;
  std::int64_t frames_in_completed_fragments = 0;
  std::int64_t frame_period_us = 33'333;
  std::int64_t next_encoder_pts = 0;
  // Real pts of the frames inside the encoder, in order: B-frames are off, so
  // packets leave in input order and each takes the oldest.
  std::deque<std::int64_t> pending_pts_us;

  Impl(std::filesystem::path p, VideoEncoderConfig c) : path(std::move(p)), config(std::move(c)) {}

  void open_encoder();
  void open_muxer();
  void fail_io(const std::string& what, int err);
  void check_io(const std::string& what);
  void mux_ready_packets();
  void close_quietly();
};

void FragmentedMp4Writer::Impl::open_encoder() {
  const AVCodec* codec = avcodec_find_encoder_by_name(config.codec.c_str());
  if (codec == nullptr) {
    throw ConfigError("video codec '" + config.codec + "' is not available in this FFmpeg build (" +
                      std::string(av_version_info()) +
                      "); H.264 / MPEG-4 encoders available: " + available_encoders());
  }
  if (codec->type != AVMEDIA_TYPE_VIDEO) {
    throw ConfigError("codec '" + config.codec + "' is not a video encoder");
  }
  encoder.reset(avcodec_alloc_context3(codec));
  if (!encoder) throw ConfigError("cannot allocate encoder '" + config.codec + "'");
  AVCodecContext* c = encoder.get();
  c->width = config.width;
  c->height = config.height;
  c->pix_fmt = choose_pixel_format(codec);
  // The encoder sees frame indices at the nominal rate: some encoders reject a
  // microsecond time base (MPEG-4 part 2 allows at most 1/65535). The real
  // microsecond pts go to the muxer (see mux_ready_packets).
  c->framerate = av_d2q(config.nominal_fps, 65'535);
  c->time_base = av_inv_q(c->framerate);
  c->gop_size = config.gop_frames;
  c->max_b_frames = 0;  // B-frames would hold frames back from completed fragments
  c->thread_count = config.threads;
  // BT.601 limited range is what swscale produces by default; say so in the stream.
  c->colorspace = AVCOL_SPC_SMPTE170M;
  c->color_primaries = AVCOL_PRI_SMPTE170M;
  c->color_trc = AVCOL_TRC_SMPTE170M;
  c->color_range = c->pix_fmt == AV_PIX_FMT_YUVJ420P ? AVCOL_RANGE_JPEG : AVCOL_RANGE_MPEG;
  c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;  // MP4 keeps SPS/PPS in the sample description
  frame_period_us = std::max<std::int64_t>(1, std::llround(1e6 / config.nominal_fps));

  AVDictionary* options = nullptr;
  if (!config.preset.empty() && has_private_option(c, "preset")) {
    av_dict_set(&options, "preset", config.preset.c_str(), 0);
  }
  if (!config.tune.empty() && has_private_option(c, "tune")) {
    av_dict_set(&options, "tune", config.tune.c_str(), 0);
  }
  // A forced keyframe must be an IDR frame, or a fragment would not start decodable.
  if (has_private_option(c, "forced-idr")) av_dict_set(&options, "forced-idr", "1", 0);
  if (config.bitrate_kbps > 0) {
    c->bit_rate = std::int64_t(config.bitrate_kbps) * 1000;
  } else if (has_private_option(c, "crf")) {
    av_dict_set_int(&options, "crf", config.crf, 0);
  } else {
    c->flags |= AV_CODEC_FLAG_QSCALE;
    c->global_quality = FF_QP2LAMBDA * config.qscale;
  }
  QuietLogScope quiet;  // a failure becomes the exception's text instead
  take_last_log_error();
  const int err = avcodec_open2(c, codec, &options);
  av_dict_free(&options);
  if (err < 0) {
    throw ConfigError("cannot open video encoder '" + config.codec + "' (preset '" + config.preset +
                      "', tune '" + config.tune + "', " + std::to_string(config.width) + "x" +
                      std::to_string(config.height) + "): " + av_error_text(err) + log_suffix());
  }
}

void FragmentedMp4Writer::Impl::open_muxer() {
  AVFormatContext* raw = nullptr;
  int err = avformat_alloc_output_context2(&raw, nullptr, "mp4", path.c_str());
  if (err < 0 || raw == nullptr) {
    throw ConfigError("cannot create MP4 muxer for " + quoted(path) + ": " + av_error_text(err));
  }
  muxer.reset(raw);
  stream = avformat_new_stream(raw, nullptr);
  if (stream == nullptr) throw ConfigError("cannot add a video stream to " + quoted(path));
  stream->time_base = kMicrosecondBase;
  err = avcodec_parameters_from_context(stream->codecpar, encoder.get());
  if (err < 0) throw ConfigError("cannot copy encoder parameters: " + av_error_text(err));

  err = avio_open(&raw->pb, path.c_str(), AVIO_FLAG_WRITE);
  if (err < 0) {
    raw->pb = nullptr;
    throw IoError("cannot create video file " + quoted(path) + ": " + av_error_text(err));
  }
  AVDictionary* options = nullptr;
  // frag_keyframe: a fragment closes at each keyframe; empty_moov: the header
  // needs no sample table, so the file is valid before the first fragment;
  // flush_packets: avio hands bytes to the fd after every muxed packet, so a
  // closed fragment is in the kernel (and survives SIGKILL) when write returns.
  av_dict_set(&options, "movflags", "frag_keyframe+empty_moov+default_base_moof", 0);
  av_dict_set(&options, "flush_packets", "1", 0);
  QuietLogScope quiet;
  take_last_log_error();
  err = avformat_write_header(raw, &options);
  av_dict_free(&options);
  if (err < 0) fail_io("cannot write the MP4 header of", err);
  avio_flush(raw->pb);
  check_io("cannot write the MP4 header of");
}

void FragmentedMp4Writer::Impl::fail_io(const std::string& what, int err) {
  state = WriterState::Failed;
  throw IoError(what + " video file " + quoted(path) + ": " + av_error_text(err) + log_suffix());
}

void FragmentedMp4Writer::Impl::check_io(const std::string& what) {
  if (muxer->pb != nullptr && muxer->pb->error < 0) fail_io(what, muxer->pb->error);
}

void FragmentedMp4Writer::Impl::mux_ready_packets() {
  AVPacket* p = packet.get();
  for (;;) {
    const int err = avcodec_receive_packet(encoder.get(), p);
    if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
    if (err < 0) fail_io("cannot encode a frame for", err);
    const bool key = (p->flags & AV_PKT_FLAG_KEY) != 0;
    if (pending_pts_us.empty() || p->pts != p->dts) {
      av_packet_unref(p);
      state = WriterState::Failed;
      throw ConfigError("video encoder '" + config.codec + "' reorders frames, which " +
                        quoted(path) + " cannot record; choose settings without B-frames");
    }
    const std::int64_t pts_us = pending_pts_us.front();
    pending_pts_us.pop_front();
    p->pts = p->dts = av_rescale_q(pts_us, kMicrosecondBase, stream->time_base);
    // The muxer uses a sample's duration only for the very last one, written at
    // finish; every other duration comes from the next pts.
    p->duration = av_rescale_q(frame_period_us, kMicrosecondBase, stream->time_base);
    p->stream_index = stream->index;
    const int write_err = av_write_frame(muxer.get(), p);
    av_packet_unref(p);
    if (write_err < 0) fail_io("cannot write to", write_err);
    check_io("cannot write to");
    // frag_keyframe closes the previous fragment when a keyframe arrives, before
    // muxing it; flush_packets has pushed it to the fd. Flush again explicitly:
    // it is cheap and keeps the guarantee even if FFmpeg's defaults change.
    if (key && packets_muxed > 0) {
      avio_flush(muxer->pb);
      check_io("cannot write to");
      frames_in_completed_fragments = packets_muxed;
    }
    ++packets_muxed;
  }
}

void FragmentedMp4Writer::Impl::close_quietly() {
  if (muxer && muxer->pb != nullptr) avio_closep(&muxer->pb);
}

FragmentedMp4Writer::FragmentedMp4Writer(std::filesystem::path path, VideoEncoderConfig config)
    : impl_(std::make_unique<Impl>(std::move(path), std::move(config))) {
  install_log_routing();
  validate(impl_->config);
  impl_->open_encoder();
  impl_->open_muxer();
  impl_->frame.reset(av_frame_alloc());
  impl_->packet.reset(av_packet_alloc());
  if (!impl_->frame || !impl_->packet)
    throw IoError("out of memory opening " + quoted(impl_->path));
  AVFrame* f = impl_->frame.get();
  f->format = impl_->encoder->pix_fmt;
  f->width = impl_->config.width;
  f->height = impl_->config.height;
  if (av_frame_get_buffer(f, 0) < 0) throw IoError("out of memory opening " + quoted(impl_->path));
  impl_->converter.reset(sws_getContext(f->width, f->height, AV_PIX_FMT_BGR24, f->width, f->height,
                                        impl_->encoder->pix_fmt, SWS_BILINEAR, nullptr, nullptr,
                                        nullptr));
  if (!impl_->converter) {
    throw ConfigError("no BGR24 conversion to the pixel format of '" + impl_->config.codec + "'");
  }
}

FragmentedMp4Writer::~FragmentedMp4Writer() {
  try {
    finish();
  } catch (...) {  // a destructor must not throw; finish() reported what it could
  }
}

std::int64_t FragmentedMp4Writer::write_frame(const std::uint8_t* bgr, int width, int height,
                                              TimeNs t_host_ns) {
  Impl& m = *impl_;
  if (m.state == WriterState::Finished) {
    throw ConfigError("video file " + quoted(m.path) + " is already finished");
  }
  if (m.state == WriterState::Failed) {
    throw IoError("video file " + quoted(m.path) + " is unusable after an earlier write error");
  }
  if (width != m.config.width || height != m.config.height) {
    throw ConfigError("frame is " + std::to_string(width) + "x" + std::to_string(height) +
                      " but video file " + quoted(m.path) + " was opened for " +
                      std::to_string(m.config.width) + "x" + std::to_string(m.config.height));
  }
  if (bgr == nullptr) throw ConfigError("null frame pixels for " + quoted(m.path));

  std::int64_t pts_us = 0;
  if (m.frames_written == 0) {
    m.first_t_ns = t_host_ns;
  } else {
    // Floor division, so a timestamp before the first one is also bumped.
    const TimeNs delta_ns = t_host_ns - m.first_t_ns;
    pts_us = delta_ns >= 0 ? delta_ns / 1000 : -((-delta_ns + 999) / 1000);
    if (pts_us <= m.last_pts_us) pts_us = m.last_pts_us + 1;
  }

  AVFrame* f = m.frame.get();
  const int err = av_frame_make_writable(f);
  if (err < 0) m.fail_io("cannot allocate a frame for", err);
  const std::uint8_t* src[1] = {bgr};
  const int src_stride[1] = {3 * width};
  sws_scale(m.converter.get(), src, src_stride, 0, height, f->data, f->linesize);
  f->pts = m.next_encoder_pts++;
  // Fixed-quantiser encoders (mpeg4, libxvid) read the quality of each frame.
  f->quality = m.encoder->global_quality;
  const bool force_key =
      m.frames_written == 0 || m.frames_since_key >= m.config.gop_frames ||
      pts_us - m.last_key_pts_us >= std::int64_t(m.config.max_fragment_ms) * 1000;
  f->pict_type = force_key ? AV_PICTURE_TYPE_I : AV_PICTURE_TYPE_NONE;
  if (force_key) {
    m.last_key_pts_us = pts_us;
    m.frames_since_key = 0;
  }
  ++m.frames_since_key;

  m.pending_pts_us.push_back(pts_us);
  const int send_err = avcodec_send_frame(m.encoder.get(), f);
  if (send_err < 0) {
    m.pending_pts_us.pop_back();
    m.fail_io("cannot encode a frame for", send_err);
  }
  m.mux_ready_packets();
  m.last_pts_us = pts_us;
  ++m.frames_written;
  // What the container holds: the pts survives the round trip through its time base.
  return av_rescale_q(av_rescale_q(pts_us, kMicrosecondBase, m.stream->time_base),
                      m.stream->time_base, kMicrosecondBase);
}

void FragmentedMp4Writer::finish() {
  Impl& m = *impl_;
  if (m.state == WriterState::Finished) return;
  if (m.state == WriterState::Failed) {
    m.close_quietly();
    m.state = WriterState::Finished;
    return;
  }
  int err = avcodec_send_frame(m.encoder.get(), nullptr);
  if (err < 0 && err != AVERROR_EOF) {
    m.close_quietly();
    m.fail_io("cannot drain the encoder of", err);
  }
  try {
    m.mux_ready_packets();
  } catch (...) {
    m.close_quietly();
    throw;
  }
  err = av_write_trailer(m.muxer.get());
  if (err >= 0) {
    avio_flush(m.muxer->pb);
    if (m.muxer->pb->error < 0) err = m.muxer->pb->error;
  }
  const int close_err = avio_closep(&m.muxer->pb);
  if (err >= 0) err = close_err;
  if (err < 0) {
    m.state = WriterState::Failed;
    throw IoError("cannot finish video file " + quoted(m.path) + ": " + av_error_text(err) +
                  log_suffix());
  }
  m.frames_in_completed_fragments = m.packets_muxed;
  m.state = WriterState::Finished;
}

const std::filesystem::path& FragmentedMp4Writer::path() const {
  return impl_->path;
}
const VideoEncoderConfig& FragmentedMp4Writer::config() const {
  return impl_->config;
}
std::int64_t FragmentedMp4Writer::frames_written() const {
  return impl_->frames_written;
}
std::int64_t FragmentedMp4Writer::frames_in_completed_fragments() const {
  return impl_->frames_in_completed_fragments;
}
std::int64_t FragmentedMp4Writer::bytes_written() const {
  const auto& muxer = impl_->muxer;
  if (!muxer || muxer->pb == nullptr) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(impl_->path, ec);
    return ec ? 0 : std::int64_t(size);
  }
  return avio_tell(muxer->pb);
}

}  // namespace seedumi
