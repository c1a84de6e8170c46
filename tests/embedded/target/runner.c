/* The QEMU test image: runs every kernel of every model, double and float, on the input rows the
 * host program compiled in (inputs.c), and prints what they returned over semihosting.
 *
 * Output (one record a line, parsed by scripts/embedded/compare_results.py):
 *   MECHGEN_EMBEDDED BEGIN models=<n>
 *   M <model> n_params=<n> n_kernels=<n>
 *   K <model> <kernel> n_in=<n> n_out=<n> rows=<n>
 *   R <model> <kernel> <d|f> <row> <status> <out0> <out1> ...   outputs as IEEE-754 bit patterns in
 *                                                               hex (16 digits for d, 8 for f): exact
 *   S <model> <kernel> <d|f> stack=<bytes>                      deepest stack use over the rows
 *   E <message>                                                 a harness error (counted below)
 *   MECHGEN_EMBEDDED END records=<R lines> errors=<n>
 * The exit status (via semihosting, so QEMU's own) is 0 when the harness saw no error; whether the
 * numbers are right is for the host to judge. Outputs are pre-filled with a NaN "poison" pattern
 * (MECHGEN_EMBEDDED_POISON_*; the host program uses the same) so that an output a kernel did not
 * write shows up, and guard elements after out[n_out-1] catch writes past the end.
 *
 * The semihosting command line (`qemu ... -append ARGS`) may hold --selftest-fail or
 * --selftest-fault, which check that a failing run does fail the test, or --icount, for
 * scripts/embedded/measure_kernels.py: then each call is also timed with SysTick (processor clock)
 * and reported as
 *   T <model> <kernel> <d|f> <row> <ticks>     (T - - - 0 / 1 <ticks>: calibration, an empty call
 *                                               and one of exactly 2000 more instructions)
 * With --timing-only the untimed calls and their R lines are left out (the traced cycle estimate of
 * scripts/embedded/mechgen_trace.py needs only the timed calls).
 * Under `qemu -icount shift=N` the virtual clock advances 2^N ns per executed instruction, so the
 * ticks count the instructions the call executed, library code included. */
#include <stdint.h>

#include "mechgen_embedded.h"
#include "semihost.h"

#define MECHGEN_EMBEDDED_MAX_PARAMS 512u
#define MECHGEN_EMBEDDED_MAX_IO 2048u
#define MECHGEN_EMBEDDED_GUARD 4u
#define MECHGEN_EMBEDDED_STACK_PAINT_BYTES 65536u
#define MECHGEN_EMBEDDED_STACK_PATTERN 0xC5A3E1F7u
#define MECHGEN_EMBEDDED_POISON_D 0x7FF40000DEADBEEFull
#define MECHGEN_EMBEDDED_POISON_F 0x7FA0BEEFu
#define MECHGEN_EMBEDDED_GUARD_D 0x7FF40000600D600Dull
#define MECHGEN_EMBEDDED_GUARD_F 0x7FA0600Du

typedef union { double v; uint64_t u; } bits_d;
typedef union { float v; uint32_t u; } bits_f;

/* ---- line output ------------------------------------------------------------------------- */

static char line_buf[256];
static unsigned line_len;
static unsigned n_records;
static unsigned n_errors;

static void flush(void) {
  line_buf[line_len] = '\0';
  mechgen_sh_write0(line_buf);
  line_len = 0;
}

static void put_char(char c) {
  if (line_len + 1u >= sizeof line_buf) flush();
  line_buf[line_len++] = c;
}

static void put_str(const char* s) {
  while (*s != '\0') put_char(*s++);
}

static void put_uint(uint32_t v) {
  char tmp[12];
  int n = 0;
  do {
    tmp[n++] = (char)('0' + (int)(v % 10u));
    v /= 10u;
  } while (v != 0u);
  while (n > 0) put_char(tmp[--n]);
}

static void put_int(int v) {
  if (v < 0) {
    put_char('-');
    put_uint((uint32_t)0 - (uint32_t)v);
  } else {
    put_uint((uint32_t)v);
  }
}

static void put_hex(uint64_t v, int digits) {
  static const char hex[] = "0123456789abcdef";
  for (int i = digits - 1; i >= 0; --i) put_char(hex[(unsigned)(v >> (4 * i)) & 0xFu]);
}

static void end_line(void) {
  put_char('\n');
  flush();
}

/* E <model> <kernel> [row <r>]: <what>; row < 0: not about one row. */
static void error_line_row(const char* model, const char* kernel, int row, const char* what) {
  put_str("E ");
  put_str(model);
  put_char(' ');
  put_str(kernel);
  if (row >= 0) {
    put_str(" row ");
    put_int(row);
  }
  put_str(": ");
  put_str(what);
  end_line();
  ++n_errors;
}

static void error_line(const char* model, const char* kernel, const char* what) {
  error_line_row(model, kernel, -1, what);
}

/* ---- calling a kernel with the stack painted --------------------------------------------- */

static int str_eq(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

static int str_contains(const char* hay, const char* needle) {
  for (; *hay != '\0'; ++hay) {
    const char* h = hay;
    const char* n = needle;
    while (*n != '\0' && *h == *n) {
      ++h;
      ++n;
    }
    if (*n == '\0') return 1;
  }
  return 0;
}

/* Paints the stack below the current frame, so that after the call the lowest overwritten word
 * tells how deep the kernel went (its whole call tree, library calls included). Inlined into
 * call_d/call_f, so that nothing but the kernel runs below their frame. */
static inline __attribute__((always_inline)) volatile uint32_t* paint_stack(void) {
  uint32_t sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  volatile uint32_t* lo = (volatile uint32_t*)(uintptr_t)(sp - MECHGEN_EMBEDDED_STACK_PAINT_BYTES);
  for (volatile uint32_t* w = lo; w < (volatile uint32_t*)(uintptr_t)sp; ++w)
    *w = MECHGEN_EMBEDDED_STACK_PATTERN;
  return lo;
}

static uint32_t stack_used(volatile uint32_t* lo, uint32_t sp) {
  volatile uint32_t* w = lo;
  while ((uintptr_t)w < (uintptr_t)sp && *w == MECHGEN_EMBEDDED_STACK_PATTERN) ++w;
  return (uint32_t)(sp - (uint32_t)(uintptr_t)w);
}

__attribute__((noinline)) static int call_d(mechgen_embedded_fn_d fn, const double* p, const double* in,
                                            double* out, uint32_t* used) {
  uint32_t sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  volatile uint32_t* lo = paint_stack();
  const int status = fn(p, in, out);
  *used = stack_used(lo, sp);
  return status;
}

__attribute__((noinline)) static int call_f(mechgen_embedded_fn_f fn, const float* p, const float* in,
                                            float* out, uint32_t* used) {
  uint32_t sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  volatile uint32_t* lo = paint_stack();
  const int status = fn(p, in, out);
  *used = stack_used(lo, sp);
  return status;
}

/* ---- SysTick timing (--icount) ------------------------------------------------------------ */

#define SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t*)0xE000E018u)
#define SYST_MASK 0x00FFFFFFu

static int timing;
static int timing_only; /* --timing-only: only the timed calls (for scripts/embedded/mechgen_trace.py) */

static void systick_start(void) {
  SYST_CSR = 0u;
  SYST_RVR = SYST_MASK;
  SYST_CVR = 0u;
  SYST_CSR = 0x5u; /* ENABLE, CLKSOURCE = processor clock, no interrupt */
}

/* SysTick counts down; the window must stay below 2^24 ticks. */
__attribute__((noinline)) static uint32_t time_d(mechgen_embedded_fn_d fn, const double* p, const double* in,
                                                 double* out, int* status) {
  const uint32_t t0 = SYST_CVR;
  *status = fn(p, in, out);
  const uint32_t t1 = SYST_CVR;
  return (t0 - t1) & SYST_MASK;
}

__attribute__((noinline)) static uint32_t time_f(mechgen_embedded_fn_f fn, const float* p, const float* in,
                                                 float* out, int* status) {
  const uint32_t t0 = SYST_CVR;
  *status = fn(p, in, out);
  const uint32_t t1 = SYST_CVR;
  return (t0 - t1) & SYST_MASK;
}

static int null_kernel_d(const double* p, const double* in, double* out) {
  (void)p;
  (void)in;
  (void)out;
  return 0;
}

/* Executes exactly 2000 instructions more than null_kernel_d (1 + 2 x 1000 + 1 against 2): the
 * measurement divides by it to get ticks per instruction without assuming a clock rate. */
__attribute__((naked, noinline)) static int calib_kernel_d(const double* p, const double* in, double* out) {
  (void)p;
  (void)in;
  (void)out;
  __asm__ volatile(
      "movw r0, #1000 \n"
      "1: subs r0, r0, #1\n"
      "bne 1b          \n"
      "bx lr           \n");
}

static void time_line(const char* model, const char* kernel, char scalar, unsigned row, uint32_t ticks) {
  put_str("T ");
  put_str(model);
  put_char(' ');
  put_str(kernel);
  put_char(' ');
  put_char(scalar);
  put_char(' ');
  put_uint(row);
  put_char(' ');
  put_uint(ticks);
  end_line();
}

/* ---- the run ----------------------------------------------------------------------------- */

static double params_d[MECHGEN_EMBEDDED_MAX_PARAMS];
static float params_f[MECHGEN_EMBEDDED_MAX_PARAMS];
static double in_d[MECHGEN_EMBEDDED_MAX_IO];
static float in_f[MECHGEN_EMBEDDED_MAX_IO];
static double out_d[MECHGEN_EMBEDDED_MAX_IO + MECHGEN_EMBEDDED_GUARD];
static float out_f[MECHGEN_EMBEDDED_MAX_IO + MECHGEN_EMBEDDED_GUARD];

static const mechgen_embedded_input_table* find_inputs(const char* model, const char* kernel) {
  for (unsigned i = 0; i < mechgen_embedded_n_inputs; ++i)
    if (str_eq(mechgen_embedded_inputs[i].model, model) && str_eq(mechgen_embedded_inputs[i].kernel, kernel))
      return &mechgen_embedded_inputs[i];
  return 0;
}

static void record_head(const char* model, const char* kernel, char scalar, unsigned row, int status) {
  put_str("R ");
  put_str(model);
  put_char(' ');
  put_str(kernel);
  put_char(' ');
  put_char(scalar);
  put_char(' ');
  put_uint(row);
  put_char(' ');
  put_int(status);
  ++n_records;
}

static void stack_line(const char* model, const char* kernel, char scalar, uint32_t max_used) {
  put_str("S ");
  put_str(model);
  put_char(' ');
  put_str(kernel);
  put_char(' ');
  put_char(scalar);
  put_str(" stack=");
  put_uint(max_used);
  end_line();
  if (max_used >= MECHGEN_EMBEDDED_STACK_PAINT_BYTES) error_line(model, kernel, "stack use beyond the painted area");
}

static void run_kernel(const mechgen_embedded_model* m, const mechgen_embedded_kernel* k) {
  const mechgen_embedded_input_table* t = find_inputs(m->name, k->name);
  const unsigned rows = t != 0 ? t->n_rows : 0u;
  put_str("K ");
  put_str(m->name);
  put_char(' ');
  put_str(k->name);
  put_str(" n_in=");
  put_uint(k->n_in);
  put_str(" n_out=");
  put_uint(k->n_out);
  put_str(" rows=");
  put_uint(rows);
  end_line();
  if (rows == 0u) return;
  if (t->n_in != k->n_in) {
    error_line(m->name, k->name, "input table width differs from _N_IN");
    return;
  }
  if (k->n_in > MECHGEN_EMBEDDED_MAX_IO || k->n_out > MECHGEN_EMBEDDED_MAX_IO) {
    error_line(m->name, k->name, "more inputs/outputs than MECHGEN_EMBEDDED_MAX_IO");
    return;
  }

  uint32_t max_d = 0u, max_f = 0u;
  for (unsigned r = 0; r < rows; ++r) {
    const double* row = t->values + (unsigned long)r * k->n_in;
    for (unsigned i = 0; i < k->n_in; ++i) in_d[i] = row[i];
    for (unsigned i = 0; i < k->n_out + MECHGEN_EMBEDDED_GUARD; ++i) {
      bits_d b;
      b.u = i < k->n_out ? MECHGEN_EMBEDDED_POISON_D : MECHGEN_EMBEDDED_GUARD_D;
      out_d[i] = b.v;
    }
    uint32_t used = 0u;
    if (!timing_only) {
      const int status = call_d(k->fn_d, params_d, in_d, out_d, &used);
      if (used > max_d) max_d = used;
      record_head(m->name, k->name, 'd', r, status);
      for (unsigned i = 0; i < k->n_out; ++i) {
        bits_d b;
        b.v = out_d[i];
        put_char(' ');
        put_hex(b.u, 16);
      }
      end_line();
    }
    if (timing) {
      int st2;
      time_line(m->name, k->name, 'd', r, time_d(k->fn_d, params_d, in_d, out_d, &st2));
    }
    for (unsigned i = k->n_out; i < k->n_out + MECHGEN_EMBEDDED_GUARD; ++i) {
      bits_d b;
      b.v = out_d[i];
      if (b.u != MECHGEN_EMBEDDED_GUARD_D) {
        error_line_row(m->name, k->name, (int)r, "double kernel wrote past out[N_OUT-1]");
        break;
      }
    }
  }
  stack_line(m->name, k->name, 'd', max_d);

  for (unsigned r = 0; r < rows; ++r) {
    const double* row = t->values + (unsigned long)r * k->n_in;
    for (unsigned i = 0; i < k->n_in; ++i) in_f[i] = (float)row[i];
    for (unsigned i = 0; i < k->n_out + MECHGEN_EMBEDDED_GUARD; ++i) {
      bits_f b;
      b.u = i < k->n_out ? MECHGEN_EMBEDDED_POISON_F : MECHGEN_EMBEDDED_GUARD_F;
      out_f[i] = b.v;
    }
    uint32_t used = 0u;
    if (!timing_only) {
      const int status = call_f(k->fn_f, params_f, in_f, out_f, &used);
      if (used > max_f) max_f = used;
      record_head(m->name, k->name, 'f', r, status);
      for (unsigned i = 0; i < k->n_out; ++i) {
        bits_f b;
        b.v = out_f[i];
        put_char(' ');
        put_hex(b.u, 8);
      }
      end_line();
    }
    if (timing) {
      int st2;
      time_line(m->name, k->name, 'f', r, time_f(k->fn_f, params_f, in_f, out_f, &st2));
    }
    for (unsigned i = k->n_out; i < k->n_out + MECHGEN_EMBEDDED_GUARD; ++i) {
      bits_f b;
      b.v = out_f[i];
      if (b.u != MECHGEN_EMBEDDED_GUARD_F) {
        error_line_row(m->name, k->name, (int)r, "float kernel wrote past out[N_OUT-1]");
        break;
      }
    }
  }
  stack_line(m->name, k->name, 'f', max_f);
}

int main(void);
int main(void) {
  static char cmdline[256];
  if (mechgen_sh_get_cmdline(cmdline, (int)sizeof cmdline) == 0) {
    if (str_contains(cmdline, "--selftest-fail")) {
      put_str("MECHGEN_EMBEDDED SELFTEST exit 1");
      end_line();
      return 1;
    }
    if (str_contains(cmdline, "--selftest-fault")) {
      __asm__ volatile("udf #0");
    }
    timing = str_contains(cmdline, "--icount") || str_contains(cmdline, "--timing-only");
    timing_only = str_contains(cmdline, "--timing-only");
  }
  if (timing) {
    int st;
    systick_start();
    time_line("-", "-", '-', 0u, time_d(null_kernel_d, params_d, in_d, out_d, &st));
    time_line("-", "-", '-', 1u, time_d(calib_kernel_d, params_d, in_d, out_d, &st));
  }

  put_str("MECHGEN_EMBEDDED BEGIN models=");
  put_uint(mechgen_embedded_n_models);
  end_line();
  for (unsigned mi = 0; mi < mechgen_embedded_n_models; ++mi) {
    const mechgen_embedded_model* m = mechgen_embedded_models[mi];
    put_str("M ");
    put_str(m->name);
    put_str(" n_params=");
    put_uint(m->n_params);
    put_str(" n_kernels=");
    put_uint(m->n_kernels);
    end_line();
    if (m->n_params > MECHGEN_EMBEDDED_MAX_PARAMS) {
      error_line(m->name, "-", "more parameters than MECHGEN_EMBEDDED_MAX_PARAMS");
      continue;
    }
    for (unsigned i = 0; i < m->n_params; ++i) {
      params_d[i] = m->param_defaults[i];
      params_f[i] = (float)m->param_defaults[i];
    }
    for (unsigned ki = 0; ki < m->n_kernels; ++ki) run_kernel(m, &m->kernels[ki]);
  }
  put_str("MECHGEN_EMBEDDED END records=");
  put_uint(n_records);
  put_str(" errors=");
  put_uint(n_errors);
  end_line();
  return n_errors == 0u ? 0 : 2;
}
