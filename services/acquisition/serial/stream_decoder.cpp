#include "acquisition/serial/stream_decoder.h"

namespace magdot::acquisition::serial {

StreamDecoder::StreamDecoder(Sink sink, bool joined_mid_stream) : sink_(std::move(sink)), first_(joined_mid_stream) {
  buf_.reserve(protocol::kMaxWireFrame);
}

void StreamDecoder::discard(uint64_t& reason) {
  ++reason;
  ++c_.resyncs;
  c_.bytes_skipped += buf_.size();
  buf_.clear();
}

void StreamDecoder::end_of_frame() {
  if (first_) {  // the tail of a frame from before we listened
    first_ = false;
    c_.bytes_skipped += buf_.size();
    buf_.clear();
    return;
  }
  if (buf_.empty()) return;  // back-to-back delimiters: nothing lost
  uint8_t raw[protocol::kMaxRawFrame];
  const long n = protocol::cobs_decode(buf_.data(), buf_.size(), raw, sizeof raw);
  if (n < 0) return discard(c_.malformed);
  switch (protocol::unpack_frame(raw, static_cast<std::size_t>(n), frame_.header, frame_.samples)) {
    case protocol::Unpacked::kOk:
      break;
    case protocol::Unpacked::kBadCrc:
      return discard(c_.crc_errors);
    default:
      return discard(c_.malformed);
  }
  buf_.clear();
  ++c_.frames;
  sink_(frame_);
}

void StreamDecoder::feed(const uint8_t* data, std::size_t n) {
  c_.bytes += n;
  for (std::size_t i = 0; i < n; ++i) {
    const uint8_t b = data[i];
    if (b == protocol::kDelimiter) {
      if (skipping_) {
        skipping_ = false;
        continue;
      }
      end_of_frame();
      continue;
    }
    if (skipping_) {
      ++c_.bytes_skipped;
      continue;
    }
    if (buf_.size() + 1 >= protocol::kMaxWireFrame) {  // no frame is this long: a lost delimiter
      if (first_) {
        first_ = false;
        c_.bytes_skipped += buf_.size();
        buf_.clear();
      } else {
        discard(c_.overlong);
      }
      skipping_ = true;
      ++c_.bytes_skipped;
      continue;
    }
    buf_.push_back(b);
  }
}

}  // namespace magdot::acquisition::serial
