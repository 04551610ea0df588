#pragma once
// Raw frames back from an MCAP file (`magdot echo --format mcap`,
// docs/formats.md): the messages of its magdot/raw channel, CDR of
// magdot_msgs/msg/UnitFrame, checked against the rig as a live frame is.
#include <memory>
#include <string>

#include "common/recording.h"
#include "common/rig.h"
#include "mcap/mcap.h"

namespace magdot::dds {

class McapFrameSource : public FrameSource {
 public:
  // Throws Error naming the file when it has no magdot/raw channel of
  // that schema and encoding.
  McapFrameSource(const std::string& path, const Rig& rig);
  // Throws Error naming the file and the message (channel sequence number)
  // of a frame that does not decode, fits no unit of the rig, or comes
  // before the one read last.
  bool next(UnitFrame& frame) override;
  double progress() const override;

 private:
  std::string path_;
  const Rig& rig_;
  mcap::McapReader reader_;
  double last_t_ = -1e300;
};

// A raw recording or an MCAP file, told apart by the MCAP magic bytes.
std::unique_ptr<FrameSource> open_frame_source(const std::string& path, const Rig& rig);

}  // namespace magdot::dds
