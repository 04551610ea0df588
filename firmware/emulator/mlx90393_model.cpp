#include "emulator/mlx90393_model.h"

#include <cmath>
#include <cstring>

namespace magdot::firmware::emulator {

namespace mlx = protocol::mlx90393;

Mlx90393Model::Mlx90393Model() { power_on(); }

void Mlx90393Model::power_on() {
  std::memset(regs_, 0, sizeof regs_);
  // The factory defaults of the customer area: GAIN_SEL 7, HALLCONF 0xC.
  regs_[mlx::kReg0] = 0x007C;
  measuring_ = data_ready_ = false;
  reset_seen_ = true;
}

void Mlx90393Model::reset_by_itself() { power_on(); }

mlx::Settings Mlx90393Model::settings() const {
  return mlx::settings_from_registers(regs_[mlx::kReg0], regs_[mlx::kReg1], regs_[mlx::kReg2]);
}

void Mlx90393Model::set_field(double bx_uT, double by_uT, double bz_uT, double temp_C) {
  b_uT_[0] = bx_uT, b_uT_[1] = by_uT, b_uT_[2] = bz_uT;
  temp_C_ = temp_C;
}

// The status of an answer: the mode, the reset bit once, the data bits.
uint8_t Mlx90393Model::status(uint8_t data_bits) {
  uint8_t s = static_cast<uint8_t>((measuring_ ? mlx::kStatusSM : 0) | (data_bits & mlx::kStatusD));
  if (reset_seen_) s |= mlx::kStatusRS;
  reset_seen_ = false;
  return s;
}

void Mlx90393Model::exchange(const uint8_t* tx, uint8_t* rx, std::size_t n, uint64_t now_us) {
  if (gone_) {
    std::memset(rx, mlx::kNoAnswer, n);
    return;
  }
  std::memset(rx, 0, n);
  if (n == 0) return;
  const uint8_t cmd = tx[0] & 0xF0;
  ++taken_[cmd >> 4];
  auto answer = [&](std::size_t at, uint8_t s) {
    if (at < n) rx[at] = s;
  };
  switch (cmd) {
    case mlx::kCmdEX:
      measuring_ = data_ready_ = false;
      answer(1, status(0));
      break;
    case mlx::kCmdRT:
      power_on();
      answer(1, status(0));
      break;
    case mlx::kCmdSM:
      if (measuring_) {
        answer(1, status(0) | mlx::kStatusError);
        break;
      }
      measuring_ = true;
      data_ready_ = false;
      zyxt_ = tx[0] & 0x0F;
      started_us_ = now_us;
      answer(1, status(0));
      break;
    case mlx::kCmdRM: {
      const mlx::Settings s = settings();
      const int axes = ((zyxt_ >> 1) & 1) + ((zyxt_ >> 2) & 1) + ((zyxt_ >> 3) & 1);
      const bool done = measuring_ && now_us >= started_us_ + mlx::conversion_us(s, axes, zyxt_ & 1);
      if (!done) {  // nothing measured, or not yet: rejected
        answer(1, status(0) | mlx::kStatusError);
        break;
      }
      // T, X, Y, Z in that order, each present if asked for.
      uint16_t words[4];
      int count = 0;
      if ((tx[0] & 1) && (zyxt_ & 1)) words[count++] = static_cast<uint16_t>(std::lround(
          std::fmin(65535.0, std::fmax(0.0, mlx::kTempReferenceCounts + (temp_C_ - mlx::kTempReference_C) * mlx::kTempCountsPerC))));
      for (int a = 0; a < 3; ++a)
        if ((tx[0] >> (a + 1)) & (zyxt_ >> (a + 1)) & 1) {
          const double lsb = mlx::lsb_uT(s, a);
          const double c = lsb > 0 ? std::round(b_uT_[a] / lsb) : 0.0;
          words[count++] = mlx::output_word(static_cast<int32_t>(std::fmax(-1e6, std::fmin(1e6, c))), s.res[a]);
        }
      measuring_ = false;  // single measurement: read once, back to idle
      answer(1, status(count > 0 ? mlx::data_length_bits(count) : 0));
      for (int w = 0; w < count; ++w) {
        answer(2 + 2 * w, static_cast<uint8_t>(words[w] >> 8));
        answer(3 + 2 * w, static_cast<uint8_t>(words[w]));
      }
      break;
    }
    case mlx::kCmdRR: {
      const uint8_t address = n > 1 ? static_cast<uint8_t>(tx[1] >> 2) : 0;
      answer(2, status(0));
      answer(3, static_cast<uint8_t>(regs_[address] >> 8));
      answer(4, static_cast<uint8_t>(regs_[address]));
      break;
    }
    case mlx::kCmdWR: {
      if (n < 5) {
        answer(n - 1, status(0) | mlx::kStatusError);
        break;
      }
      const uint8_t address = static_cast<uint8_t>(tx[3] >> 2);
      // Registers 0x00..0x1F are the customer's; the rest are Melexis'.
      if (address >= 0x20) {
        answer(4, status(0) | mlx::kStatusError);
        break;
      }
      regs_[address] = static_cast<uint16_t>((tx[1] << 8) | tx[2]);
      answer(4, status(0));
      break;
    }
    default:  // a command this model (and the driver) does not use
      answer(1, status(0) | mlx::kStatusError);
  }
}

EmulatedBoard::EmulatedBoard(int sensors) : sensors_(sensors < 0 ? 0 : sensors > kMaxChips ? kMaxChips : sensors) {}

void EmulatedBoard::transfer(int chip, const uint8_t* tx, uint8_t* rx, std::size_t n) {
  if (chip < 0 || chip >= sensors_) {  // no chip on that select: the pull-up answers
    std::memset(rx, mlx::kNoAnswer, n);
    return;
  }
  chips_[chip].exchange(tx, rx, n, now_us_);
}

}  // namespace magdot::firmware::emulator
