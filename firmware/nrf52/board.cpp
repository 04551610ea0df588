#include "nrf52/board.h"

#include "nrf52/registers.h"

namespace magdot::nrf52 {

void start_clocks() {
  Clock& c = CLOCK();
  c.EVENTS_HFCLKSTARTED = 0;
  c.TASKS_HFCLKSTART = 1;
  while (!c.EVENTS_HFCLKSTARTED) {
  }
  c.LFCLKSRC = 1;  // the 32.768 kHz crystal
  c.EVENTS_LFCLKSTARTED = 0;
  c.TASKS_LFCLKSTART = 1;
  while (!c.EVENTS_LFCLKSTARTED) {
  }
}

SpimBus::SpimBus() {
  Gpio& g = P0();
  for (uint8_t cs : kPinCs) {
    g.OUTSET = 1u << cs;  // deselected
    g.PIN_CNF[cs] = kPinOutput;
  }
  g.OUTSET = 1u << kPinSck;  // CPOL 1: the clock idles high
  g.PIN_CNF[kPinSck] = kPinOutput;
  g.PIN_CNF[kPinMosi] = kPinOutput;
  g.PIN_CNF[kPinMiso] = kPinInputConnect | kPinPullUp;  // an absent chip reads 0xFF
  Spim& s = SPIM0();
  s.PSEL_SCK = kPinSck;
  s.PSEL_MOSI = kPinMosi;
  s.PSEL_MISO = kPinMiso;
  s.FREQUENCY = kSpimFrequency8M;
  s.CONFIG = kSpimMode3;
  s.ORC = 0x00;
  s.ENABLE = kSpimEnable;
}

void SpimBus::transfer(int chip, const uint8_t* tx, uint8_t* rx, std::size_t n) {
  // EasyDMA reads RAM only: the command goes through a RAM copy.
  static uint8_t out[16];
  if (n > sizeof out || chip < 0 || chip >= firmware::kUnitSensors) {
    for (std::size_t i = 0; i < n; ++i) rx[i] = 0xFF;
    return;
  }
  for (std::size_t i = 0; i < n; ++i) out[i] = tx[i];
  Spim& s = SPIM0();
  Gpio& g = P0();
  g.OUTCLR = 1u << kPinCs[chip];
  s.TXD_PTR = reinterpret_cast<uint32_t>(out);
  s.TXD_MAXCNT = n;
  s.RXD_PTR = reinterpret_cast<uint32_t>(rx);
  s.RXD_MAXCNT = n;
  s.EVENTS_END = 0;
  s.TASKS_START = 1;
  while (!s.EVENTS_END) {
  }
  g.OUTSET = 1u << kPinCs[chip];
}

RtcClock::RtcClock() {
  Rtc& r = RTC1();
  r.PRESCALER = 0;  // 32768 ticks a second
  r.EVTEN = 1u << 1;  // OVRFLW recorded
  r.INTENSET = kRtcCompare0;
  at(kNvicIser0) = 1u << kRtc1Irq;
  r.TASKS_CLEAR = 1;
  r.TASKS_START = 1;
}

uint64_t RtcClock::ticks() {
  // Polled often enough (every frame; the counter wraps every 512 s) that
  // a wrap is always seen.
  const uint32_t now = RTC1().COUNTER & 0xFFFFFF;
  if (now < last_) ++overflows_;
  last_ = now;
  return (static_cast<uint64_t>(overflows_) << 24) | now;
}

uint64_t RtcClock::now_us() {
  // 10⁶ / 32768 = 15625 / 512.
  return (ticks() * 15625u) >> 9;
}

void RtcClock::wait_until_us(uint64_t t_us) {
  const uint64_t target = (t_us << 9) / 15625u + 1;  // the first tick at or after t_us
  Rtc& r = RTC1();
  for (;;) {
    const uint64_t now = ticks();
    if (now >= target) return;
    // The compare fires only two ticks or more ahead: closer, spin.
    if (target - now < 2) continue;
    r.EVENTS_COMPARE[0] = 0;
    r.CC[0] = static_cast<uint32_t>(target & 0xFFFFFF);
    __asm volatile("wfi");
  }
}

UartLink::UartLink() {
  Gpio& g = P0();
  g.OUTSET = 1u << kPinUartTx;
  g.PIN_CNF[kPinUartTx] = kPinOutput;
  Uarte& u = UARTE0();
  u.PSEL_TXD = kPinUartTx;
  u.PSEL_RXD = kPinDisconnected;
  u.PSEL_RTS = kPinDisconnected;
  u.PSEL_CTS = kPinDisconnected;
  u.BAUDRATE = kUarteBaud1M;
  u.CONFIG = 0;  // 8N1, no flow control
  u.ENABLE = kUarteEnable;
}

void UartLink::start(const uint8_t* p, std::size_t n) {
  // At most 255 bytes per DMA transfer on the nRF52832: a longer frame goes
  // out in pieces.
  const std::size_t now = n < kUarteMaxCount ? n : kUarteMaxCount;
  Uarte& u = UARTE0();
  u.EVENTS_ENDTX = 0;
  u.TXD_PTR = reinterpret_cast<uint32_t>(p);
  u.TXD_MAXCNT = now;
  u.TASKS_STARTTX = 1;
  pending_ = p + now;
  pending_n_ = n - now;
  busy_ = true;
}

void UartLink::finish() {
  Uarte& u = UARTE0();
  while (busy_) {
    while (!u.EVENTS_ENDTX) {
    }
    if (pending_n_ > 0) start(pending_, pending_n_);
    else busy_ = false;
  }
}

void UartLink::send(std::size_t n) {
  finish();
  start(buf_[next_], n);
  next_ ^= 1;
}

uint16_t hardware_id() {
  const uint32_t v = at(kUicrCustomer0);
  return (v & 0xFFFF) == 0xFFFF || (v & 0xFFFF) == 0 ? 1 : static_cast<uint16_t>(v & 0xFFFF);
}

}  // namespace magdot::nrf52

extern "C" void RTC1_IRQHandler() { magdot::nrf52::RTC1().EVENTS_COMPARE[0] = 0; }
