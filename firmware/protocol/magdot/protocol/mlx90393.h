#pragma once
// The MLX90393's data sheet facts that the firmware's driver, the
// emulator's register model and the host's converter all read: the command
// set, the registers, the sensitivity table, the temperature transfer and
// the conversion time. One definition, so a setting means the same on each
// side of the wire. (Melexis MLX90393 data sheet, rev. 008: Sec. 15–17.)
#include <cstdint>

namespace magdot::protocol::mlx90393 {

// Commands (first byte; the low nibble of SM/RM is zyxt: which of Z, Y, X, T).
inline constexpr uint8_t kCmdSM = 0x30;  // start single measurement
inline constexpr uint8_t kCmdRM = 0x40;  // read measurement
inline constexpr uint8_t kCmdRR = 0x50;  // read register
inline constexpr uint8_t kCmdWR = 0x60;  // write register
inline constexpr uint8_t kCmdEX = 0x80;  // exit mode
inline constexpr uint8_t kCmdRT = 0xF0;  // reset
inline constexpr uint8_t kTXYZ = 0x0F;   // zyxt: all four

// The status byte of every answer.
inline constexpr uint8_t kStatusBurst = 0x80;
inline constexpr uint8_t kStatusWoc = 0x40;
inline constexpr uint8_t kStatusSM = 0x20;
inline constexpr uint8_t kStatusError = 0x10;
inline constexpr uint8_t kStatusSED = 0x08;  // single error detected (corrected) in memory
inline constexpr uint8_t kStatusRS = 0x04;   // the chip reset (RT or power-on) since its last answer
inline constexpr uint8_t kStatusD = 0x03;    // 2·D + 2 bytes of data follow (RM)
// MISO is pulled up on the unit: a chip that does not answer reads 0xFF.
inline constexpr uint8_t kNoAnswer = 0xFF;
// The D bits of an RM answer carrying n 16-bit values.
constexpr uint8_t data_length_bits(int values) { return static_cast<uint8_t>(values - 1) & kStatusD; }

// Volatile registers 0..2 and their fields.
inline constexpr uint8_t kReg0 = 0x00;  // HALLCONF [3:0], GAIN_SEL [6:4], Z_SERIES [7], BIST [8]
inline constexpr uint8_t kReg1 = 0x01;  // BURST [9:0], TCMP_EN [10], EXT_TRIG [11], WOC_DIFF [12], COMM_MODE [14:13]
inline constexpr uint8_t kReg2 = 0x02;  // OSR [1:0], DIG_FILT [4:2], RES_X [6:5], RES_Y [8:7], RES_Z [10:9], OSR2 [12:11]
inline constexpr int kRegisters = 64;
inline constexpr uint16_t kCommModeSpi = 2u << 13;  // SPI only: the bus is shared with nothing else

// The measurement settings (what a frame's header carries).
struct Settings {
  uint8_t gain_sel = 7;     // 0..7
  uint8_t hallconf = 0xC;   // 0x0 or 0xC
  uint8_t res[3] = {0, 0, 0};  // RES_X, RES_Y, RES_Z: 0..3
  uint8_t osr = 0;          // 0..3
  uint8_t dig_filt = 0;     // 0..7
  uint8_t osr2 = 0;         // temperature oversampling, 0..3
  bool tcmp_en = false;     // on-chip drift compensation (off: the host calibrates drift, Sec. 3.4)
};

constexpr uint16_t reg0_value(const Settings& s) {
  return static_cast<uint16_t>((s.hallconf & 0xF) | ((s.gain_sel & 0x7) << 4));
}
constexpr uint16_t reg1_value(const Settings& s) {
  return static_cast<uint16_t>(kCommModeSpi | (s.tcmp_en ? 1u << 10 : 0u));
}
constexpr uint16_t reg2_value(const Settings& s) {
  return static_cast<uint16_t>((s.osr & 0x3) | ((s.dig_filt & 0x7) << 2) | ((s.res[0] & 0x3) << 5) |
                               ((s.res[1] & 0x3) << 7) | ((s.res[2] & 0x3) << 9) | ((s.osr2 & 0x3) << 11));
}
constexpr Settings settings_from_registers(uint16_t r0, uint16_t r1, uint16_t r2) {
  Settings s;
  s.hallconf = static_cast<uint8_t>(r0 & 0xF);
  s.gain_sel = static_cast<uint8_t>((r0 >> 4) & 0x7);
  s.tcmp_en = (r1 >> 10) & 1;
  s.osr = static_cast<uint8_t>(r2 & 0x3);
  s.dig_filt = static_cast<uint8_t>((r2 >> 2) & 0x7);
  s.res[0] = static_cast<uint8_t>((r2 >> 5) & 0x3);
  s.res[1] = static_cast<uint8_t>((r2 >> 7) & 0x3);
  s.res[2] = static_cast<uint8_t>((r2 >> 9) & 0x3);
  s.osr2 = static_cast<uint8_t>((r2 >> 11) & 0x3);
  return s;
}

// Sensitivity in nT per LSB at RES = 0, by GAIN_SEL: x and y, then z
// (data sheet Table 17, HALLCONF = 0xC and 0x0). Each RES step doubles it.
inline constexpr uint16_t kSensitivityXY_nT[2][8] = {
    {787, 629, 472, 393, 315, 262, 210, 157},   // HALLCONF 0x0
    {751, 601, 451, 376, 300, 250, 200, 150}};  // HALLCONF 0xC
inline constexpr uint16_t kSensitivityZ_nT[2][8] = {
    {1267, 1014, 760, 634, 507, 422, 338, 253},
    {1210, 968, 726, 605, 484, 403, 323, 242}};
constexpr bool hallconf_known(uint8_t h) { return h == 0x0 || h == 0xC; }
// µT per LSB of `axis` (0 x, 1 y, 2 z); 0 for a HALLCONF the table lacks.
constexpr double lsb_uT(const Settings& s, int axis) {
  if (!hallconf_known(s.hallconf)) return 0.0;
  const int h = s.hallconf == 0xC ? 1 : 0;
  const double nT = axis == 2 ? kSensitivityZ_nT[h][s.gain_sel & 7] : kSensitivityXY_nT[h][s.gain_sel & 7];
  return nT * 1e-3 * static_cast<double>(1u << (s.res[axis] & 3));
}
// The output word of an axis as a signed count: two's complement at RES 0
// and 1, unsigned with an offset at RES 2 (32768) and 3 (16384).
constexpr int32_t signed_count(uint16_t word, uint8_t res) {
  return res == 2 ? static_cast<int32_t>(word) - 32768
         : res == 3 ? static_cast<int32_t>(word) - 16384
                    : static_cast<int32_t>(static_cast<int16_t>(word));
}
constexpr uint16_t output_word(int32_t count, uint8_t res) {
  const int32_t lo = res == 2 ? -32768 : res == 3 ? -16384 : -32768;
  const int32_t hi = res == 2 ? 32767 : res == 3 ? 16383 : 32767;
  const int32_t c = count < lo ? lo : count > hi ? hi : count;
  return static_cast<uint16_t>(res == 2 ? c + 32768 : res == 3 ? c + 16384 : c);
}
// True when the count sits at the end of the output range: the field
// saturated the axis.
constexpr bool count_saturated(int32_t count, uint8_t res) {
  return res == 3 ? (count <= -16384 || count >= 16383) : (count <= -32768 || count >= 32767);
}

// Temperature: 45.2 LSB/°C about 46244 LSB at 25 °C (typical, Table 13).
inline constexpr double kTempReferenceCounts = 46244.0;
inline constexpr double kTempReference_C = 25.0;
inline constexpr double kTempCountsPerC = 45.2;
constexpr double temperature_C(uint16_t word) {
  return kTempReference_C + (static_cast<double>(word) - kTempReferenceCounts) / kTempCountsPerC;
}

// Conversion time of a single measurement, µs (data sheet Sec. 15.1.5):
// wake-up and activation, then each magnetic axis and the temperature.
inline constexpr uint32_t kStandby_us = 264;
inline constexpr uint32_t kActive_us = 432;
constexpr uint32_t axis_conversion_us(const Settings& s) {  // T_CONVM
  return 67 + 64u * (1u << s.osr) * (2u + (1u << s.dig_filt));
}
constexpr uint32_t temperature_conversion_us(const Settings& s) {  // T_CONVT
  return 67 + 192u * (1u << s.osr2);
}
constexpr uint32_t conversion_us(const Settings& s, int magnetic_axes = 3, bool temperature = true) {
  return kStandby_us + kActive_us + static_cast<uint32_t>(magnetic_axes) * axis_conversion_us(s) +
         (temperature ? temperature_conversion_us(s) : 0u);
}
// The data sheet forbids the shortest filters with HALLCONF 0xC.
constexpr bool filter_permitted(const Settings& s) {
  return !(s.hallconf == 0xC && ((s.osr == 0 && s.dig_filt < 2) || (s.osr == 1 && s.dig_filt == 0)));
}

}  // namespace magdot::protocol::mlx90393
