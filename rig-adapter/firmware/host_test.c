/* Host build of the firmware's protocol code: encodes and decodes the golden frames of
 * ../tests/golden_frames.txt (the same file the Rust codec is tested against) byte for
 * byte. Usage: host_test GOLDEN_FILE. Prints "N passed, M failed". */
#include <stdio.h>
#include <string.h>
#include "rig_firmware/rig_protocol.h"

static int passed, failed;

static void check(int ok, const char *what) {
    if (ok) passed++; else { failed++; fprintf(stderr, "FAIL: %s\n", what); }
}

static size_t golden(const char *file, const char *name, uint8_t *out) {
    FILE *f = fopen(file, "r");
    char line[512];
    size_t n = 0;
    if (!f) return 0;
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, name, strlen(name)) != 0 || line[strlen(name)] != ' ') continue;
        char *hex = strrchr(line, '|');
        if (!hex) break;
        hex++;
        while (*hex == ' ') hex++;
        unsigned v;
        while (sscanf(hex, "%2x", &v) == 1) { out[n++] = (uint8_t)v; hex += 2; }
        break;
    }
    fclose(f);
    return n;
}

int main(int argc, char **argv) {
    if (argc < 2) { fprintf(stderr, "usage: host_test GOLDEN_FILE\n"); return 2; }
    uint8_t want[80], got[80];
    size_t wn, gn;
    check(rig_crc16((const uint8_t *)"123456789", 9) == 0x6F91, "crc check value");

    rig_hello_t h = {1, 1, 0, 100, 2000, 0, 0, 0}, hd;
    wn = golden(argv[1], "hello", want);
    gn = rig_encode_hello(&h, got);
    check(wn == 17 && gn == wn && memcmp(want, got, wn) == 0, "hello encodes to the golden bytes");
    check(rig_decode(want, wn - 1, &hd, NULL, NULL) == RIG_HELLO && hd.seq == 1 && hd.proto_major == 1 && hd.proto_minor == 0
              && hd.watchdog_ms == 100 && hd.tlm_period_us == 2000 && hd.angle_limit_counts == 0 && !hd.has_zero,
          "hello decodes");

    rig_hello_t hz = {2, 1, 1, 100, 2000, 467, 1, -37};
    wn = golden(argv[1], "hello_zero", want);
    gn = rig_encode_hello(&hz, got);
    check(wn == 21 && gn == wn && memcmp(want, got, wn) == 0, "hello with a zero (1.1) encodes to the golden bytes");
    check(rig_decode(want, wn - 1, &hd, NULL, NULL) == RIG_HELLO && hd.has_zero && hd.zero_count == -37
              && hd.angle_limit_counts == 467, "hello with a zero decodes");

    rig_cmd_t c = {0x0203, RIG_FLAG_ARM, 1500, 1000}, cd;
    wn = golden(argv[1], "cmd", want);
    gn = rig_encode_cmd(&c, got);
    check(wn == 12 && gn == wn && memcmp(want, got, wn) == 0, "cmd encodes to the golden bytes");
    check(rig_decode(want, wn - 1, NULL, &cd, NULL) == RIG_CMD && cd.seq == c.seq && cd.flags == c.flags
              && cd.pulse_a_us == 1500 && cd.pulse_b_us == 1000, "cmd decodes");

    rig_tlm_t t = {7, 123456, -42, 5, RIG_ST_ARMED, 0}, td;
    wn = golden(argv[1], "tlm", want);
    gn = rig_encode_tlm(&t, got);
    check(wn == 19 && gn == wn && memcmp(want, got, wn) == 0, "tlm encodes to the golden bytes");
    check(rig_decode(want, wn - 1, NULL, NULL, &td) == RIG_TLM && td.enc_count == -42 && td.t_us == 123456, "tlm decodes");

    /* A flipped byte and reserved flag bits are dropped. */
    memcpy(got, want, wn);
    got[5] ^= 0x10;
    check(rig_decode(got, wn - 1, NULL, NULL, &td) == 0, "corrupt tlm is dropped");
    rig_cmd_t bad = {1, 0x04, 1000, 1000};
    gn = rig_encode_cmd(&bad, got);
    check(rig_decode(got, gn - 1, NULL, &cd, NULL) == 0, "reserved flag bits are dropped");

    rig_hello_ack_t a = {9, 1, 0, 3, 100, 2000, 1000, 2000, 1000, 400, 2400, 0, 0xDEADBEEF, 600};
    check(rig_encode_hello_ack(&a, got) == 36, "hello_ack is 36 bytes on the wire");

    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
