/* libFuzzer target for the firmware's protocol decoder (rig_protocol.c), fed as the firmware
 * feeds it: the input is a byte stream split at 0x00 into frames, each handed to rig_decode
 * with the firmware's buffer size. A decoded frame must re-encode to a frame that decodes to
 * the same fields (the round trip); ASan and UBSan watch every access.
 * Build and run: run.sh (clang -fsanitize=fuzzer,address,undefined). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rig_protocol.h"

static void check_round_trip(uint8_t type, const rig_hello_t *h, const rig_cmd_t *c, const rig_tlm_t *t) {
    uint8_t wire[RIG_MAX_WIRE + 1];
    size_t n = 0;
    rig_hello_t h2;
    rig_cmd_t c2;
    rig_tlm_t t2;
    memset(&h2, 0, sizeof h2);
    if (type == RIG_HELLO) n = rig_encode_hello(h, wire);
    if (type == RIG_CMD) n = rig_encode_cmd(c, wire);
    if (type == RIG_TLM) n = rig_encode_tlm(t, wire);
    if (n == 0 || wire[n - 1] != 0) abort();
    if (rig_decode(wire, n - 1, &h2, &c2, &t2) != type) abort();
    if (type == RIG_HELLO && (h2.seq != h->seq || h2.watchdog_ms != h->watchdog_ms || h2.tlm_period_us != h->tlm_period_us
                              || h2.angle_limit_counts != h->angle_limit_counts || h2.has_zero != h->has_zero
                              || h2.zero_count != h->zero_count))
        abort();
    if (type == RIG_CMD && (c2.seq != c->seq || c2.flags != c->flags || c2.pulse_a_us != c->pulse_a_us
                            || c2.pulse_b_us != c->pulse_b_us))
        abort();
    if (type == RIG_TLM && (t2.seq != t->seq || t2.t_us != t->t_us || t2.enc_count != t->enc_count
                            || t2.ack_seq != t->ack_seq || t2.status != t->status || t2.rx_err != t->rx_err))
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    uint8_t frame[RIG_MAX_WIRE];
    size_t len = 0;
    for (size_t i = 0; i < size; i++) {
        if (data[i] != 0) {
            if (len < sizeof frame) frame[len++] = data[i];
            continue;
        }
        if (len > 0) {
            /* An exact-size heap copy: ASan sees any read past the frame. */
            uint8_t *f = malloc(len);
            if (!f) return 0;
            memcpy(f, frame, len);
            rig_hello_t h;
            rig_cmd_t c;
            rig_tlm_t t;
            uint8_t type = rig_decode(f, len, &h, &c, &t);
            if (type != 0) check_round_trip(type, &h, &c, &t);
            free(f);
        }
        len = 0;
    }
    return 0;
}
