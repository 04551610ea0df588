#include "common/recording.h"

#include <algorithm>
#include <filesystem>

#include "common/error.h"

namespace magdot {

const std::vector<std::string> kRawColumns = {"t_s",   "unit",  "sensor", "bx_uT",
                                              "by_uT", "bz_uT", "temp_C"};

RawRecordingReader::RawRecordingReader(const std::string& path, const Rig* rig)
    : csv_(path), rig_(rig) {
  c_t_ = csv_.require("t_s");
  c_unit_ = csv_.require("unit");
  c_sensor_ = csv_.require("sensor");
  c_bx_ = csv_.require("bx_uT");
  c_by_ = csv_.require("by_uT");
  c_bz_ = csv_.require("bz_uT");
  c_temp_ = csv_.require("temp_C");
  std::error_code ec;
  const auto n = std::filesystem::file_size(path, ec);
  if (!ec && n > 0) size_ = static_cast<double>(n);
}

double RawRecordingReader::progress() const { return std::min(1.0, static_cast<double>(bytes_read()) / size_); }

void RawRecordingReader::flush_before(double t, bool all) {
  // Rows arrive in time order, so a row at t completes every frame before t.
  std::vector<UnitFrame> done;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (all || it->second.t_s < t) {
      done.push_back(std::move(it->second));
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
  std::stable_sort(done.begin(), done.end(), [](const UnitFrame& a, const UnitFrame& b) {
    return a.t_s < b.t_s || (a.t_s == b.t_s && a.line < b.line);
  });
  for (auto& f : done) {
    std::sort(f.readings.begin(), f.readings.end(),
              [](const SensorReading& a, const SensorReading& b) { return a.sensor < b.sensor; });
    ready_.push_back(std::move(f));
  }
}

bool RawRecordingReader::read_row() {
  if (!csv_.next()) return false;
  ++rows_;
  const double t = csv_.number(c_t_);
  if (t < last_t_)
    csv_.fail_field(c_t_, "time goes backwards (" + format_double(t) + " after " +
                              format_double(last_t_) + ")");
  std::string unit(csv_.field(c_unit_));
  if (unit.empty()) csv_.fail_field(c_unit_, "empty unit id");
  const long sensor = csv_.integer(c_sensor_);
  long max_sensor = kMaxSensorsPerUnit;
  if (rig_) {
    const Unit* u = rig_->find_unit(unit);
    if (!u) csv_.fail_field(c_unit_, "unit '" + unit + "' is not in the rig " + rig_->source);
    max_sensor = static_cast<long>(u->sensors_mm.size());
  }
  if (sensor < 0 || sensor >= max_sensor)
    csv_.fail_field(c_sensor_, "sensor " + std::to_string(sensor) + " out of range [0, " +
                                   std::to_string(max_sensor) + ") for unit '" + unit + "'");
  SensorReading r;
  r.sensor = static_cast<int>(sensor);
  r.b_uT = {csv_.number(c_bx_), csv_.number(c_by_), csv_.number(c_bz_)};
  r.temp_C = csv_.number(c_temp_);
  if (t > last_t_) flush_before(t, false);
  last_t_ = t;
  auto it = pending_.find(unit);
  if (it == pending_.end()) {
    it = pending_.emplace(unit, UnitFrame{}).first;
    it->second.t_s = t;
    it->second.unit = unit;
    it->second.line = csv_.line();
  }
  for (const auto& prev : it->second.readings)
    if (prev.sensor == r.sensor)
      csv_.fail_field(c_sensor_, "sensor " + std::to_string(sensor) + " of unit '" + unit +
                                     "' appears twice in the frame at t=" + format_double(t));
  it->second.readings.push_back(r);
  return true;
}

bool RawRecordingReader::next(UnitFrame& frame) {
  while (ready_.empty() && !eof_) {
    if (!read_row()) {
      eof_ = true;
      flush_before(0, true);
    }
  }
  if (ready_.empty()) return false;
  frame = std::move(ready_.front());
  ready_.pop_front();
  return true;
}

RawRecordingWriter::RawRecordingWriter(const std::string& path) : csv_(path, kRawColumns) {}

void RawRecordingWriter::write(const UnitFrame& frame) {
  for (const auto& r : frame.readings) {
    csv_.num(frame.t_s, 6).str(frame.unit).integer(r.sensor);
    csv_.num(r.b_uT.x(), 3).num(r.b_uT.y(), 3).num(r.b_uT.z(), 3).num(r.temp_C, 3);
    csv_.end_row();
  }
}

void for_each_frame(const std::string& path, const Rig* rig, const std::function<void(const UnitFrame&)>& take) {
  RawRecordingReader reader(path, rig);
  UnitFrame f;
  while (reader.next(f)) take(f);
}

}  // namespace magdot
