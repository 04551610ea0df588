#include "core/mlx90393_driver.h"

namespace magdot::firmware {

namespace mlx = protocol::mlx90393;

// Every answer's status byte, in the order it is checked.
Answer Mlx90393::command(const uint8_t* tx, uint8_t* rx, int n, int status_at) {
  bus_.transfer(chip_, tx, rx, static_cast<std::size_t>(n));
  status_ = rx[status_at];
  if (status_ == mlx::kNoAnswer) return Answer::kNoAnswer;
  if (status_ & mlx::kStatusRS) return Answer::kReset;
  if (status_ & mlx::kStatusError) return Answer::kError;
  return Answer::kOk;
}

Answer Mlx90393::exit_mode() {
  const uint8_t tx[2] = {mlx::kCmdEX, 0};
  uint8_t rx[2] = {};
  return command(tx, rx, 2, 1);
}

Answer Mlx90393::reset() {
  const uint8_t tx[2] = {mlx::kCmdRT, 0};
  uint8_t rx[2] = {};
  // Its own answer is the first after the reset: it carries RS.
  const Answer a = command(tx, rx, 2, 1);
  return a == Answer::kReset ? Answer::kOk : a;
}

Answer Mlx90393::read_register(uint8_t address, uint16_t& value) {
  const uint8_t tx[5] = {mlx::kCmdRR, static_cast<uint8_t>(address << 2), 0, 0, 0};
  uint8_t rx[5] = {};
  const Answer a = command(tx, rx, 5, 2);
  value = static_cast<uint16_t>((rx[3] << 8) | rx[4]);
  return a;
}

Answer Mlx90393::write_register(uint8_t address, uint16_t value) {
  const uint8_t tx[5] = {mlx::kCmdWR, static_cast<uint8_t>(value >> 8), static_cast<uint8_t>(value),
                         static_cast<uint8_t>(address << 2), 0};
  uint8_t rx[5] = {};
  return command(tx, rx, 5, 4);
}

Answer Mlx90393::start_measurement() {
  const uint8_t tx[2] = {static_cast<uint8_t>(mlx::kCmdSM | mlx::kTXYZ), 0};
  uint8_t rx[2] = {};
  const Answer a = command(tx, rx, 2, 1);
  if (a == Answer::kOk && !(status_ & mlx::kStatusSM)) return Answer::kError;  // not in single-measurement mode
  return a;
}

Answer Mlx90393::read_measurement(Measurement& m) {
  const uint8_t tx[10] = {static_cast<uint8_t>(mlx::kCmdRM | mlx::kTXYZ)};
  uint8_t rx[10] = {};
  const Answer a = command(tx, rx, 10, 1);
  m.status = status_;
  // The words come T, X, Y, Z, most significant byte first.
  m.t = static_cast<uint16_t>((rx[2] << 8) | rx[3]);
  m.x = static_cast<uint16_t>((rx[4] << 8) | rx[5]);
  m.y = static_cast<uint16_t>((rx[6] << 8) | rx[7]);
  m.z = static_cast<uint16_t>((rx[8] << 8) | rx[9]);
  if (a == Answer::kOk && (status_ & mlx::kStatusD) != mlx::data_length_bits(4)) return Answer::kBadLength;
  return a;
}

Answer Mlx90393::configure(const mlx::Settings& s) {
  // EX first, so that a chip left in a measurement mode takes the reset;
  // its answer may carry an error or an earlier reset: the reset follows.
  Answer a = exit_mode();
  if (a == Answer::kNoAnswer) return a;
  if ((a = reset()) != Answer::kOk) return a;
  const uint16_t values[3] = {mlx::reg0_value(s), mlx::reg1_value(s), mlx::reg2_value(s)};
  for (uint8_t r = 0; r < 3; ++r) {
    if ((a = write_register(r, values[r])) != Answer::kOk) return a;
  }
  return verify(s);
}

Answer Mlx90393::verify(const mlx::Settings& s) {
  const uint16_t values[3] = {mlx::reg0_value(s), mlx::reg1_value(s), mlx::reg2_value(s)};
  for (uint8_t r = 0; r < 3; ++r) {
    uint16_t v = 0;
    const Answer a = read_register(r, v);
    if (a != Answer::kOk) return a;
    if (v != values[r]) return Answer::kMismatch;
  }
  return Answer::kOk;
}

}  // namespace magdot::firmware
