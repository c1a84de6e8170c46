/* ARM semihosting for the bare-metal test images (C99, no libc).
 *
 * The calls trap with `bkpt 0xab` (Thumb, M-profile); QEMU services them when started with
 * `-semihosting-config enable=on,target=native`. Without a debugger or QEMU the trap faults: these
 * images are for the emulator only. Operation numbers are from ARM's "Semihosting for AArch32 and
 * AArch64" specification (v2.0). */
#ifndef MECHGEN_EMBEDDED_SEMIHOST_H
#define MECHGEN_EMBEDDED_SEMIHOST_H

#ifdef __cplusplus
extern "C" {
#endif

/* Writes a NUL-terminated string to the host's console (SYS_WRITE0). */
void mechgen_sh_write0(const char* s);

/* Copies the command line QEMU was given (`-append`) into buf, NUL-terminated (SYS_GET_CMDLINE).
 * Returns 0 on success, -1 if there is none or it does not fit. */
int mechgen_sh_get_cmdline(char* buf, int size);

/* Ends the emulation; QEMU exits with `status` (SYS_EXIT_EXTENDED with
 * ADP_Stopped_ApplicationExit; falls back to SYS_EXIT, which can only say 0 or 1). */
void mechgen_sh_exit(int status) __attribute__((noreturn));

#ifdef __cplusplus
}
#endif

#endif
