/* Aero-pendulum rig firmware (RIG.md): ATmega328P (Arduino Uno) at 16 MHz.
 * Quadrature encoder on D2/D3 (INT0/INT1, 4x decoding), two ESCs on D9/D10 (Timer1 fast PWM,
 * 0.5 us resolution, 400 Hz), a 500 Hz tick on Timer2, protocol v1 at 250000 baud, the AVR
 * watchdog at 60 ms. Written against avr-libc only (no Arduino API), so it builds in the
 * Arduino IDE (which supplies main() calling setup() and loop()) and with plain avr-gcc
 * (avr_main.c supplies main()). Timer0 is left to the Arduino core.
 *
 * Safety: boots DISARMED with the off pulse; refuses ARM until a HELLO after boot; arms only
 * after ARM with both pulses at the off value for 200 ms; disarms and latches a fault on
 * watchdog timeout (armed or arming), angle limit, ESTOP; a new HELLO disarms and clears the
 * faults. The angle limit counts from the host's zero when its HELLO carries one (protocol
 * 1.1), else from the count at boot. */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>
#include <stdint.h>

#include "rig_protocol.h"

#ifndef ESC_3D
#define ESC_3D 0 /* 1: bidirectional ESCs, neutral off pulse */
#endif
#define PULSE_MIN_US 1000
#define PULSE_MAX_US 2000
#define PULSE_OFF_US (ESC_3D ? 1500 : 1000)
#define ENC_CPR 2400UL
#define ANGLE_LIMIT_MAX 640UL /* counts: 96 degrees at 2400 counts/rev */
#define FW_VERSION 1
#define TICK_US 2000UL

static volatile int32_t enc_count;
static volatile uint8_t enc_prev;
static volatile uint32_t ticks;
static volatile uint8_t tick_flag;

/* 4x quadrature: index (previous AB << 2 | current AB) -> step. */
static const int8_t QUAD[16] = {0, 1, -1, 0, -1, 0, 0, 1, 1, 0, 0, -1, 0, -1, 1, 0};

ISR(INT0_vect) {
    uint8_t ab = (PIND >> 2) & 3;
    enc_count += QUAD[(enc_prev << 2) | ab];
    enc_prev = ab;
}
ISR(INT1_vect, ISR_ALIASOF(INT0_vect));

ISR(TIMER2_COMPA_vect) {
    ticks++;
    tick_flag = 1;
}

/* UART ring buffers. */
#define RX_SIZE 128
#define TX_SIZE 128
static volatile uint8_t rx_buf[RX_SIZE];
static volatile uint8_t rx_head, rx_tail, rx_overflow;
static uint8_t tx_buf[TX_SIZE];
static volatile uint8_t tx_head, tx_tail;

ISR(USART_RX_vect) {
    uint8_t b = UDR0;
    uint8_t next = (uint8_t)((rx_head + 1) % RX_SIZE);
    if (next == rx_tail) {
        rx_overflow++;
    } else {
        rx_buf[rx_head] = b;
        rx_head = next;
    }
}

ISR(USART_UDRE_vect) {
    if (tx_tail == tx_head) {
        UCSR0B &= (uint8_t)~(1 << UDRIE0);
    } else {
        UDR0 = tx_buf[tx_tail];
        tx_tail = (uint8_t)((tx_tail + 1) % TX_SIZE);
    }
}

static uint8_t tx_free(void) {
    return (uint8_t)((tx_tail + TX_SIZE - tx_head - 1) % TX_SIZE);
}

/* Queues a frame if it fits whole (like Serial.availableForWrite()); returns 0 if not. */
static uint8_t send(const uint8_t *wire, uint8_t n) {
    if (tx_free() < n) return 0;
    for (uint8_t i = 0; i < n; i++) {
        tx_buf[tx_head] = wire[i];
        tx_head = (uint8_t)((tx_head + 1) % TX_SIZE);
    }
    UCSR0B |= (1 << UDRIE0);
    return 1;
}

/* micros() on the 500 Hz tick. With interrupts off, a compare match that already cleared
 * TCNT2 has not counted its tick yet (OCF2A still pending): count it, as Arduino's micros()
 * does with TOV0; otherwise time jumps back by one tick. */
static uint32_t now_us(void) {
    uint8_t s = SREG;
    cli();
    uint32_t n = ticks;
    uint8_t c = TCNT2;
    if ((TIFR2 & (1 << OCF2A)) && c < OCR2A) n++;
    SREG = s;
    return n * TICK_US + (uint32_t)c * 8UL;
}

static int32_t count_snapshot(void) {
    uint8_t s = SREG;
    cli();
    int32_t c = enc_count;
    SREG = s;
    return c;
}

/* Fast PWM holds the pin high for OCR1x + 1 ticks of 0.5 us: 2 us - 1 gives exactly us. */
static void set_pulses(uint16_t a_us, uint16_t b_us) {
    OCR1A = (uint16_t)(2 * a_us - 1); /* double-buffered by the timer: glitch-free */
    OCR1B = (uint16_t)(2 * b_us - 1);
}

/* State. */
static uint8_t armed, faults, just_booted = 1, rx_err, rx_err_since_tlm;
static uint32_t arming_since_us, last_cmd_us;
static uint8_t arming;
static uint16_t watchdog_ms = 100, tlm_every = 1, ack_seq, tlm_seq;
static uint32_t angle_limit = ANGLE_LIMIT_MAX;
static int32_t angle_zero; /* the host's zero (protocol 1.1), else the count at boot: 0 */

static void disarm(void) {
    armed = 0;
    arming = 0;
    set_pulses(PULSE_OFF_US, PULSE_OFF_US);
}

static uint16_t clamp_pulse(uint16_t p) {
    return p < PULSE_MIN_US ? PULSE_MIN_US : (p > PULSE_MAX_US ? PULSE_MAX_US : p);
}

static void on_hello(const rig_hello_t *h) {
    disarm();
    faults = 0;
    watchdog_ms = h->watchdog_ms < 20 ? 20 : (h->watchdog_ms > 500 ? 500 : h->watchdog_ms);
    uint16_t period = h->tlm_period_us < 1000 ? 1000 : h->tlm_period_us;
    tlm_every = (uint16_t)((period + TICK_US / 2) / TICK_US);
    if (tlm_every == 0) tlm_every = 1;
    if (tlm_every > 32) tlm_every = 32; /* 64 ms: the period must fit HELLO_ACK's u16 */
    /* Each HELLO sets the limit: 0 = the firmware maximum, which a request can only tighten. */
    angle_limit = (h->angle_limit_counts != 0 && h->angle_limit_counts < ANGLE_LIMIT_MAX) ? h->angle_limit_counts
                                                                                         : ANGLE_LIMIT_MAX;
    angle_zero = h->has_zero ? h->zero_count : 0;
    rig_hello_ack_t a = {h->seq, RIG_PROTO_MAJOR, RIG_PROTO_MINOR, FW_VERSION, watchdog_ms,
                         (uint16_t)(tlm_every * TICK_US), PULSE_MIN_US, PULSE_MAX_US, PULSE_OFF_US, 400,
                         ENC_CPR, ESC_3D, 0x5EED0001UL, angle_limit};
    uint8_t wire[RIG_MAX_WIRE + 1];
    send(wire, (uint8_t)rig_encode_hello_ack(&a, wire));
    just_booted = 0;
}

static void on_cmd(const rig_cmd_t *c) {
    last_cmd_us = now_us();
    ack_seq = c->seq;
    if (c->flags & RIG_FLAG_ESTOP) {
        faults |= RIG_ST_FAULT_ESTOP;
        disarm();
    } else if (!(c->flags & RIG_FLAG_ARM)) {
        disarm();
    } else if (faults == 0 && !just_booted) { /* no ARM before a HELLO after boot */
        if (armed) {
            set_pulses(clamp_pulse(c->pulse_a_us), clamp_pulse(c->pulse_b_us));
        } else if (c->pulse_a_us == PULSE_OFF_US && c->pulse_b_us == PULSE_OFF_US) {
            if (!arming) {
                arming = 1;
                arming_since_us = last_cmd_us;
            } else if (last_cmd_us - arming_since_us >= 200000UL) {
                arming = 0;
                armed = 1;
            }
        } else {
            arming = 0;
        }
    }
}

static uint8_t frame[RIG_MAX_WIRE];
static uint8_t frame_len, frame_overflow;

static void receive(void) {
    while (rx_tail != rx_head) {
        uint8_t b = rx_buf[rx_tail];
        rx_tail = (uint8_t)((rx_tail + 1) % RX_SIZE);
        if (b != 0) {
            if (frame_len < sizeof frame) frame[frame_len++] = b; else frame_overflow = 1;
            continue;
        }
        if (frame_len > 0) {
            rig_hello_t h;
            rig_cmd_t c;
            uint8_t type = frame_overflow ? 0 : rig_decode(frame, frame_len, &h, &c, 0);
            if (type == RIG_HELLO) on_hello(&h);
            else if (type == RIG_CMD) on_cmd(&c);
            else {
                rx_err++;
                rx_err_since_tlm = 1;
            }
        }
        frame_len = 0;
        frame_overflow = 0;
    }
}

void setup(void) {
    wdt_enable(WDTO_60MS);
    /* ESC outputs first: the off pulse from the start (BLHeli arms on zero throttle). TOP and
     * the compare values are written before the clock starts and the pins become outputs, so
     * the first period is already the off pulse (with TOP = 0 the pins would glitch high). */
    ICR1 = 4999; /* 400 Hz */
    set_pulses(PULSE_OFF_US, PULSE_OFF_US);
    TCCR1A = (1 << COM1A1) | (1 << COM1B1) | (1 << WGM11);
    TCCR1B = (1 << WGM13) | (1 << WGM12) | (1 << CS11); /* mode 14, prescaler 8: 0.5 us */
    DDRB |= (1 << PB1) | (1 << PB2);
    /* Encoder: inputs with pull-ups, any change on INT0 and INT1. */
    DDRD &= (uint8_t)~((1 << PD2) | (1 << PD3));
    PORTD |= (1 << PD2) | (1 << PD3);
    enc_prev = (PIND >> 2) & 3;
    EICRA = (1 << ISC00) | (1 << ISC10);
    EIMSK = (1 << INT0) | (1 << INT1);
    /* 500 Hz tick: CTC, prescaler 128, OCR2A = 249. */
    TCCR2A = (1 << WGM21);
    TCCR2B = (1 << CS22) | (1 << CS20);
    OCR2A = 249;
    TIMSK2 = (1 << OCIE2A);
    /* UART 250000 8N1: UBRR = 16e6 / (16 * 250000) - 1 = 3, 0 % error. */
    UBRR0H = 0;
    UBRR0L = 3;
    UCSR0A = 0;
    UCSR0B = (1 << RXEN0) | (1 << TXEN0) | (1 << RXCIE0);
    UCSR0C = (1 << UCSZ01) | (1 << UCSZ00);
    sei();
}

void loop(void) {
    static uint16_t tick_div;
    wdt_reset();
    receive();
    if (!tick_flag) return;
    tick_flag = 0;
    uint32_t t = now_us();
    int32_t count = count_snapshot();
    if ((armed || arming) && t - last_cmd_us > (uint32_t)watchdog_ms * 1000UL) {
        faults |= RIG_ST_FAULT_WDT;
        disarm();
    }
    int32_t from_zero = count - angle_zero;
    uint32_t magnitude = from_zero < 0 ? (uint32_t)(-from_zero) : (uint32_t)from_zero;
    if (magnitude > angle_limit) {
        faults |= RIG_ST_FAULT_ANGLE;
        disarm();
    }
    if (++tick_div < tlm_every) return;
    tick_div = 0;
    uint8_t status = faults | (armed ? RIG_ST_ARMED : 0) | (arming ? RIG_ST_ARMING : 0) | (just_booted ? RIG_ST_JUST_BOOTED : 0);
    /* RX_ERR: a bad frame or a lost byte since the last telemetry frame (RIG.md). */
    uint8_t sreg = SREG;
    cli();
    uint8_t overflow = rx_overflow; /* written by the RX interrupt */
    rx_overflow = 0;
    SREG = sreg;
    if (overflow) {
        rx_err = (uint8_t)(rx_err + overflow);
        rx_err_since_tlm = 1;
    }
    if (rx_err_since_tlm) status |= RIG_ST_RX_ERR;
    rig_tlm_t tlm = {++tlm_seq, t, count, ack_seq, status, rx_err};
    uint8_t wire[RIG_MAX_WIRE + 1];
    /* Dropped if the line is full: the seq gap tells the host. RX_ERR is reported once. */
    if (send(wire, (uint8_t)rig_encode_tlm(&tlm, wire))) rx_err_since_tlm = 0;
}
