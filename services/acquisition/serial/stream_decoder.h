#pragma once
// A unit's byte stream (firmware/PROTOCOL.md) into frames: split at the
// 0x00 delimiters, COBS-decoded, CRC-checked. Corrupt bytes cost only the
// frame they fall in: the decoder resynchronises at the next delimiter and
// counts what it threw away.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "magdot/protocol/frame.h"

namespace magdot::acquisition::serial {

struct DecodedFrame {
  protocol::FrameHeader header;
  protocol::SensorSample samples[protocol::kMaxSensors];
};

struct DecoderCounts {
  uint64_t frames = 0;      // good frames handed on
  uint64_t crc_errors = 0;  // frames whose CRC failed
  uint64_t malformed = 0;   // not COBS, too short, wrong length or version
  uint64_t overlong = 0;    // runs longer than any frame without a delimiter
  uint64_t resyncs = 0;     // times the decoder dropped bytes to find its place again
  uint64_t bytes = 0, bytes_skipped = 0;
};

class StreamDecoder {
 public:
  using Sink = std::function<void(const DecodedFrame&)>;
  // `joined_mid_stream`: the bytes before the first delimiter are the tail
  // of a frame sent before the port was opened, skipped without counting as
  // an error.
  explicit StreamDecoder(Sink sink, bool joined_mid_stream = true);
  void feed(const uint8_t* data, std::size_t n);
  const DecoderCounts& counts() const { return c_; }

 private:
  void end_of_frame();
  void discard(uint64_t& reason);

  Sink sink_;
  DecoderCounts c_;
  std::vector<uint8_t> buf_;
  bool skipping_ = false;  // inside an overlong run: until the next delimiter
  bool first_ = true;
  DecodedFrame frame_;
};

}  // namespace magdot::acquisition::serial
