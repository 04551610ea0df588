#pragma once
// The MLX90393 over SPI: the EX, RT, RR, WR, SM and RM commands, each
// answer's status byte checked (error bit, reset seen, data length, no
// answer), and configure(): exit, reset, write registers 0–2, read them back.
#include <cstdint>

#include "core/ports.h"
#include "magdot/protocol/mlx90393.h"

namespace magdot::firmware {

enum class Answer : uint8_t {
  kOk,
  kNoAnswer,    // MISO stayed high: the chip is gone or unpowered
  kError,       // the chip set its error bit (command rejected, data not ready)
  kReset,       // the chip reset since it last answered: its registers are the defaults
  kBadLength,   // RM: the D bits do not announce T, X, Y and Z
  kMismatch,    // configure: a register read back differs from what was written
};

struct Measurement {
  uint8_t status = 0;
  uint16_t t = 0, x = 0, y = 0, z = 0;
};

class Mlx90393 {
 public:
  Mlx90393(SpiBus& bus, int chip) : bus_(bus), chip_(chip) {}

  Answer exit_mode();                                  // EX
  Answer reset();                                      // RT
  Answer read_register(uint8_t address, uint16_t& value);  // RR
  Answer write_register(uint8_t address, uint16_t value);  // WR
  Answer start_measurement();                          // SM, T+XYZ
  Answer read_measurement(Measurement& m);             // RM, T+XYZ
  // Exit, reset, write and verify registers 0..2.
  Answer configure(const protocol::mlx90393::Settings& s);
  // Reads registers 0..2 back: kMismatch when they no longer hold `s`.
  Answer verify(const protocol::mlx90393::Settings& s);
  uint8_t last_status() const { return status_; }

 private:
  Answer command(const uint8_t* tx, uint8_t* rx, int n, int status_at);

  SpiBus& bus_;
  int chip_;
  uint8_t status_ = 0;
};

}  // namespace magdot::firmware
