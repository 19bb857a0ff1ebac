/* fmu_dostep.c: fmi2DoStep throughput of an unpacked FMI 2.0 FMU from C.
 *
 *   fmu_dostep UNPACKED_DIR GUID LABEL [STEPS [H [REPEATS]]]
 *
 * dlopens UNPACKED_DIR/binaries/linux64/hand_fmu.so as an importer does,
 * instantiates a co-simulation instance (logger on stderr, resources at
 * file://UNPACKED_DIR/resources), SetupExperiment / EnterInitializationMode /
 * ExitInitializationMode, then times REPEATS (default 5) loops of STEPS
 * (default 5000) fmi2DoStep calls of H seconds (default 0.001) each after 200
 * untimed ones (bench/step_timer.h). Every step must return fmi2OK.
 * Compiled against the official fmi2Functions.h (fmpy's copy:
 * bench/fmu_dostep.sh).
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "fmi2Functions.h"
#include "step_timer.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s %d %s] ", name, (int)status, category);
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

static void *need(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "fmu_dostep: %s missing: %s\n", name, dlerror());
        exit(1);
    }
    return f;
}

struct instance {
    fmi2DoStepTYPE *do_step;
    fmi2Component c;
    double h;
};

/* Step k runs from t_k = k h: the communication point the FMU is at. */
static int step(void *context, long k) {
    struct instance *s = context;
    return s->do_step(s->c, (double)k * s->h, s->h, fmi2True) != fmi2OK;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: %s UNPACKED_DIR GUID LABEL [STEPS [H [REPEATS]]]\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1], *guid = argv[2], *label = argv[3];
    long steps = argc > 4 ? atol(argv[4]) : 5000;
    double h = argc > 5 ? atof(argv[5]) : 1e-3;
    int repeats = argc > 6 ? atoi(argv[6]) : 5;
    if (steps <= 0 || !(h > 0) || repeats <= 0 || repeats > 100) {
        fprintf(stderr, "fmu_dostep: bad STEPS, H or REPEATS\n");
        return 2;
    }

    char path[4096], uri[4096];
    snprintf(path, sizeof path, "%s/binaries/linux64/hand_fmu.so", dir);
    snprintf(uri, sizeof uri, "file://%s/resources", dir);
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "fmu_dostep: %s\n", dlerror());
        return 1;
    }
    fmi2InstantiateTYPE *instantiate = (fmi2InstantiateTYPE *)need(lib, "fmi2Instantiate");
    fmi2SetupExperimentTYPE *setup = (fmi2SetupExperimentTYPE *)need(lib, "fmi2SetupExperiment");
    fmi2EnterInitializationModeTYPE *enter =
        (fmi2EnterInitializationModeTYPE *)need(lib, "fmi2EnterInitializationMode");
    fmi2ExitInitializationModeTYPE *exit_init =
        (fmi2ExitInitializationModeTYPE *)need(lib, "fmi2ExitInitializationMode");
    fmi2DoStepTYPE *do_step = (fmi2DoStepTYPE *)need(lib, "fmi2DoStep");
    fmi2TerminateTYPE *terminate = (fmi2TerminateTYPE *)need(lib, "fmi2Terminate");
    fmi2FreeInstanceTYPE *free_instance = (fmi2FreeInstanceTYPE *)need(lib, "fmi2FreeInstance");

    const fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2Component c = instantiate("bench", fmi2CoSimulation, guid, uri, &callbacks, fmi2False,
                                  fmi2False);
    if (!c) {
        fprintf(stderr, "fmu_dostep: fmi2Instantiate failed\n");
        return 1;
    }
    if (setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK || enter(c) != fmi2OK ||
        exit_init(c) != fmi2OK) {
        fprintf(stderr, "fmu_dostep: initialization failed\n");
        return 1;
    }
    struct instance s = {do_step, c, h};
    int status = step_timer_run(label, step, &s, steps, h, repeats);
    terminate(c);
    free_instance(c);
    dlclose(lib);
    return status;
}
