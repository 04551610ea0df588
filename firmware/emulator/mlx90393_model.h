#pragma once
// A register-level model of the MLX90393 on SPI, for the emulator and the
// driver's tests: command decoding (EX, RT, RR, WR, SM, RM), the registers,
// the conversion time (data in only once it has passed), the status bits,
// and injectable faults: a chip that stops answering, a reset by itself, a
// flipped register bit. Its field and temperature are set from outside
// (the project's simulator) in µT and °C and converted at the chip's own
// settings, as the silicon would.
#include <cstddef>
#include <cstdint>

#include "core/ports.h"
#include "magdot/protocol/mlx90393.h"

namespace magdot::firmware::emulator {

class Mlx90393Model {
 public:
  Mlx90393Model();
  // One SPI exchange with this chip selected, at `now_us`.
  void exchange(const uint8_t* tx, uint8_t* rx, std::size_t n, uint64_t now_us);

  void set_field(double bx_uT, double by_uT, double bz_uT, double temp_C);

  // Faults.
  void stop_answering(bool gone) { gone_ = gone; }
  void reset_by_itself();  // a brown-out: registers to the defaults, RS on the next answer
  void flip_register_bit(uint8_t address, int bit) { regs_[address & 63] ^= static_cast<uint16_t>(1u << (bit & 15)); }

  uint16_t reg(uint8_t address) const { return regs_[address & 63]; }
  protocol::mlx90393::Settings settings() const;
  // Commands taken, by kind (for the tests: every command was exercised).
  long commands(uint8_t command) const { return taken_[command >> 4]; }

 private:
  uint8_t status(uint8_t data_bits) ;
  void power_on();

  uint16_t regs_[protocol::mlx90393::kRegisters] = {};
  bool gone_ = false, reset_seen_ = false, measuring_ = false, data_ready_ = false;
  uint8_t zyxt_ = 0;
  uint64_t started_us_ = 0;
  double b_uT_[3] = {0, 0, 0}, temp_C_ = 25.0;
  long taken_[16] = {};
};

// The unit's board in the emulator: ten (or `sensors`) chips on one SPI bus,
// one chip-select each, and a clock the emulator sets.
class EmulatedBoard : public SpiBus, public Clock {
 public:
  explicit EmulatedBoard(int sensors);
  void transfer(int chip, const uint8_t* tx, uint8_t* rx, std::size_t n) override;
  uint64_t now_us() override { return now_us_; }
  void wait_until_us(uint64_t t_us) override {
    if (t_us > now_us_) now_us_ = t_us;
  }
  void set_time_us(uint64_t t_us) { now_us_ = t_us; }
  Mlx90393Model& chip(int i) { return chips_[i]; }
  int sensors() const { return sensors_; }

 private:
  static constexpr int kMaxChips = 32;
  Mlx90393Model chips_[kMaxChips];
  int sensors_;
  uint64_t now_us_ = 0;
};

}  // namespace magdot::firmware::emulator
