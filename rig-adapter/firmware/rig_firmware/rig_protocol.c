/* Protocol v1 of RIG.md in plain C: see rig_protocol.h. */
#include "rig_protocol.h"

uint16_t rig_crc16(const uint8_t *data, size_t len) {
    uint16_t crc = 0xFFFF;
    for (size_t i = 0; i < len; i++) {
        crc ^= data[i];
        for (uint8_t b = 0; b < 8; b++) {
            crc = (crc & 1) ? (uint16_t)((crc >> 1) ^ 0x8408) : (uint16_t)(crc >> 1);
        }
    }
    return crc;
}

size_t rig_cobs_encode(const uint8_t *raw, size_t len, uint8_t *wire) {
    size_t code_at = 0, out = 1;
    uint8_t code = 1;
    for (size_t i = 0; i < len; i++) {
        if (raw[i] == 0) {
            wire[code_at] = code;
            code_at = out++;
            code = 1;
        } else {
            wire[out++] = raw[i];
            if (++code == 0xFF) {
                wire[code_at] = code;
                code_at = out++;
                code = 1;
            }
        }
    }
    wire[code_at] = code;
    wire[out++] = 0;
    return out;
}

size_t rig_cobs_decode(const uint8_t *wire, size_t len, uint8_t *raw) {
    size_t in = 0, out = 0;
    while (in < len) {
        uint8_t code = wire[in++];
        if (code == 0 || in + code - 1 > len) return 0;
        for (uint8_t i = 1; i < code; i++) {
            if (wire[in] == 0 || out >= RIG_MAX_RAW) return 0;
            raw[out++] = wire[in++];
        }
        if (code != 0xFF && in < len) {
            if (out >= RIG_MAX_RAW) return 0;
            raw[out++] = 0;
        }
    }
    return out;
}

/* Little-endian packing into a raw buffer. */
typedef struct { uint8_t b[RIG_MAX_RAW]; size_t n; } raw_t;
static void put8(raw_t *r, uint8_t x) { r->b[r->n++] = x; }
static void put16(raw_t *r, uint16_t x) { put8(r, (uint8_t)x); put8(r, (uint8_t)(x >> 8)); }
static void put32(raw_t *r, uint32_t x) { put16(r, (uint16_t)x); put16(r, (uint16_t)(x >> 16)); }
static void start(raw_t *r, uint8_t type, uint16_t seq) { r->n = 0; put8(r, type); put16(r, seq); }
static size_t finish(raw_t *r, uint8_t *wire) {
    put16(r, rig_crc16(r->b, r->n));
    return rig_cobs_encode(r->b, r->n, wire);
}

size_t rig_encode_hello(const rig_hello_t *h, uint8_t *wire) {
    raw_t r;
    start(&r, RIG_HELLO, h->seq);
    put8(&r, h->proto_major); put8(&r, h->proto_minor);
    put16(&r, h->watchdog_ms); put16(&r, h->tlm_period_us); put32(&r, h->angle_limit_counts);
    if (h->has_zero) put32(&r, (uint32_t)h->zero_count);
    return finish(&r, wire);
}

size_t rig_encode_hello_ack(const rig_hello_ack_t *a, uint8_t *wire) {
    raw_t r;
    start(&r, RIG_HELLO_ACK, a->seq);
    put8(&r, a->proto_major); put8(&r, a->proto_minor);
    put16(&r, a->fw_version); put16(&r, a->watchdog_ms); put16(&r, a->tlm_period_us);
    put16(&r, a->pulse_min_us); put16(&r, a->pulse_max_us); put16(&r, a->pulse_off_us); put16(&r, a->pwm_hz);
    put32(&r, a->enc_cpr); put8(&r, a->esc_mode); put32(&r, a->board_uid); put32(&r, a->angle_limit_counts);
    return finish(&r, wire);
}

size_t rig_encode_cmd(const rig_cmd_t *c, uint8_t *wire) {
    raw_t r;
    start(&r, RIG_CMD, c->seq);
    put8(&r, c->flags); put16(&r, c->pulse_a_us); put16(&r, c->pulse_b_us);
    return finish(&r, wire);
}

size_t rig_encode_tlm(const rig_tlm_t *t, uint8_t *wire) {
    raw_t r;
    start(&r, RIG_TLM, t->seq);
    put32(&r, t->t_us); put32(&r, (uint32_t)t->enc_count); put16(&r, t->ack_seq);
    put8(&r, t->status); put8(&r, t->rx_err);
    return finish(&r, wire);
}

static uint16_t get16(const uint8_t *p) { return (uint16_t)(p[0] | (p[1] << 8)); }
static uint32_t get32(const uint8_t *p) { return (uint32_t)get16(p) | ((uint32_t)get16(p + 2) << 16); }

uint8_t rig_decode(const uint8_t *wire, size_t len, rig_hello_t *hello, rig_cmd_t *cmd, rig_tlm_t *tlm) {
    uint8_t raw[RIG_MAX_RAW];
    if (len == 0 || len > RIG_MAX_WIRE) return 0;
    size_t n = rig_cobs_decode(wire, len, raw);
    if (n < 5) return 0;
    if (rig_crc16(raw, n - 2) != get16(raw + n - 2)) return 0;
    uint16_t seq = get16(raw + 1);
    const uint8_t *p = raw + 3;
    switch (raw[0]) {
    case RIG_HELLO:
        if ((n != 15 && n != 19) || !hello) return 0;
        hello->seq = seq; hello->proto_major = p[0]; hello->proto_minor = p[1];
        hello->watchdog_ms = get16(p + 2); hello->tlm_period_us = get16(p + 4); hello->angle_limit_counts = get32(p + 6);
        hello->has_zero = n == 19;
        hello->zero_count = n == 19 ? (int32_t)get32(p + 10) : 0;
        return RIG_HELLO;
    case RIG_CMD:
        if (n != 10 || !cmd || (p[0] & (uint8_t)~(RIG_FLAG_ARM | RIG_FLAG_ESTOP))) return 0;
        cmd->seq = seq; cmd->flags = p[0]; cmd->pulse_a_us = get16(p + 1); cmd->pulse_b_us = get16(p + 3);
        return RIG_CMD;
    case RIG_TLM:
        if (n != 17 || !tlm) return 0;
        tlm->seq = seq; tlm->t_us = get32(p); tlm->enc_count = (int32_t)get32(p + 4); tlm->ack_seq = get16(p + 8);
        tlm->status = p[10]; tlm->rx_err = p[11];
        return RIG_TLM;
    default:
        return 0;
    }
}
