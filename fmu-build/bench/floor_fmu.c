/* The floor of a co-simulation step's cost (`fmu-build bench`, BENCHMARKS.md): a minimal
 * FMI 2.0 Co-Simulation FMU, in C, with NIN Real inputs (value references 0..NIN-1) and NOUT
 * Real outputs (NIN..NIN+NOUT-1), that does only what every honest boundary does on each
 * call: check the handle (null, magic) and the state, check every value reference against
 * the bounds and every set value for finiteness before copying anything, and copy values in
 * and out. Its step does no arithmetic beyond making each output depend on the inputs, so
 * set + step + get through it is what the boundary alone costs; the bench compiles it with
 * `cc -O2` once per input/output shape of our FMUs and calls it from the same C host.
 *
 * Only the functions the C host calls are here (instantiate, setup, enter and exit
 * initialisation, set and get Real, do step, free); the types are those of
 * fmi2TypesPlatform.h and fmi2FunctionTypes.h. */

#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#ifndef NIN
#error "compile with -DNIN=<inputs> -DNOUT=<outputs>"
#endif

#define FMI2_EXPORT __attribute__((visibility("default")))
#define MAGIC 0x464c4f4f52464d55ULL /* "FLOORFMU" */

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef const char *fmi2String;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Boolean;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;

enum State { INSTANTIATED = 1, INITIALIZATION = 2, STEP_COMPLETE = 4 };

typedef struct {
    unsigned long long magic;
    int state;
    double time;
    /* NIN may be 0 (the signal source has no input): keep the array non-empty. */
    double u[NIN > 0 ? NIN : 1];
    double y[NOUT];
} Instance;

static Instance *checked(fmi2Component c, int allowed) {
    Instance *inst = (Instance *)c;
    if (inst == NULL || inst->magic != MAGIC || (inst->state & allowed) == 0) {
        return NULL;
    }
    return inst;
}

FMI2_EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                                          const void *callbacks, fmi2Boolean visible, fmi2Boolean logging) {
    (void)resources;
    (void)visible;
    (void)logging;
    if (name == NULL || guid == NULL || callbacks == NULL || type != fmi2CoSimulation) {
        return NULL;
    }
    Instance *inst = calloc(1, sizeof(Instance));
    if (inst != NULL) {
        inst->magic = MAGIC;
        inst->state = INSTANTIATED;
    }
    return inst;
}

FMI2_EXPORT void fmi2FreeInstance(fmi2Component c) {
    Instance *inst = checked(c, INSTANTIATED | INITIALIZATION | STEP_COMPLETE);
    if (inst != NULL) {
        inst->magic = 0;
        free(inst);
    }
}

FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                                           fmi2Boolean stop_defined, fmi2Real stop) {
    (void)tol_defined;
    (void)tol;
    (void)stop_defined;
    (void)stop;
    Instance *inst = checked(c, INSTANTIATED);
    if (inst == NULL || !isfinite(start)) {
        return fmi2Error;
    }
    inst->time = start;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Instance *inst = checked(c, INSTANTIATED);
    if (inst == NULL) {
        return fmi2Error;
    }
    inst->state = INITIALIZATION;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *inst = checked(c, INITIALIZATION);
    if (inst == NULL) {
        return fmi2Error;
    }
    inst->state = STEP_COMPLETE;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                   const fmi2Real value[]) {
    Instance *inst = checked(c, INSTANTIATED | INITIALIZATION | STEP_COMPLETE);
    if (inst == NULL || (nvr > 0 && (vr == NULL || value == NULL))) {
        return fmi2Error;
    }
    /* Every reference and value checked before anything is set: a refused call changes nothing. */
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= NIN || !isfinite(value[i])) {
            return fmi2Error;
        }
    }
    for (size_t i = 0; i < nvr; i++) {
        inst->u[vr[i]] = value[i];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    Instance *inst = checked(c, INITIALIZATION | STEP_COMPLETE);
    if (inst == NULL || (nvr > 0 && (vr == NULL || value == NULL))) {
        return fmi2Error;
    }
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= NIN + NOUT) {
            return fmi2Error;
        }
    }
    for (size_t i = 0; i < nvr; i++) {
        value[i] = vr[i] < NIN ? inst->u[vr[i]] : inst->y[vr[i] - NIN];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    (void)no_prior;
    Instance *inst = checked(c, STEP_COMPLETE);
    if (inst == NULL || !isfinite(t) || !(h > 0.0)) {
        return fmi2Error;
    }
    for (int k = 0; k < NOUT; k++) {
        inst->y[k] = NIN > 0 ? inst->u[k % (NIN > 0 ? NIN : 1)] : t;
    }
    inst->time = t + h;
    return fmi2OK;
}
