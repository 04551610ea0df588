#include "dds/mcap_frames.h"

#include <algorithm>
#include <cstring>

#include "common/error.h"
#include "dds/cdr.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "magdot_idl/magdotPubSubTypes.h"

namespace magdot::dds {
namespace {

constexpr const char* kUnitFrameSchema = "magdot_msgs/msg/UnitFrame";

bool raw_channel(const mcap::Schema& s, const mcap::Channel& c) {
  return c.topic == kRawTopic && s.name == kUnitFrameSchema && c.message_encoding == "cdr";
}

}  // namespace

McapFrameSource::McapFrameSource(const std::string& path, const Rig& rig) : path_(path), rig_(rig), reader_(path) {}

bool McapFrameSource::next(UnitFrame& frame) {
  bool got = false;
  reader_.read([&](const mcap::Schema& s, const mcap::Channel& c, const mcap::Message& m) {
    if (!raw_channel(s, c)) return true;  // another topic
    const std::string where = "message " + std::to_string(m.sequence) + " of " + kRawTopic;
    const auto msg = from_cdr<msg::UnitFramePubSubType>(m.data);
    if (!msg) fail(path_, 0, where, "not a " + std::string(kUnitFrameSchema) + " in CDR");
    frame = from_msg(*msg, rig_, path_ + ": " + where);
    if (frame.t_s < last_t_) fail(path_, 0, where, "a frame before the one read last: the raw channel is out of time order");
    last_t_ = frame.t_s;
    frame.line = m.sequence;
    got = true;
    return false;  // one frame at a time
  });
  if (!got && std::none_of(reader_.channels().begin(), reader_.channels().end(), [&](const auto& c) {
        auto s = reader_.schemas().find(c.second.schema_id);
        return s != reader_.schemas().end() && raw_channel(s->second, c.second);
      }))
    fail(path_, 0, kRawTopic, std::string("no channel of ") + kUnitFrameSchema + " in cdr on this topic in the file");
  return got;
}

double McapFrameSource::progress() const {
  return reader_.size() ? static_cast<double>(reader_.bytes_read()) / static_cast<double>(reader_.size()) : 1.0;
}

std::unique_ptr<FrameSource> open_frame_source(const std::string& path, const Rig& rig) {
  if (mcap::is_mcap(path)) return std::make_unique<McapFrameSource>(path, rig);
  return std::make_unique<RawRecordingReader>(path, &rig);
}

}  // namespace magdot::dds
