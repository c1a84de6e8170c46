/* Startup for QEMU mps2-an386 (Cortex-M4F): vector table, reset handler, fault handler.
 *
 * The reset handler enables the FPU before any C code runs (the hard-float ABI may touch s0-s31 in
 * any function), copies .data from its load image, zeroes .bss, runs C++ static constructors (the
 * generated kernels should have none) and calls main(); main's return value becomes QEMU's exit
 * status through semihosting, so a failing run fails the test. Any fault ends the emulation with
 * status MECHGEN_EXIT_FAULT after printing the fault status registers. */
#include <stdint.h>

#include "semihost.h"

#define MECHGEN_EXIT_FAULT 3

int main(void);
void Reset_Handler(void);
void mechgen_c_start(void) __attribute__((noreturn, used));
void mechgen_fault_handler(void) __attribute__((noreturn));

extern uint32_t __stack_top;
extern uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end;
typedef void (*mechgen_vector)(void);
extern const mechgen_vector __init_array_start[], __init_array_end[];

/* Armv7-M vector table: initial MSP, then the 15 system exceptions (no device IRQs are used). */
__attribute__((section(".vectors"), used)) const mechgen_vector mechgen_vector_table[16] = {
    (mechgen_vector)(uintptr_t)&__stack_top, /* initial main stack pointer */
    Reset_Handler,
    mechgen_fault_handler, /* NMI */
    mechgen_fault_handler, /* HardFault */
    mechgen_fault_handler, /* MemManage */
    mechgen_fault_handler, /* BusFault */
    mechgen_fault_handler, /* UsageFault */
    0, 0, 0, 0,
    mechgen_fault_handler, /* SVCall */
    mechgen_fault_handler, /* DebugMonitor */
    0,
    mechgen_fault_handler, /* PendSV */
    mechgen_fault_handler, /* SysTick */
};

/* Naked: no compiler-generated prologue may run before CP10/CP11 are enabled. */
__attribute__((naked, noreturn)) void Reset_Handler(void) {
  __asm__ volatile(
      "movw r0, #0xED88      \n" /* CPACR = 0xE000ED88 */
      "movt r0, #0xE000      \n"
      "ldr  r1, [r0]         \n"
      "orr  r1, r1, #0xF00000\n" /* CP10, CP11: full access (bits 20-23) */
      "str  r1, [r0]         \n"
      "dsb                   \n"
      "isb                   \n" /* FPU usable from the next instruction on */
      "b    mechgen_c_start  \n");
}

void mechgen_c_start(void) {
  /* volatile: keeps GCC from turning the loops into memcpy/memset calls, so that the startup of a
   * kernels-only image pulls in no library code. */
  const volatile uint32_t* src = &__data_load;
  for (volatile uint32_t* dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (volatile uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0u;
  for (const mechgen_vector* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  mechgen_sh_exit(main());
}

static void put_hex32(const char* label, uint32_t v) {
  static const char digits[] = "0123456789abcdef";
  char buf[40];
  int n = 0;
  while (*label != '\0' && n < 24) buf[n++] = *label++;
  for (int i = 7; i >= 0; --i) buf[n++] = digits[(v >> (4 * i)) & 0xFu];
  buf[n++] = '\n';
  buf[n] = '\0';
  mechgen_sh_write0(buf);
}

void mechgen_fault_handler(void) {
  volatile const uint32_t* const scb = (volatile const uint32_t*)0xE000ED00u;
  mechgen_sh_write0("MECHGEN_EMBEDDED FAULT\n");
  put_hex32("ICSR  0x", scb[1]);          /* VECTACTIVE: which exception */
  put_hex32("CFSR  0x", scb[0x28 / 4]);   /* configurable fault status */
  put_hex32("HFSR  0x", scb[0x2C / 4]);   /* hard fault status */
  put_hex32("MMFAR 0x", scb[0x34 / 4]);
  put_hex32("BFAR  0x", scb[0x38 / 4]);
  mechgen_sh_exit(MECHGEN_EXIT_FAULT);
}
