/* The AVR half of rig-sim: simavr 1.6 running the unmodified rig firmware ELF as an
 * ATmega328P at 16 MHz.
 *
 * Why C: simavr is a C library whose API is structs, macros (AVR_IOCTL_*) and IRQ callbacks;
 * this file uses it as designed and exposes a few plain functions to the Rust side, which owns
 * the physics (the project's AeroPendulum), the pseudo-terminal, the time lock, the faults and
 * the trace. No Rust type is seen here and no simavr type there.
 *
 * Rig pins (rig_firmware.ino): OC1A = PB1 (D9) and OC1B = PB2 (D10) carry the ESC pulses;
 * PD2/PD3 (D2/D3, INT0/INT1) take the encoder's A/B; UART0 is the serial link.
 *
 * The ESC pulses: simavr 1.6 does not drive the OC1A/OC1B pins in Timer1's fast PWM mode 14
 * (measured: the port pin IRQ never toggles, the timer's COMP IRQ fires on every timer tick
 * with value 0), so the pulse a pin would carry is computed from Timer1's registers at each
 * PWM period boundary, the instant the hardware loads the double-buffered OCR1x: high for
 * OCR1x + 1 timer ticks when the pin is an output and COM1x1 is set (non-inverting), else no
 * pulse. The period boundaries are counted from the write that starts the timer's clock,
 * which is also where simavr starts counting. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <avr_ioport.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_irq.h>
#include <sim_io.h>
#include <sim_cycle_timers.h>

/* ATmega328P data-space addresses (datasheet, register summary). */
#define A_DDRB 0x24
#define A_TCCR1A 0x80
#define A_TCCR1B 0x81
#define A_ICR1L 0x86
#define A_OCR1AL 0x88
#define A_OCR1BL 0x8A

/* One PWM period's pulses, in half-microseconds (Timer1 ticks at prescaler 8); 0 = no pulse. */
typedef void (*rs_pulse_cb)(void *ctx, uint32_t a_half_us, uint32_t b_half_us, uint64_t cycle);
/* One byte the firmware wrote to UDR0. */
typedef void (*rs_uart_cb)(void *ctx, uint8_t byte, uint64_t cycle);
/* Timer1's clock started (at boot, and after every reset). */
typedef void (*rs_boot_cb)(void *ctx, uint64_t cycle);

/* Loop profile: each call of the firmware's loop() is one iteration; the shortest is the idle
 * cost, so everything above it (ISRs, receive, the tick's work) is busy time. */
typedef struct {
    uint64_t iterations, cycles, idle_min, busy, max_iteration;
} rs_profile_t;

typedef struct rs_sim {
    avr_t *avr;
    avr_irq_t *enc_a, *enc_b, *uart_in;
    int uart_xoff;
    void *ctx;
    rs_pulse_cb on_pulse;
    rs_uart_cb on_uart;
    rs_boot_cb on_boot;
    uint64_t pwm_start;   /* cycle the timer clock started, 0 = stopped */
    uint32_t pwm_epoch;   /* bumped on every start: stale period timers stop themselves */
    uint32_t loop_pc;     /* byte address of loop(), 0 = not profiling */
    uint64_t last_loop;   /* cycle of the last loop() entry */
    uint64_t *iter_cycles; /* every iteration's length, for the idle minimum */
    rs_profile_t prof;
} rs_sim;

static uint16_t reg16(const avr_t *avr, uint16_t lo) {
    return (uint16_t)(avr->data[lo] | (avr->data[lo + 1] << 8));
}

static uint32_t prescale(uint8_t tccr1b) {
    static const uint32_t div[8] = {0, 1, 8, 64, 256, 1024, 0, 0};
    return div[tccr1b & 7];
}

typedef struct {
    rs_sim *s;
    uint32_t epoch;
} period_param_t;

static period_param_t period_params[2];

static avr_cycle_count_t pwm_period(avr_t *avr, avr_cycle_count_t when, void *param) {
    period_param_t *p = param;
    rs_sim *s = p->s;
    if (p->epoch != s->pwm_epoch) return 0; /* the timer was restarted: a newer chain runs */
    uint8_t b = avr->data[A_TCCR1B], a = avr->data[A_TCCR1A], ddr = avr->data[A_DDRB];
    uint32_t div = prescale(b);
    if (div == 0) {
        s->pwm_start = 0;
        if (s->on_pulse) s->on_pulse(s->ctx, 0, 0, when);
        return 0;
    }
    uint32_t wa = ((a & 0x80) && (ddr & 0x02)) ? (uint32_t)reg16(avr, A_OCR1AL) + 1 : 0;
    uint32_t wb = ((a & 0x20) && (ddr & 0x04)) ? (uint32_t)reg16(avr, A_OCR1BL) + 1 : 0;
    /* In half-microseconds: one timer tick is div / 16 us, so div / 8 half-us. */
    if (s->on_pulse) s->on_pulse(s->ctx, wa * div / 8, wb * div / 8, when);
    uint32_t top = reg16(avr, A_ICR1L);
    return when + (avr_cycle_count_t)(top + 1) * div;
}

static void tccr1b_written(avr_irq_t *irq, uint32_t value, void *param) {
    rs_sim *s = param;
    (void)irq;
    if (prescale((uint8_t)value) != 0 && s->pwm_start == 0) {
        s->pwm_start = s->avr->cycle;
        s->pwm_epoch++;
        period_param_t *p = &period_params[s->pwm_epoch & 1];
        p->s = s;
        p->epoch = s->pwm_epoch;
        if (s->on_boot) s->on_boot(s->ctx, s->avr->cycle);
        avr_cycle_timer_register(s->avr, 1, pwm_period, p);
    } else if (prescale((uint8_t)value) == 0) {
        s->pwm_start = 0;
    }
}

static void uart_out(avr_irq_t *irq, uint32_t value, void *param) {
    rs_sim *s = param;
    (void)irq;
    if (s->on_uart) s->on_uart(s->ctx, (uint8_t)value, s->avr->cycle);
}
static void uart_xon(avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq;
    (void)value;
    ((rs_sim *)param)->uart_xoff = 0;
}
static void uart_xoff(avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq;
    (void)value;
    ((rs_sim *)param)->uart_xoff = 1;
}

/* simavr logs to stdout by default; rig-sim's stdout carries only the device path. */
static void log_to_stderr(avr_t *avr, const int level, const char *format, va_list ap) {
    (void)avr;
    if (level <= LOG_ERROR) vfprintf(stderr, format, ap);
}

/* Loads the ELF into a new ATmega328P at 16 MHz; NULL (with a message on stderr) on failure. */
rs_sim *rs_new(const char *elf_path, void *ctx, rs_pulse_cb on_pulse, rs_uart_cb on_uart, rs_boot_cb on_boot) {
    avr_global_logger_set(log_to_stderr);
    elf_firmware_t fw;
    memset(&fw, 0, sizeof fw);
    if (elf_read_firmware(elf_path, &fw) != 0) {
        fprintf(stderr, "rig-sim: cannot read the firmware ELF %s\n", elf_path);
        return NULL;
    }
    avr_t *avr = avr_make_mcu_by_name("atmega328p");
    if (!avr) {
        fprintf(stderr, "rig-sim: simavr has no atmega328p core\n");
        return NULL;
    }
    avr_init(avr);
    avr->frequency = 16000000;
    avr->log = LOG_ERROR; /* simavr warns about OCR writes in normal mode, which the hardware allows */
    avr_load_firmware(avr, &fw);
    rs_sim *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->avr = avr;
    s->ctx = ctx;
    s->on_pulse = on_pulse;
    s->on_uart = on_uart;
    s->on_boot = on_boot;
    s->prof.idle_min = UINT64_MAX;
#if ELF_SYMBOLS
    for (uint32_t i = 0; i < fw.symbolcount; i++) {
        /* loop() is C++ (the sketch is compiled as C++): its mangled name. */
        if (strcmp(fw.symbol[i]->symbol, "_Z4loopv") == 0 || strcmp(fw.symbol[i]->symbol, "loop") == 0)
            s->loop_pc = fw.symbol[i]->addr;
    }
#endif
    avr_irq_register_notify(avr_iomem_getirq(avr, A_TCCR1B, NULL, AVR_IOMEM_IRQ_ALL), tccr1b_written, s);
    s->enc_a = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('D'), 2);
    s->enc_b = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('D'), 3);
    s->uart_in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), uart_out, s);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON), uart_xon, s);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF), uart_xoff, s);
    /* The UART's stdio echo would print the firmware's bytes to stdout: turn it off. */
    uint32_t f = 0;
    avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &f);
    f &= ~AVR_UART_FLAG_STDIO;
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &f);
    return s;
}

/* The current cycle (16 per microsecond). */
uint64_t rs_cycle(const rs_sim *s) { return s->avr->cycle; }

/* Whether loop() was found in the ELF's symbols (the profile needs it). */
int rs_can_profile(const rs_sim *s) { return s->loop_pc != 0; }

/* Runs until the cycle counter reaches `until`; 0 while running, -1 once the core stopped or
 * crashed (a firmware bug: the caller reports it). With `profile`, times each loop() call. */
int rs_run(rs_sim *s, uint64_t until, int profile) {
    avr_t *avr = s->avr;
    while (avr->cycle < until) {
        if (profile && avr->pc == s->loop_pc) {
            if (s->last_loop != 0) {
                uint64_t n = avr->cycle - s->last_loop;
                s->prof.iterations++;
                s->prof.cycles += n;
                if (n < s->prof.idle_min) s->prof.idle_min = n;
                if (n > s->prof.max_iteration) s->prof.max_iteration = n;
            }
            s->last_loop = avr->cycle;
        }
        int st = avr_run(avr);
        if (st == cpu_Done || st == cpu_Crashed) return -1;
    }
    return 0;
}

/* The loop profile so far; busy = cycles above idle_min in every iteration. */
void rs_profile(const rs_sim *s, rs_profile_t *out) {
    *out = s->prof;
    out->busy = s->prof.cycles - (s->prof.idle_min == UINT64_MAX ? 0 : s->prof.idle_min * s->prof.iterations);
}

/* Drives the encoder inputs (the pins' external level). */
void rs_set_encoder(rs_sim *s, uint32_t a, uint32_t b) {
    avr_raise_irq(s->enc_a, a);
    avr_raise_irq(s->enc_b, b);
}

/* Offers one byte to the UART's receiver; 0 if its FIFO is full (try again later). */
int rs_uart_push(rs_sim *s, uint8_t byte) {
    if (s->uart_xoff) return 0;
    avr_raise_irq(s->uart_in, byte);
    return 1;
}

/* Resets the MCU, as the Uno's RESET pin does (the sketch starts again from its first
 * instruction; the flash is kept, the peripherals and the RAM start over). */
void rs_reset(rs_sim *s) {
    avr_reset(s->avr);
    s->pwm_start = 0;
    s->uart_xoff = 0;
    s->last_loop = 0;
}

/* Frees the simulator. */
void rs_free(rs_sim *s) {
    if (!s) return;
    avr_terminate(s->avr);
    free(s);
}
