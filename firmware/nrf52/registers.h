#pragma once
// The nRF52832's registers this firmware touches, written for the project
// from the nRF52832 Product Specification v1.4 (the peripheral's base
// address and each register's offset). Each peripheral is a struct laid out
// at its base; reserved gaps are padding arrays.
#include <cstddef>
#include <cstdint>

namespace magdot::nrf52 {

using reg = volatile uint32_t;

// CLOCK, 0x40000000: the 64 MHz crystal for SPIM and UARTE timing, the
// 32.768 kHz crystal for the RTC.
struct Clock {
  reg TASKS_HFCLKSTART;  // 0x000
  reg TASKS_HFCLKSTOP;   // 0x004
  reg TASKS_LFCLKSTART;  // 0x008
  reg pad0[(0x100 - 0x00C) / 4];
  reg EVENTS_HFCLKSTARTED;  // 0x100
  reg EVENTS_LFCLKSTARTED;  // 0x104
  reg pad1[(0x518 - 0x108) / 4];
  reg LFCLKSRC;  // 0x518: 0 RC, 1 crystal, 2 synthesised
};
static_assert(offsetof(Clock, LFCLKSRC) == 0x518, "CLOCK layout");

// GPIO P0, 0x50000000.
struct Gpio {
  reg pad0[0x504 / 4];
  reg OUT;     // 0x504
  reg OUTSET;  // 0x508
  reg OUTCLR;  // 0x50C
  reg IN;      // 0x510
  reg DIR;     // 0x514
  reg DIRSET;  // 0x518
  reg DIRCLR;  // 0x51C
  reg pad1[(0x700 - 0x520) / 4];
  reg PIN_CNF[32];  // 0x700
};
static_assert(offsetof(Gpio, PIN_CNF) == 0x700, "GPIO layout");
inline constexpr uint32_t kPinOutput = 1u << 0;       // DIR output
inline constexpr uint32_t kPinInputConnect = 0u << 1; // input buffer connected
inline constexpr uint32_t kPinPullUp = 3u << 2;       // PULL pull-up

// SPIM0, 0x40003000 (EasyDMA SPI master).
struct Spim {
  reg pad0[0x010 / 4];
  reg TASKS_START;  // 0x010
  reg TASKS_STOP;   // 0x014
  reg pad1[(0x104 - 0x018) / 4];
  reg EVENTS_STOPPED;  // 0x104
  reg pad2[(0x110 - 0x108) / 4];
  reg EVENTS_ENDRX;  // 0x110
  reg pad3;
  reg EVENTS_END;  // 0x118
  reg pad4;
  reg EVENTS_ENDTX;  // 0x120
  reg pad5[(0x500 - 0x124) / 4];
  reg ENABLE;  // 0x500: 7 enables SPIM
  reg pad6;
  reg PSEL_SCK;   // 0x508
  reg PSEL_MOSI;  // 0x50C
  reg PSEL_MISO;  // 0x510
  reg pad7[(0x524 - 0x514) / 4];
  reg FREQUENCY;  // 0x524
  reg pad8[(0x534 - 0x528) / 4];
  reg RXD_PTR;     // 0x534
  reg RXD_MAXCNT;  // 0x538
  reg RXD_AMOUNT;  // 0x53C
  reg pad9;
  reg TXD_PTR;     // 0x544
  reg TXD_MAXCNT;  // 0x548
  reg TXD_AMOUNT;  // 0x54C
  reg pad10;
  reg CONFIG;  // 0x554: bit 0 LSB first, bit 1 CPHA, bit 2 CPOL
  reg pad11[(0x5C0 - 0x558) / 4];
  reg ORC;  // 0x5C0: the byte clocked out past TXD.MAXCNT
};
static_assert(offsetof(Spim, CONFIG) == 0x554 && offsetof(Spim, ORC) == 0x5C0, "SPIM layout");
inline constexpr uint32_t kSpimEnable = 7;
inline constexpr uint32_t kSpimFrequency8M = 0x80000000u;
inline constexpr uint32_t kSpimMode3 = (1u << 1) | (1u << 2);  // CPHA trailing, CPOL active low

// UARTE0, 0x40002000 (EasyDMA UART).
struct Uarte {
  reg TASKS_STARTRX;  // 0x000
  reg TASKS_STOPRX;   // 0x004
  reg TASKS_STARTTX;  // 0x008
  reg TASKS_STOPTX;   // 0x00C
  reg pad0[(0x120 - 0x010) / 4];
  reg EVENTS_ENDTX;  // 0x120
  reg pad1[(0x158 - 0x124) / 4];
  reg EVENTS_TXSTOPPED;  // 0x158
  reg pad2[(0x500 - 0x15C) / 4];
  reg ENABLE;  // 0x500: 8 enables UARTE
  reg pad3;
  reg PSEL_RTS;  // 0x508
  reg PSEL_TXD;  // 0x50C
  reg PSEL_CTS;  // 0x510
  reg PSEL_RXD;  // 0x514
  reg pad4[(0x524 - 0x518) / 4];
  reg BAUDRATE;  // 0x524
  reg pad5[(0x544 - 0x528) / 4];
  reg TXD_PTR;     // 0x544
  reg TXD_MAXCNT;  // 0x548: 8 bits on the nRF52832
  reg TXD_AMOUNT;  // 0x54C
  reg pad6[(0x56C - 0x550) / 4];
  reg CONFIG;  // 0x56C
};
static_assert(offsetof(Uarte, BAUDRATE) == 0x524 && offsetof(Uarte, CONFIG) == 0x56C, "UARTE layout");
inline constexpr uint32_t kUarteEnable = 8;
inline constexpr uint32_t kUarteBaud1M = 0x10000000u;
inline constexpr uint32_t kUarteMaxCount = 255;
inline constexpr uint32_t kPinDisconnected = 0xFFFFFFFFu;

// RTC1, 0x40011000: a 24-bit counter at 32.768 kHz / (PRESCALER + 1).
struct Rtc {
  reg TASKS_START;  // 0x000
  reg TASKS_STOP;   // 0x004
  reg TASKS_CLEAR;  // 0x008
  reg pad0[(0x100 - 0x00C) / 4];
  reg EVENTS_TICK;    // 0x100
  reg EVENTS_OVRFLW;  // 0x104
  reg pad1[(0x140 - 0x108) / 4];
  reg EVENTS_COMPARE[4];  // 0x140
  reg pad2[(0x304 - 0x150) / 4];
  reg INTENSET;  // 0x304
  reg INTENCLR;  // 0x308
  reg pad3[(0x340 - 0x30C) / 4];
  reg EVTEN;  // 0x340
  reg pad4[(0x504 - 0x344) / 4];
  reg COUNTER;    // 0x504
  reg PRESCALER;  // 0x508
  reg pad5[(0x540 - 0x50C) / 4];
  reg CC[4];  // 0x540
};
static_assert(offsetof(Rtc, COUNTER) == 0x504 && offsetof(Rtc, CC) == 0x540, "RTC layout");
inline constexpr uint32_t kRtcCompare0 = 1u << 16;  // INTENSET bit
inline constexpr int kRtc1Irq = 17;

// UICR: CUSTOMER[0] holds the unit's hardware id, written when it is flashed.
inline constexpr uintptr_t kUicrCustomer0 = 0x10001080;

// Cortex-M4 system control.
inline constexpr uintptr_t kNvicIser0 = 0xE000E100;
inline constexpr uintptr_t kScbCpacr = 0xE000ED88;

inline Clock& CLOCK() { return *reinterpret_cast<Clock*>(0x40000000); }
inline Uarte& UARTE0() { return *reinterpret_cast<Uarte*>(0x40002000); }
inline Spim& SPIM0() { return *reinterpret_cast<Spim*>(0x40003000); }
inline Rtc& RTC1() { return *reinterpret_cast<Rtc*>(0x40011000); }
inline Gpio& P0() { return *reinterpret_cast<Gpio*>(0x50000000); }
inline reg& at(uintptr_t address) { return *reinterpret_cast<reg*>(address); }

}  // namespace magdot::nrf52
