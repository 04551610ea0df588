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

size_t RawRecordingReader::take_buffer() {
  if (free_.empty()) {
    pool_.emplace_back();
    return pool_.size() - 1;
  }
  const size_t i = free_.back();
  free_.pop_back();
  return i;
}

void RawRecordingReader::flush_before(double t, bool all) {
  // Rows arrive in time order, so a row at t completes every frame before t.
  done_.clear();
  size_t kept = 0;
  for (const Open& o : open_) {
    if (all || pool_[o.frame].t_s < t)
      done_.push_back(o.frame);
    else
      open_[kept++] = o;
  }
  open_.resize(kept);
  std::sort(done_.begin(), done_.end(), [this](size_t a, size_t b) {
    const UnitFrame &x = pool_[a], &y = pool_[b];
    return x.t_s < y.t_s || (x.t_s == y.t_s && x.line < y.line);
  });
  for (size_t i : done_) {
    auto& r = pool_[i].readings;
    std::sort(r.begin(), r.end(), [](const SensorReading& a, const SensorReading& b) { return a.sensor < b.sensor; });
    ready_.push_back(i);
  }
}

bool RawRecordingReader::read_row() {
  if (!csv_.next()) return false;
  ++rows_;
  const double t = csv_.number(c_t_);
  if (t < last_t_)
    csv_.fail_field(c_t_, "time goes backwards (" + format_double(t) + " after " +
                              format_double(last_t_) + ")");
  const std::string_view unit = csv_.field(c_unit_);
  if (unit.empty()) csv_.fail_field(c_unit_, "empty unit id");
  const long sensor = csv_.integer(c_sensor_);
  if (t > last_t_) flush_before(t, false);
  last_t_ = t;
  // The unit's open frame (a handful are open at once), or a new one.
  const Open* open = nullptr;
  for (const Open& o : open_)
    if (pool_[o.frame].unit == unit) open = &o;
  if (!open) {
    long max_sensor = kMaxSensorsPerUnit;
    if (rig_) {
      const Unit* u = rig_->find_unit(std::string(unit));
      if (!u) csv_.fail_field(c_unit_, "unit '" + std::string(unit) + "' is not in the rig " + rig_->source);
      max_sensor = static_cast<long>(u->sensors_mm.size());
    }
    const size_t i = take_buffer();
    UnitFrame& f = pool_[i];
    f.t_s = t;
    f.unit.assign(unit);
    f.line = csv_.line();
    f.readings.clear();
    open_.push_back({i, max_sensor});
    open = &open_.back();
  }
  UnitFrame& frame = pool_[open->frame];
  if (sensor < 0 || sensor >= open->max_sensor)
    csv_.fail_field(c_sensor_, "sensor " + std::to_string(sensor) + " out of range [0, " +
                                   std::to_string(open->max_sensor) + ") for unit '" + frame.unit + "'");
  SensorReading r;
  r.sensor = static_cast<int>(sensor);
  r.b_uT = {csv_.number(c_bx_), csv_.number(c_by_), csv_.number(c_bz_)};
  r.temp_C = csv_.number(c_temp_);
  for (const auto& prev : frame.readings)
    if (prev.sensor == r.sensor)
      csv_.fail_field(c_sensor_, "sensor " + std::to_string(sensor) + " of unit '" + frame.unit +
                                     "' appears twice in the frame at t=" + format_double(t));
  frame.readings.push_back(r);
  return true;
}

bool RawRecordingReader::next(UnitFrame& frame) {
  while (ready_head_ == ready_.size() && !eof_) {
    ready_.clear();
    ready_head_ = 0;
    if (!read_row()) {
      eof_ = true;
      flush_before(0, true);
    }
  }
  if (ready_head_ == ready_.size()) return false;
  const size_t i = ready_[ready_head_++];
  std::swap(frame, pool_[i]);
  free_.push_back(i);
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
