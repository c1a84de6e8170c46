/* ARM semihosting calls, see semihost.h. */
#include "semihost.h"

#include <stdint.h>

enum {
  SYS_WRITE0 = 0x04,
  SYS_GET_CMDLINE = 0x15,
  SYS_EXIT = 0x18,
  SYS_EXIT_EXTENDED = 0x20,
  ADP_Stopped_ApplicationExit = 0x20026
};

/* r0 = operation, r1 = parameter (block); the result comes back in r0. */
static int32_t semihost_call(int32_t op, const void* arg) {
  register int32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void mechgen_sh_write0(const char* s) { (void)semihost_call(SYS_WRITE0, s); }

int mechgen_sh_get_cmdline(char* buf, int size) {
  int32_t block[2];
  block[0] = (int32_t)(uintptr_t)buf;
  block[1] = size;
  if (size <= 0 || semihost_call(SYS_GET_CMDLINE, block) != 0) return -1;
  return 0;
}

void mechgen_sh_exit(int status) {
  /* AArch32 SYS_EXIT takes the reason in r1 itself and cannot carry a status code;
   * SYS_EXIT_EXTENDED takes {reason, subcode} and QEMU exits with subcode. */
  int32_t block[2];
  block[0] = ADP_Stopped_ApplicationExit;
  block[1] = status;
  (void)semihost_call(SYS_EXIT_EXTENDED, block);
  (void)semihost_call(SYS_EXIT, (const void*)(uintptr_t)(status == 0 ? ADP_Stopped_ApplicationExit : 0));
  for (;;) {
  }
}
