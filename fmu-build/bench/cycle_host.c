/* A C host for counting a step's instructions (BENCHMARKS.md's "Where a step's time goes"):
 * opens one FMI 2.0 Co-Simulation binary, initialises an instance and runs N cycles of
 * fmi2SetReal (the inputs, new values every cycle) + fmi2DoStep + fmi2GetReal (the outputs).
 * It holds nothing but the calls, so that callgrind's per-function counts of one run divide by N
 * into instructions per call:
 *
 *   cc -O2 -o cycle_host fmu-build/bench/cycle_host.c -ldl -lm
 *   valgrind --tool=callgrind ./cycle_host BINARY.so GUID N IN_VRS OUT_VRS
 *   callgrind_annotate --inclusive=yes callgrind.out.PID | grep -E 'fmi2(SetReal|DoStep|GetReal)'
 *
 * IN_VRS and OUT_VRS are comma-separated value references ("0,1,2" and "3,4,5" for the
 * AeroPendulum's u, u_dist, tau_d and theta, thetadot, thetaddot). Types as fmi2FunctionTypes.h. */

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef int (*SetReal)(fmi2Component, const unsigned *, size_t, const double *);
typedef int (*GetReal)(fmi2Component, const unsigned *, size_t, double *);
typedef int (*DoStep)(fmi2Component, double, double, int);
typedef fmi2Component (*Instantiate)(const char *, int, const char *, const char *, const void *, int, int);
typedef int (*SetupExperiment)(fmi2Component, int, double, double, int, double);
typedef int (*Call)(fmi2Component);

static void quiet(void *env, const char *name, int status, const char *category, const char *msg, ...) {
    (void)env, (void)name, (void)status, (void)category, (void)msg;
}

static struct {
    void *logger, *allocate, *free, *step_finished, *env;
} callbacks = {(void *)quiet, NULL, NULL, NULL, NULL};

/* Parses "a,b,c" into vrs (at most 16); returns the count. */
static size_t parse_vrs(const char *list, unsigned *vrs) {
    size_t n = 0;
    for (const char *p = list; *p && n < 16; n++) {
        vrs[n] = (unsigned)strtoul(p, (char **)&p, 10);
        if (*p == ',') p++;
    }
    return n;
}

int main(int argc, char **argv) {
    if (argc != 6) {
        fprintf(stderr, "usage: %s BINARY.so GUID N IN_VRS OUT_VRS\n", argv[0]);
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW);
    if (!lib) {
        fprintf(stderr, "%s\n", dlerror());
        return 1;
    }
    long n = atol(argv[3]);
    unsigned in_vrs[16], out_vrs[16];
    size_t nin = parse_vrs(argv[4], in_vrs), nout = parse_vrs(argv[5], out_vrs);
    fmi2Component c = ((Instantiate)dlsym(lib, "fmi2Instantiate"))("cycle", 1, argv[2], NULL, &callbacks, 0, 0);
    if (!c || ((SetupExperiment)dlsym(lib, "fmi2SetupExperiment"))(c, 0, 0.0, 0.0, 0, 0.0) ||
        ((Call)dlsym(lib, "fmi2EnterInitializationMode"))(c) || ((Call)dlsym(lib, "fmi2ExitInitializationMode"))(c)) {
        fprintf(stderr, "initialisation failed\n");
        return 1;
    }
    SetReal set = (SetReal)dlsym(lib, "fmi2SetReal");
    GetReal get = (GetReal)dlsym(lib, "fmi2GetReal");
    DoStep step = (DoStep)dlsym(lib, "fmi2DoStep");
    double in[16], out[16], t = 0.0, sum = 0.0;
    for (long k = 0; k < n; k++) {
        /* Inputs that change every cycle (small, inside every input's range). */
        for (size_t i = 0; i < nin; i++) in[i] = 0.01 * (double)((k + (long)i) % 7);
        if (set(c, in_vrs, nin, in) || step(c, t, 0.002, 1) || get(c, out_vrs, nout, out)) {
            fprintf(stderr, "a call failed at cycle %ld\n", k);
            return 1;
        }
        t += 0.002;
        sum += out[0];
    }
    fprintf(stderr, "%ld cycles, sum of the first output %g\n", n, sum);
    return 0;
}
