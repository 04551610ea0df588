#pragma once
// Units on serial lines (one tty or pty per unit, `--serial DEVICE`): their
// byte streams decoded (StreamDecoder), each frame checked against the rig
// (the unit's hardware id, its sensors, each sensor's status), its counts
// converted to µT and °C at the settings it carries, its stamp put on one
// time base (UnitClocks), and handed on as a unit frame. What the link
// loses is counted: frames never received (sequence gaps), frames refused,
// and the CRC errors and resynchronisations of each line.
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "acquisition/serial/serial_port.h"
#include "acquisition/serial/stream_decoder.h"
#include "acquisition/serial/unit_clocks.h"
#include "common/recording.h"
#include "common/rig.h"
#include "common/sensor_model.h"
#include "common/sequence_gaps.h"

namespace magdot::acquisition::serial {

inline constexpr long kUnitBaud = 1'000'000;  // the unit's UARTE (firmware/PROTOCOL.md)

// A decoded frame as a unit frame, or the reason it is refused ("unknown
// unit", "sensor count", "sensor fault", "settings"); `message` says which.
struct Converted {
  bool ok = false;
  UnitFrame frame;
  std::string reason, message;
};
// Counts to µT and °C (a saturated count reads as the sensor model's full
// scale, so calibration flags it clipped); `t_s` is the aligned time.
Converted convert_frame(const DecodedFrame& d, const Rig& rig, const SensorModel& model, double t_s,
                        const std::string& device);

struct LinkCounts {
  Count frames = 0, crc_errors = 0, malformed = 0, resyncs = 0, bytes_skipped = 0;
};

class SerialSource {
 public:
  using FrameSink = std::function<void(const UnitFrame&)>;
  using RefusalSink = std::function<void(const std::string& reason, const std::string& message)>;
  SerialSource(const Rig& rig, const std::vector<std::string>& devices, long baud = kUnitBaud);

  // Reads every line until all have closed or `stop()` is true, handing on
  // each good frame (`frame`) or refusal (`refused`) as it arrives; `tick`
  // runs about every 100 ms.
  void run(const FrameSink& frame, const RefusalSink& refused, const std::function<bool()>& stop,
           const std::function<void()>& tick = {});

  LinkCounts link() const;
  // Frames the units numbered that never arrived (whatever destroyed them).
  Count missing() const { return gaps_.missing(); }
  const UnitClocks& clocks() const { return clocks_; }

 private:
  struct Line {
    std::unique_ptr<SerialPort> port;
    std::unique_ptr<StreamDecoder> decoder;
    bool open = true;
  };
  void on_frame(const DecodedFrame& d, size_t line, const FrameSink& frame, const RefusalSink& refused);
  void handle(const DecodedFrame& d, size_t line, double host_s, const FrameSink& frame, const RefusalSink& refused);

  const Rig& rig_;
  SensorModel model_;
  std::vector<Line> lines_;
  UnitClocks clocks_;
  SequenceGaps gaps_;
  struct Numbering {
    uint32_t last = 0;
    Count epoch = 0, boots = 0;
    bool seen = false;
  };
  std::map<long, Numbering> numbering_;  // by hardware id: 32-bit numbers unwrapped
  // The time base is the first line's unit: the other lines' first frames
  // wait for it (at most kReferenceWait_s, then the first unit heard is it).
  static constexpr double kReferenceWait_s = 2.0;
  struct Waiting {
    DecodedFrame frame;
    size_t line;
    double host_s;
  };
  std::vector<Waiting> waiting_;
  bool reference_known_ = false;
  // At the start, frames are held until every unit's clock line is trusted
  // (at most kSettle_s), so the first second is mapped as well as the rest.
  static constexpr double kSettle_s = 5.0;
  struct Held {
    DecodedFrame frame;
    size_t line;
    std::string unit;
  };
  std::vector<Held> held_;
  bool settled_ = false;
  double first_held_s_ = -1;
  void release(const FrameSink& frame, const RefusalSink& refused);
  void deliver(const DecodedFrame& d, size_t line, const std::string& unit, const FrameSink& frame,
               const RefusalSink& refused);
  std::chrono::steady_clock::time_point start_;
};

}  // namespace magdot::acquisition::serial
