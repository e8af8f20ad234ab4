#pragma once
// A plain (non-fragmented) H.264 MP4 at a constant frame rate, for dataset
// export: frame k of the file has pts exactly k / fps. LeRobot fetches a frame
// at from_timestamp + frame_index / fps and accepts it only within 1e-4 s, so
// pts must be exact; core/video's FragmentedMp4Writer (live recording) keeps
// real host times in microseconds instead, and writes fragments.
//
// The stream's time base is 1/fps in the encoder; the MP4 muxer picks a track
// timescale that is a multiple of fps (e.g. 15360 = 30 * 512), so every pts
// stays an exact multiple of 1/fps in the file. No B-frames: pts == dts, no
// edit list, the first frame is at 0.
//
// Input is RGB24 (what LeRobot decodes to), converted to yuv420p BT.601
// limited range (what torchcodec / PyAV / ffmpeg convert back by default).
//
// Not thread-safe. Memory: one encoder and one frame.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

namespace seedumi::lerobot {

struct Mp4EncoderSettings {
  std::string codec = "libx264";
  std::string preset = "veryfast";  // export runs offline: smaller files than ultrafast
  int crf = 23;                     // x264's default quality
  // LeRobot encodes with g=2 so that a random frame decodes after at most one
  // other: data loaders fetch single frames, and decoding from far keyframes
  // is their bottleneck. Bigger values give smaller files.
  int gop_frames = 2;
  int threads = 1;
  // moov before mdat (a second pass at finish()), so players and HTTP readers
  // can start without reading the whole file.
  bool faststart = true;
};

enum class KeyFrame {
  Auto = 1,   // the encoder decides (every gop_frames frames)
  Force = 2,  // this frame starts a new GOP (an IDR frame): an episode's first frame
};

class ConstantRateMp4Writer {
 public:
  // Creates the file and writes the header. ConfigError: odd or non-positive
  // size, fps < 1, unknown codec, encoder refuses the settings. IoError: the
  // file cannot be created. Messages name the file.
  ConstantRateMp4Writer(std::filesystem::path path, int width_px, int height_px, int fps,
                        Mp4EncoderSettings settings = {});
  ~ConstantRateMp4Writer();  // without finish(): closes, the file stays unplayable
  ConstantRateMp4Writer(const ConstantRateMp4Writer&) = delete;
  ConstantRateMp4Writer& operator=(const ConstantRateMp4Writer&) = delete;

  // rgb: width*height*3 bytes, rows tightly packed. Returns the frame's index
  // in the file (its pts in units of 1/fps). ConfigError for a wrong size,
  // IoError when the write fails (the writer is failed afterwards).
  std::int64_t write_rgb(std::span<const std::uint8_t> rgb, KeyFrame key = KeyFrame::Auto);

  // Drains the encoder, writes the trailer (and moves moov to the front with
  // faststart), closes the file. Idempotent. IoError on failure.
  void finish();

  const std::filesystem::path& path() const;
  std::int64_t frames_written() const;
  // Bytes handed to the file so far (the size limit of LeRobot's video files
  // is checked against this between episodes).
  std::int64_t bytes_written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi::lerobot
