#pragma once
// Reading recorded fisheye videos back: review (random access by pts) and crash
// recovery (how much of a file whose writer was killed is usable).
//
// Reads the MP4 family only (what FragmentedMp4Writer writes); anything else is
// a FormatError. A file cut short by a crash reads up to its last complete
// sample: samples whose bytes extend past the end of the file are dropped.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace seedumi {

struct VideoProbe {
  std::int64_t frame_count = 0;   // complete samples in the file
  std::int64_t last_pts_us = -1;  // pts of the last complete sample, -1 when there is none
  int width = 0;
  int height = 0;
  std::string codec;  // decoder name, e.g. "h264"
  // The writer called finish(): the file ends with the fragment index (mfra).
  bool finished_cleanly = false;
};

struct DecodedFrame {
  std::int64_t pts_us = 0;
  std::int64_t index = 0;  // position in pts_list_us()
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> bgr;  // width*height*3, rows tightly packed
};

class VideoReader {
 public:
  // Demuxes the whole file once (packets only, no decoding) to index every
  // frame. FormatError naming the path: missing, unreadable, foreign or
  // corrupt file, or no decodable video stream.
  explicit VideoReader(const std::filesystem::path& path);
  static VideoReader open(const std::filesystem::path& path) { return VideoReader(path); }
  ~VideoReader();
  VideoReader(VideoReader&&) noexcept;
  VideoReader& operator=(VideoReader&&) noexcept;
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  const std::filesystem::path& path() const;
  int width() const;
  int height() const;
  std::int64_t frame_count() const;
  // End of the last frame: its pts plus its duration in the container (0 if empty).
  std::int64_t duration_us() const;
  // Presentation times in microseconds, increasing, one per frame.
  const std::vector<std::int64_t>& pts_list_us() const;
  // Index of the frame shown at pts_us: the last one with pts <= pts_us, or the
  // first frame for a time before it. FormatError if the file has no frames.
  std::int64_t index_at(std::int64_t pts_us) const;

  // The frame shown at pts_us (see index_at), converted to BGR24. Seeks to the
  // keyframe at or before it and decodes forward; reading forward frame by
  // frame decodes each frame once. FormatError if the data does not decode.
  DecodedFrame decode_at(std::int64_t pts_us);
  // The same frame without the copy: a reference to the reader's own buffer,
  // valid until the next decode_at / frame_at call or the reader's end. The
  // exporter reads every frame once; two 800x800 copies per frame cost it 6 %.
  const DecodedFrame& frame_at(std::int64_t pts_us);

  // What a killed writer left: needs only a readable header (ftyp + moov).
  // FormatError when even that is missing (e.g. killed before the header was
  // written: an empty file), or the file is missing or foreign.
  static VideoProbe probe(const std::filesystem::path& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi
