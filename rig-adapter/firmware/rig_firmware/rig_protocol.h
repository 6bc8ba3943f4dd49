/* Protocol v1 of RIG.md in plain C, shared by the Arduino sketch and the host test.
 * raw frame = type u8 | seq u16 | payload | crc u16 (little-endian), CRC-16/MCRF4XX over
 * type..payload, COBS-encoded, terminated by 0x00. No allocation, no Arduino API. */
#ifndef RIG_PROTOCOL_H
#define RIG_PROTOCOL_H

#include <stdint.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" { /* the sketch is compiled as C++, this file's .c as C */
#endif

#define RIG_PROTO_MAJOR 1
#define RIG_PROTO_MINOR 1 /* 1.1: HELLO may carry the host's zero count */
#define RIG_MAX_RAW 64
#define RIG_MAX_WIRE (RIG_MAX_RAW + 2)

#define RIG_HELLO 0x01
#define RIG_HELLO_ACK 0x02
#define RIG_CMD 0x10
#define RIG_TLM 0x20
#define RIG_NAK 0x7F

#define RIG_FLAG_ARM 0x01
#define RIG_FLAG_ESTOP 0x02

#define RIG_ST_ARMED 0x01
#define RIG_ST_FAULT_WDT 0x02
#define RIG_ST_FAULT_ANGLE 0x04
#define RIG_ST_FAULT_ESTOP 0x08
#define RIG_ST_CLAMPED 0x10
#define RIG_ST_RX_ERR 0x20
#define RIG_ST_JUST_BOOTED 0x40
#define RIG_ST_ARMING 0x80

/* has_zero: the 1.1 form (19 raw bytes), whose angle limit counts from zero_count; the 1.0
 * form (15 raw bytes) counts from the count at boot. */
typedef struct {
    uint16_t seq; uint8_t proto_major, proto_minor; uint16_t watchdog_ms, tlm_period_us; uint32_t angle_limit_counts;
    uint8_t has_zero; int32_t zero_count;
} rig_hello_t;
typedef struct {
    uint16_t seq; uint8_t proto_major, proto_minor; uint16_t fw_version, watchdog_ms, tlm_period_us;
    uint16_t pulse_min_us, pulse_max_us, pulse_off_us, pwm_hz; uint32_t enc_cpr; uint8_t esc_mode;
    uint32_t board_uid, angle_limit_counts;
} rig_hello_ack_t;
typedef struct { uint16_t seq; uint8_t flags; uint16_t pulse_a_us, pulse_b_us; } rig_cmd_t;
typedef struct { uint16_t seq; uint32_t t_us; int32_t enc_count; uint16_t ack_seq; uint8_t status, rx_err; } rig_tlm_t;

/* CRC-16/MCRF4XX (poly 0x1021 reflected, init 0xFFFF, check 0x6F91). */
uint16_t rig_crc16(const uint8_t *data, size_t len);
/* COBS-encodes raw into wire and appends 0x00; returns the wire length. */
size_t rig_cobs_encode(const uint8_t *raw, size_t len, uint8_t *wire);
/* Decodes one COBS frame (without its 0x00) into raw; returns the raw length or 0 on error. */
size_t rig_cobs_decode(const uint8_t *wire, size_t len, uint8_t *raw);

/* Encoders: write the wire bytes (at most RIG_MAX_WIRE + 1), return their count. */
size_t rig_encode_hello(const rig_hello_t *h, uint8_t *wire);
size_t rig_encode_hello_ack(const rig_hello_ack_t *a, uint8_t *wire);
size_t rig_encode_cmd(const rig_cmd_t *c, uint8_t *wire);
size_t rig_encode_tlm(const rig_tlm_t *t, uint8_t *wire);

/* Decodes a frame (COBS bytes without the 0x00); returns its type, or 0 if it is dropped
 * (COBS, length, CRC, or reserved CMD bits). Fills the matching struct. */
uint8_t rig_decode(const uint8_t *wire, size_t len, rig_hello_t *hello, rig_cmd_t *cmd, rig_tlm_t *tlm);

#ifdef __cplusplus
}
#endif

#endif
