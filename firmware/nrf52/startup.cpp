// Reset and the vector table of the nRF52832 (Cortex-M4F): the 16 system
// exceptions and the 39 peripheral interrupts, all but RTC1 left to a
// handler that stops. Reset copies .data, clears .bss, turns on the FPU,
// runs the static constructors and calls main().
#include <cstdint>

extern "C" {
extern uint32_t __data_start, __data_end, __data_load, __bss_start, __bss_end, __stack_top;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
void RTC1_IRQHandler();

[[noreturn]] void Default_Handler() {
  for (;;) {
  }
}

[[noreturn]] void Reset_Handler() {
  for (uint32_t *src = &__data_load, *dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
  *reinterpret_cast<volatile uint32_t*>(0xE000ED88) |= 0xFu << 20;  // CPACR: CP10 and CP11 full access
  __asm volatile("dsb\n isb");
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  main();
  Default_Handler();
}

// A pure virtual call cannot happen in a correct image; if it does, stop.
void __cxa_pure_virtual() { Default_Handler(); }
}

namespace {
using Handler = void (*)();
constexpr int kSystem = 16, kPeripheral = 39, kRtc1 = 17;

struct VectorTable {
  uint32_t* stack;
  Handler handlers[kSystem - 1 + kPeripheral];
};

constexpr VectorTable make_table() {
  VectorTable t{&__stack_top, {}};
  for (auto& h : t.handlers) h = Default_Handler;
  t.handlers[0] = Reset_Handler;
  t.handlers[kSystem - 1 + kRtc1] = RTC1_IRQHandler;
  return t;
}
}  // namespace

__attribute__((section(".isr_vector"), used)) const VectorTable kVectors = make_table();
