#include "acquisition/serial/serial_source.h"

#include <poll.h>

#include <cmath>

namespace magdot::acquisition::serial {

namespace mlx = protocol::mlx90393;

Converted convert_frame(const DecodedFrame& d, const Rig& rig, const SensorModel& model, double t_s,
                        const std::string& device) {
  Converted c;
  const protocol::FrameHeader& h = d.header;
  const std::string frame_name = device + ": frame " + std::to_string(h.seq) + " of unit " + std::to_string(h.unit_id);
  const Unit* unit = rig.find_hardware_id(h.unit_id);
  if (!unit) {
    c.reason = "unknown unit";
    c.message = frame_name + ": no unit of the rig has hardware_id " + std::to_string(h.unit_id);
    return c;
  }
  if (h.sensor_count != unit->sensors_mm.size()) {
    c.reason = "sensor count";
    c.message = frame_name + ": " + std::to_string(h.sensor_count) + " sensors, the rig's " + unit->id + " has " +
                std::to_string(unit->sensors_mm.size());
    return c;
  }
  if (!mlx::hallconf_known(h.settings.hallconf) || h.settings.tcmp_en) {
    c.reason = "settings";
    c.message = frame_name + ": HALLCONF " + std::to_string(h.settings.hallconf) +
                (h.settings.tcmp_en ? " with on-chip drift compensation" : "") + ": no sensitivity to convert with";
    return c;
  }
  c.frame.t_s = t_s;
  c.frame.unit = unit->id;
  for (int i = 0; i < h.sensor_count; ++i) {
    const protocol::SensorSample& s = d.samples[i];
    if (!protocol::sample_valid(s)) {
      char status[8];
      std::snprintf(status, sizeof status, "0x%02X", s.status);
      c.reason = "sensor fault";
      c.message = frame_name + ": sensor " + std::to_string(i) + " status " + status;
      return c;
    }
    SensorReading r;
    r.sensor = i;
    const uint16_t words[3] = {s.x, s.y, s.z};
    for (int a = 0; a < 3; ++a) {
      const uint8_t res = h.settings.res[a];
      const int32_t count = mlx::signed_count(words[a], res);
      r.b_uT[a] = mlx::count_saturated(count, res) ? std::copysign(model.full_scale_uT(a), count)
                                                   : count * mlx::lsb_uT(h.settings, a);
    }
    r.temp_C = mlx::temperature_C(s.t);
    c.frame.readings.push_back(r);
  }
  c.ok = true;
  return c;
}

SerialSource::SerialSource(const Rig& rig, const std::vector<std::string>& devices, long baud)
    : rig_(rig), start_(std::chrono::steady_clock::now()) {
  for (const auto& dev : devices) {
    Line l;
    l.port = std::make_unique<SerialPort>(dev, baud);
    lines_.push_back(std::move(l));
  }
}

void SerialSource::on_frame(const DecodedFrame& d, size_t line, const FrameSink& frame, const RefusalSink& refused) {
  const double host_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (!reference_known_) {
    const Unit* unit = rig_.find_hardware_id(d.header.unit_id);
    const bool waited_enough = !waiting_.empty() && host_s - waiting_.front().host_s > kReferenceWait_s;
    if (unit && (line == 0 || waited_enough)) {
      clocks_.set_reference(line == 0 ? unit->id : rig_.find_hardware_id(waiting_.front().frame.header.unit_id)->id);
      reference_known_ = true;
      std::vector<Waiting> w;
      w.swap(waiting_);
      if (line != 0) {  // the first heard is the reference: it goes first
        for (const auto& x : w) handle(x.frame, x.line, x.host_s, frame, refused);
        return handle(d, line, host_s, frame, refused);
      }
      handle(d, line, host_s, frame, refused);
      for (const auto& x : w) handle(x.frame, x.line, x.host_s, frame, refused);
      return;
    }
    if (unit) return waiting_.push_back(Waiting{d, line, host_s});
  }
  handle(d, line, host_s, frame, refused);
}

void SerialSource::handle(const DecodedFrame& d, size_t line, double host_s, const FrameSink& frame,
                          const RefusalSink& refused) {
  const auto now = std::chrono::steady_clock::now();
  const std::string& device = lines_[line].port->device();
  const protocol::FrameHeader& h = d.header;
  // The unit's 32-bit numbers on one 64-bit line per power-on (a session).
  Numbering& num = numbering_[h.unit_id];
  if ((h.flags & protocol::kFlagBoot) && h.seq == 0 && num.seen) ++num.boots, num.epoch = 0;
  else if (num.seen && h.seq < num.last && num.last - h.seq > 0x80000000u) ++num.epoch;
  num.last = h.seq, num.seen = true;
  const Count seq = (num.epoch << 32) | h.seq;
  const Unit* unit = rig_.find_hardware_id(h.unit_id);
  const std::string stream = unit ? unit->id : "hardware " + std::to_string(h.unit_id);
  if (unit && !gaps_.feed(stream, num.boots, seq, now)) {
    refused("seq", device + ": unit " + stream + ": frame number " + std::to_string(h.seq) +
                       " jumps further than the unit could have sent");
    return;
  }
  if (!unit) {  // refused as it is, without a clock to put it on
    const Converted c = convert_frame(d, rig_, model_, 0.0, device);
    return refused(c.reason, c.message);
  }
  clocks_.observe(unit->id, h.t_us, host_s);
  if (!settled_) {
    if (first_held_s_ < 0) first_held_s_ = host_s;
    held_.push_back(Held{d, line, unit->id});
    bool all = true;
    for (const auto& x : held_) all = all && clocks_.settled(x.unit);
    if (all || host_s - first_held_s_ > kSettle_s) release(frame, refused);
    return;
  }
  deliver(d, line, unit->id, frame, refused);
}

void SerialSource::release(const FrameSink& frame, const RefusalSink& refused) {
  settled_ = true;
  std::vector<Held> held;
  held.swap(held_);
  for (const auto& x : held) deliver(x.frame, x.line, x.unit, frame, refused);
}

void SerialSource::deliver(const DecodedFrame& d, size_t line, const std::string& unit, const FrameSink& frame,
                           const RefusalSink& refused) {
  const double t_s = clocks_.to_base(unit, d.header.t_us);
  const Converted c = convert_frame(d, rig_, model_, t_s, lines_[line].port->device());
  if (c.ok) frame(c.frame);
  else refused(c.reason, c.message);
}

void SerialSource::run(const FrameSink& frame, const RefusalSink& refused, const std::function<bool()>& stop,
                       const std::function<void()>& tick) {
  for (size_t i = 0; i < lines_.size(); ++i)
    lines_[i].decoder = std::make_unique<StreamDecoder>(
        [this, i, &frame, &refused](const DecodedFrame& d) { on_frame(d, i, frame, refused); });
  std::vector<pollfd> fds(lines_.size());
  uint8_t buf[4096];
  auto next_tick = std::chrono::steady_clock::now();
  for (;;) {
    size_t open = 0;
    for (size_t i = 0; i < lines_.size(); ++i) {
      fds[i] = pollfd{lines_[i].open ? lines_[i].port->fd() : -1, POLLIN, 0};
      open += lines_[i].open;
    }
    if (open == 0 || (stop && stop())) {
      release(frame, refused);  // a session shorter than the settling
      break;
    }
    ::poll(fds.data(), fds.size(), 100);
    for (size_t i = 0; i < lines_.size(); ++i) {
      if (!lines_[i].open || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      for (;;) {
        const long n = lines_[i].port->read_some(buf, sizeof buf);
        // Gone, or hung up with nothing more to read: the line has ended.
        if (n < 0 || (n == 0 && (fds[i].revents & (POLLHUP | POLLERR)))) {
          lines_[i].open = false;
          break;
        }
        if (n == 0) break;
        lines_[i].decoder->feed(buf, static_cast<size_t>(n));
      }
    }
    if (tick && std::chrono::steady_clock::now() >= next_tick) {
      tick();
      next_tick = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
    }
  }
}

LinkCounts SerialSource::link() const {
  LinkCounts c;
  for (const auto& l : lines_) {
    if (!l.decoder) continue;
    const DecoderCounts& d = l.decoder->counts();
    c.frames += d.frames;
    c.crc_errors += d.crc_errors;
    c.malformed += d.malformed + d.overlong;
    c.resyncs += d.resyncs;
    c.bytes_skipped += d.bytes_skipped;
  }
  return c;
}

}  // namespace magdot::acquisition::serial
