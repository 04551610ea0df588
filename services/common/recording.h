#pragma once
// Raw recordings of SPEC §4 (`t_s,unit,sensor,bx_uT,by_uT,bz_uT,temp_C`, one
// row per sensor per frame), read and written as a stream of unit frames, so
// that memory stays flat however long the file is.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/csv.h"
#include "common/rig.h"

namespace magdot {

struct SensorReading {
  int sensor = 0;
  Eigen::Vector3d b_uT = Eigen::Vector3d::Zero();
  double temp_C = 0.0;
  // Set by the calibration stage from the raw reading, before correcting it:
  // the noise σ of each axis (SPEC §1, from |B_raw|) and the axes at range
  // (bit a for axis a). The tracker weighs the corrected field by them.
  double sigma_uT = 0.0;
  uint8_t clipped_axes = 0;
};

// One unit's frame: the rows of one unit that share t_s.
struct UnitFrame {
  double t_s = 0.0;
  std::string unit;
  std::vector<SensorReading> readings;  // in sensor order
  long line = 0;                        // line of its first row, for messages
};

extern const std::vector<std::string> kRawColumns;

// Unit frames in time order, from a file: a raw recording (CSV, below) or
// the magdot/raw channel of an MCAP file (dds/mcap_frames.h).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame; false at the end. Throws Error naming the file and
  // where in it on bad input.
  virtual bool next(UnitFrame& frame) = 0;
  // How much of the file is read, 0 to 1 (for progress lines).
  virtual double progress() const = 0;
};

class RawRecordingReader : public FrameSource {
 public:
  // With a rig, units and sensor indices are checked against it; without, a
  // sensor index must lie in [0, kMaxSensorsPerUnit).
  explicit RawRecordingReader(const std::string& path, const Rig* rig = nullptr);

  // The next complete unit frame in time order; false at the end. A bad row
  // throws Error("file:line: column: reason").
  bool next(UnitFrame& frame) override;
  double progress() const override;

  const std::string& path() const { return csv_.path(); }
  long rows() const { return rows_; }
  long bytes_read() const { return csv_.bytes_read(); }

 private:
  bool read_row();
  void flush_before(double t, bool all);
  // A frame buffer from the pool: kept, never freed, so that in the steady
  // state reading allocates nothing (next() swaps buffers with the caller's).
  size_t take_buffer();

  CsvReader csv_;
  const Rig* rig_;
  size_t c_t_, c_unit_, c_sensor_, c_bx_, c_by_, c_bz_, c_temp_;
  std::vector<UnitFrame> pool_;
  struct Open {
    size_t frame;     // into pool_
    long max_sensor;  // its unit's sensor count
  };
  std::vector<Open> open_;
  std::vector<size_t> free_, ready_, done_;  // into pool_
  size_t ready_head_ = 0;
  double last_t_ = -1e300;
  long rows_ = 0;
  bool eof_ = false;
  double size_ = 1;  // bytes, for progress()
};

// Every frame of a raw recording, in time order, to `take` (what the
// calibration fitters of a file are fed with).
void for_each_frame(const std::string& path, const Rig* rig, const std::function<void(const UnitFrame&)>& take);

class RawRecordingWriter {
 public:
  explicit RawRecordingWriter(const std::string& path);
  void write(const UnitFrame& frame);
  void close() { csv_.close(); }

 private:
  CsvWriter csv_;
};

}  // namespace magdot
