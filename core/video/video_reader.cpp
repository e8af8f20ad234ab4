#include "core/video/video_reader.hpp"

#include <algorithm>
#include <array>
#include <fstream>

#include "core/errors.hpp"
#include "core/video/ffmpeg_internal.hpp"

namespace seedumi {

using namespace video_detail;

namespace {

std::string quoted(const std::filesystem::path& path) {
  return "'" + path.string() + "'";
}

struct PacketEntry {
  std::int64_t pts_us = 0;
  std::int64_t duration_us = 0;
  bool key = false;
};

struct OpenedInput {
  std::unique_ptr<BoundedFileInput> file;  // declared first: outlives format
  InputFormatPtr format;
  int stream_index = -1;
};

OpenedInput open_input(const std::filesystem::path& path) {
  install_log_routing();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw FormatError("video file " + quoted(path) + " does not exist");
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw FormatError("video path " + quoted(path) + " is not a regular file");
  }
  OpenedInput input;
  input.file = BoundedFileInput::open(path, mp4_readable_prefix(path));
  if (!input.file) throw FormatError("cannot open video file " + quoted(path) + " for reading");
  AVFormatContext* raw = avformat_alloc_context();
  if (raw == nullptr) throw FormatError("out of memory reading " + quoted(path));
  raw->pb = input.file->io();
  raw->flags |= AVFMT_FLAG_CUSTOM_IO;
  QuietLogScope quiet;
  take_last_log_error();
  // Force the MP4 demuxer: probing would happily read a .txt file as ANSI art.
  const AVInputFormat* mp4 = av_find_input_format("mp4");
  const int err = avformat_open_input(&raw, path.c_str(), mp4, nullptr);
  if (err < 0) {  // avformat_open_input has freed raw
    throw FormatError("cannot read video file " + quoted(path) + " as MP4: " + av_error_text(err) +
                      log_suffix());
  }
  input.format.reset(raw);
  input.stream_index = av_find_best_stream(raw, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (input.stream_index < 0) {
    throw FormatError("video file " + quoted(path) + " has no video stream");
  }
  const AVCodecParameters* par = raw->streams[input.stream_index]->codecpar;
  // MPEG-4 part 2 in MP4 leaves the size to the bitstream: parse a few packets.
  if (par->width <= 0 || par->height <= 0) avformat_find_stream_info(raw, nullptr);
  if (par->width <= 0 || par->height <= 0) {
    throw FormatError("video file " + quoted(path) + " has a video stream without a frame size");
  }
  return input;
}

// Demuxes every packet of the video stream. Stops at the first sample that is
// cut short (a file whose writer was killed mid-fragment) or unreadable.
std::vector<PacketEntry> scan_packets(const OpenedInput& input) {
  QuietLogScope quiet;
  AVFormatContext* format = input.format.get();
  const AVRational time_base = format->streams[input.stream_index]->time_base;
  PacketPtr packet(av_packet_alloc());
  if (!packet) throw FormatError("out of memory reading " + std::string(format->url));
  std::vector<PacketEntry> entries;
  while (av_read_frame(format, packet.get()) >= 0) {
    AVPacket* p = packet.get();
    const bool usable = p->stream_index == input.stream_index && p->size > 0;
    if ((p->flags & AV_PKT_FLAG_CORRUPT) != 0) {
      av_packet_unref(p);
      break;
    }
    const std::int64_t pts = p->pts != AV_NOPTS_VALUE ? p->pts : p->dts;
    if (usable && pts != AV_NOPTS_VALUE) {
      entries.push_back({av_rescale_q(pts, time_base, kMicrosecondBase),
                         av_rescale_q(p->duration, time_base, kMicrosecondBase),
                         (p->flags & AV_PKT_FLAG_KEY) != 0});
    }
    av_packet_unref(p);
  }
  std::sort(entries.begin(), entries.end(),
            [](const PacketEntry& a, const PacketEntry& b) { return a.pts_us < b.pts_us; });
  take_last_log_error();
  return entries;
}

// A finished fragmented MP4 ends with mfra, whose last box mfro holds its size.
bool ends_with_fragment_index(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 16) return false;
  std::array<unsigned char, 16> tail{};
  in.seekg(size - 16);
  in.read(reinterpret_cast<char*>(tail.data()), 16);
  if (!in) return false;
  auto be32 = [](const unsigned char* b) {
    return std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[2]) << 8 |
           std::uint32_t(b[3]);
  };
  if (be32(tail.data()) != 16 || std::string(reinterpret_cast<char*>(tail.data() + 4), 4) != "mfro")
    return false;
  const std::uint32_t mfra_size = be32(tail.data() + 12);
  if (mfra_size < 16 || std::streamoff(mfra_size) > size) return false;
  std::array<char, 4> type{};
  in.seekg(size - std::streamoff(mfra_size) + 4);
  in.read(type.data(), 4);
  return in && std::string(type.data(), 4) == "mfra";
}

}  // namespace

struct VideoReader::Impl {
  std::filesystem::path path;
  OpenedInput input;
  AVStream* stream = nullptr;
  CodecContextPtr decoder;
  FramePtr frame;
  PacketPtr packet;
  SwsPtr converter;
  std::vector<PacketEntry> entries;
  std::vector<std::int64_t> pts_list_us;
  // Decoder position, to decode forward without seeking when reading in order.
  std::int64_t last_output_index = -1;
  bool demuxer_drained = false;
  DecodedFrame cached;
  bool have_cached = false;

  void seek_to_keyframe_before(std::int64_t index);
  // Converts into `out`, reusing its pixel buffer.
  void convert(const AVFrame* decoded, std::int64_t index, DecodedFrame& out);
  std::int64_t exact_index(std::int64_t pts_us) const;
  bool feed_one_packet();
};

std::int64_t VideoReader::Impl::exact_index(std::int64_t pts_us) const {
  const auto it = std::lower_bound(pts_list_us.begin(), pts_list_us.end(), pts_us);
  if (it == pts_list_us.end() || *it != pts_us) return -1;
  return it - pts_list_us.begin();
}

void VideoReader::Impl::seek_to_keyframe_before(std::int64_t index) {
  std::int64_t key = index;
  while (key > 0 && !entries[std::size_t(key)].key) --key;
  const std::int64_t target =
      av_rescale_q(entries[std::size_t(key)].pts_us, kMicrosecondBase, stream->time_base);
  QuietLogScope quiet;
  const int err = av_seek_frame(input.format.get(), stream->index, target, AVSEEK_FLAG_BACKWARD);
  if (err < 0) {
    throw FormatError("cannot seek to " + std::to_string(entries[std::size_t(key)].pts_us) +
                      " us in video file " + quoted(path) + ": " + av_error_text(err) +
                      log_suffix());
  }
  avcodec_flush_buffers(decoder.get());
  last_output_index = -1;
  demuxer_drained = false;
}

// Sends the next packet of the stream to the decoder; at the end of the data
// (or at a sample cut short by a crash) starts draining it. False once drained.
bool VideoReader::Impl::feed_one_packet() {
  if (demuxer_drained) return false;
  QuietLogScope quiet;
  AVPacket* p = packet.get();
  for (;;) {
    if (av_read_frame(input.format.get(), p) < 0 || (p->flags & AV_PKT_FLAG_CORRUPT) != 0) {
      av_packet_unref(p);
      avcodec_send_packet(decoder.get(), nullptr);
      demuxer_drained = true;
      return true;
    }
    if (p->stream_index != stream->index) {
      av_packet_unref(p);
      continue;
    }
    const int err = avcodec_send_packet(decoder.get(), p);
    av_packet_unref(p);
    // Invalid data in one packet is reported when its frame is missing.
    if (err < 0 && err != AVERROR_INVALIDDATA) {
      throw FormatError("cannot decode video file " + quoted(path) + ": " + av_error_text(err) +
                        log_suffix());
    }
    return true;
  }
}

void VideoReader::Impl::convert(const AVFrame* decoded, std::int64_t index, DecodedFrame& out) {
  out.index = index;
  out.pts_us = pts_list_us[std::size_t(index)];
  out.width = decoded->width;
  out.height = decoded->height;
  converter.reset(sws_getCachedContext(
      converter.release(), decoded->width, decoded->height, AVPixelFormat(decoded->format),
      decoded->width, decoded->height, AV_PIX_FMT_BGR24, SWS_BILINEAR, nullptr, nullptr, nullptr));
  if (!converter) throw FormatError("cannot convert the frames of " + quoted(path) + " to BGR");
  out.bgr.resize(std::size_t(out.width) * std::size_t(out.height) * 3);
  std::uint8_t* dst[1] = {out.bgr.data()};
  const int dst_stride[1] = {3 * out.width};
  sws_scale(converter.get(), decoded->data, decoded->linesize, 0, decoded->height, dst, dst_stride);
}

VideoReader::VideoReader(const std::filesystem::path& path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.input = open_input(path);
  m.stream = m.input.format->streams[m.input.stream_index];
  m.entries = scan_packets(m.input);
  m.pts_list_us.reserve(m.entries.size());
  for (const auto& e : m.entries) m.pts_list_us.push_back(e.pts_us);

  const AVCodec* codec = avcodec_find_decoder(m.stream->codecpar->codec_id);
  if (codec == nullptr) {
    throw FormatError("video file " + quoted(path) + " uses codec '" +
                      avcodec_get_name(m.stream->codecpar->codec_id) +
                      "', for which this FFmpeg build has no decoder");
  }
  m.decoder.reset(avcodec_alloc_context3(codec));
  m.frame.reset(av_frame_alloc());
  m.packet.reset(av_packet_alloc());
  if (!m.decoder || !m.frame || !m.packet)
    throw FormatError("out of memory reading " + quoted(path));
  int err = avcodec_parameters_to_context(m.decoder.get(), m.stream->codecpar);
  if (err >= 0) {
    m.decoder->pkt_timebase = m.stream->time_base;
    m.decoder->thread_count = 1;  // review decodes a few frames at a time; keep it simple
    err = avcodec_open2(m.decoder.get(), codec, nullptr);
  }
  if (err < 0) {
    throw FormatError("cannot open the decoder of video file " + quoted(path) + ": " +
                      av_error_text(err) + log_suffix());
  }
  // The scan left the demuxer at the end; the first decode seeks.
  m.demuxer_drained = true;
}

VideoReader::~VideoReader() = default;
VideoReader::VideoReader(VideoReader&&) noexcept = default;
VideoReader& VideoReader::operator=(VideoReader&&) noexcept = default;

const std::filesystem::path& VideoReader::path() const {
  return impl_->path;
}
int VideoReader::width() const {
  return impl_->stream->codecpar->width;
}
int VideoReader::height() const {
  return impl_->stream->codecpar->height;
}
std::int64_t VideoReader::frame_count() const {
  return std::int64_t(impl_->entries.size());
}

std::int64_t VideoReader::duration_us() const {
  if (impl_->entries.empty()) return 0;
  return impl_->entries.back().pts_us +
         std::max<std::int64_t>(0, impl_->entries.back().duration_us);
}

const std::vector<std::int64_t>& VideoReader::pts_list_us() const {
  return impl_->pts_list_us;
}

std::int64_t VideoReader::index_at(std::int64_t pts_us) const {
  const auto& list = impl_->pts_list_us;
  if (list.empty()) throw FormatError("video file " + quoted(impl_->path) + " has no frames");
  const auto it = std::upper_bound(list.begin(), list.end(), pts_us);
  return it == list.begin() ? 0 : (it - list.begin()) - 1;
}

DecodedFrame VideoReader::decode_at(std::int64_t pts_us) {
  return frame_at(pts_us);
}

const DecodedFrame& VideoReader::frame_at(std::int64_t pts_us) {
  Impl& m = *impl_;
  const std::int64_t index = index_at(pts_us);
  if (m.have_cached && m.cached.index == index) return m.cached;

  // Decoding forward is cheaper than seeking unless a keyframe lies between.
  bool forward = m.last_output_index >= 0 && m.last_output_index < index;
  for (std::int64_t i = m.last_output_index + 1; forward && i <= index; ++i) {
    if (m.entries[std::size_t(i)].key) forward = false;
  }
  if (!forward) m.seek_to_keyframe_before(index);

  const std::int64_t target_pts_us = m.pts_list_us[std::size_t(index)];
  for (;;) {
    int err = avcodec_receive_frame(m.decoder.get(), m.frame.get());
    if (err == 0) {
      const std::int64_t ts = m.frame->best_effort_timestamp;
      const std::int64_t frame_pts_us =
          ts == AV_NOPTS_VALUE ? -1 : av_rescale_q(ts, m.stream->time_base, kMicrosecondBase);
      const std::int64_t got = m.exact_index(frame_pts_us);
      if (got >= 0) m.last_output_index = got;
      if (got >= index) {
        m.have_cached = false;  // until the conversion succeeded
        m.convert(m.frame.get(), got, m.cached);
        m.have_cached = true;
        av_frame_unref(m.frame.get());
        return m.cached;
      }
      av_frame_unref(m.frame.get());
      continue;
    }
    if (err == AVERROR(EAGAIN) && m.feed_one_packet()) continue;
    m.last_output_index = -1;  // decoder drained: the next call seeks
    m.demuxer_drained = true;
    throw FormatError(
        "frame at " + std::to_string(target_pts_us) + " us of video file " + quoted(m.path) +
        " does not decode" +
        (err == AVERROR(EAGAIN) || err == AVERROR_EOF ? std::string() : ": " + av_error_text(err)) +
        log_suffix());
  }
}

VideoProbe VideoReader::probe(const std::filesystem::path& path) {
  const OpenedInput input = open_input(path);
  const AVStream* stream = input.format->streams[input.stream_index];
  const std::vector<PacketEntry> entries = scan_packets(input);
  VideoProbe result;
  result.frame_count = std::int64_t(entries.size());
  result.last_pts_us = entries.empty() ? -1 : entries.back().pts_us;
  result.width = stream->codecpar->width;
  result.height = stream->codecpar->height;
  result.codec = avcodec_get_name(stream->codecpar->codec_id);
  result.finished_cleanly = ends_with_fragment_index(path);
  return result;
}

}  // namespace seedumi
