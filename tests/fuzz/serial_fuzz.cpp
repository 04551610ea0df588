// Fuzz target: a unit's serial byte stream (firmware/PROTOCOL.md) through
// the host's decoder and converter, as acquisition's --serial reads it:
// any corruption, truncation or garbage. Then one good frame must come
// through: the decoder resynchronises on the next good frame whatever came
// before.
#include <cstdlib>

#include "acquisition/serial/serial_source.h"
#include "acquisition/serial/stream_decoder.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace magdot;
  using namespace magdot::acquisition::serial;
  const SensorModel model;
  bool good_seen = false;
  StreamDecoder decoder([&](const DecodedFrame& d) {
    if (d.header.sensor_count > protocol::kMaxSensors) std::abort();
    const Converted c = convert_frame(d, fuzz::elbow_rig(), model, 0.0, "fuzz");
    if (c.ok && c.frame.readings.size() != d.header.sensor_count) std::abort();
    if (d.header.seq == 0xC0FFEE && d.header.unit_id == 2) good_seen = true;
  });
  decoder.feed(data, size);
  protocol::FrameHeader h;
  h.unit_id = 2;
  h.seq = 0xC0FFEE;
  h.sensor_count = 10;
  protocol::SensorSample s[protocol::kMaxSensors];
  for (auto& x : s) x.status = 0x03;
  uint8_t wire[protocol::kMaxWireFrame + 1] = {protocol::kDelimiter};
  const size_t n = protocol::encode_frame(h, s, wire + 1, sizeof wire - 1);
  good_seen = false;
  decoder.feed(wire, n + 1);
  if (!good_seen) std::abort();
  const DecoderCounts& k = decoder.counts();
  if (k.bytes != size + n + 1) std::abort();
  return 0;
}
