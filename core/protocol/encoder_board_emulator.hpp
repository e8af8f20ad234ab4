#pragma once
// A stand-in for the encoder board: the byte stream it would send, one frame
// per period, with knobs for what a bad cable or a busy USB hub does to it.
// Used by the tests (decoder and pty driver) and by tools/fake_encoder_board.
// Deterministic for a given seed; every emitted piece is recorded in a ledger
// so tests can say exactly which frames arrived intact.
#include <cstdint>
#include <random>
#include <vector>

#include "core/protocol/encoder_frame.hpp"

namespace seedumi {

struct EncoderBoardImpairments {
  double garbage_probability = 0.0;        // per frame: a burst of random bytes before it
  std::size_t garbage_max_bytes = 64;      // burst length 1..garbage_max_bytes
  double fake_header_probability = 0.0;    // per burst: plant a valid header (spurious sync) in it
  double byte_drop_probability = 0.0;      // per frame: one of its bytes is lost
  double bit_flip_probability = 0.0;       // per frame: 1 to 3 of its bits flip
  double frame_loss_probability = 0.0;     // per frame: the whole frame is lost (board overflow)
  double channel_error_probability = 0.0;  // per channel reading: sensor error flag set
  double parity_error_probability = 0.0;   // per channel reading: parity broken on the SPI hop
};

struct EncoderBoardConfig {
  std::uint32_t first_seq = 0;
  std::uint32_t first_time_us = 0;
  std::uint32_t period_us = 1000;  // 1 kHz
  EncoderBoardImpairments impairments;
  std::uint64_t seed = 1;
};

enum class EmittedKind : std::uint8_t {
  IntactFrame = 0,  // sent unchanged: the decoder must accept it
  DamagedFrame,     // a byte dropped and/or bits flipped: must never be accepted
  LostFrame,        // never sent (0 bytes): shows up only as a sequence gap
  Garbage,          // random bytes between frames
};

struct EmittedSegment {
  EmittedKind kind = EmittedKind::IntactFrame;
  std::size_t offset = 0;  // position in the emitter's whole output
  std::size_t size = 0;    // bytes actually emitted
  EncoderFrame frame;      // the frame meant to be sent (not meaningful for Garbage)
};

class EncoderBoardEmulator {
 public:
  explicit EncoderBoardEmulator(EncoderBoardConfig config);

  // The smooth, deterministic angles of channel `channel` at frame `seq`: each
  // joint sweeps a different slice of the circle, crossing count 0 sometimes.
  static std::uint16_t angle_counts_for(std::uint32_t seq, std::size_t channel);

  // Appends one frame period (maybe garbage, then the frame, impaired as the
  // knobs say) to `out` and records its segments in the ledger.
  void emit_next(std::vector<std::uint8_t>& out);
  // Appends one frame that is sent intact whatever the knobs say (used to end
  // a test stream on a frame the decoder will certainly take).
  void emit_intact(std::vector<std::uint8_t>& out);

  const std::vector<EmittedSegment>& ledger() const { return ledger_; }
  std::size_t bytes_emitted() const { return bytes_emitted_; }
  std::uint32_t next_seq() const { return seq_; }

 private:
  EncoderFrame next_frame();
  void emit_frame(std::vector<std::uint8_t>& out, bool allow_damage);
  void emit_garbage(std::vector<std::uint8_t>& out);
  void record(EmittedKind kind, std::size_t size, const EncoderFrame& frame);
  bool chance(double probability);

  EncoderBoardConfig config_;
  std::mt19937_64 rng_;
  std::uint32_t seq_;
  std::uint32_t time_us_;
  std::size_t bytes_emitted_ = 0;
  std::vector<EmittedSegment> ledger_;
};

}  // namespace seedumi
