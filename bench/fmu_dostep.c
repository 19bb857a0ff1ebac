/* fmu_dostep.c: fmi2DoStep throughput of an unpacked FMI 2.0 FMU from C.
 *
 *   fmu_dostep UNPACKED_DIR GUID [STEPS [H [REPEATS]]]
 *
 * dlopens UNPACKED_DIR/binaries/linux64/hand_fmu.so as an importer does,
 * instantiates a co-simulation instance (logger on stderr, resources at
 * file://UNPACKED_DIR/resources), SetupExperiment / EnterInitializationMode /
 * ExitInitializationMode, then times REPEATS (default 5) loops of STEPS
 * (default 5000) fmi2DoStep calls of H seconds (default 0.001) each with
 * clock_gettime (CLOCK_MONOTONIC wall time, and CLOCK_THREAD_CPUTIME_ID, the
 * CPU time the loop got, which a loaded machine inflates less), after 200
 * untimed warm-up steps. Every step must return fmi2OK. Prints steps/s and
 * microseconds per step of every loop, and the median and best over loops. Compiled against the official
 * fmi2Functions.h (fmpy's copy: bench/fmu_dostep.sh).
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"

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

static double clock_s(clockid_t clock) {
    struct timespec t;
    clock_gettime(clock, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: %s UNPACKED_DIR GUID [STEPS [H [REPEATS]]]\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1], *guid = argv[2];
    long steps = argc > 3 ? atol(argv[3]) : 5000;
    double h = argc > 4 ? atof(argv[4]) : 1e-3;
    int repeats = argc > 5 ? atoi(argv[5]) : 5;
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

    double t = 0.0;
    for (int k = 0; k < 200; k++, t += h) {
        if (do_step(c, t, h, fmi2True) != fmi2OK) {
            fprintf(stderr, "fmu_dostep: warm-up step %d failed\n", k);
            return 1;
        }
    }
    double rate[100], cpu_rate[100];
    for (int r = 0; r < repeats; r++) {
        double start = clock_s(CLOCK_MONOTONIC), cpu_start = clock_s(CLOCK_THREAD_CPUTIME_ID);
        for (long k = 0; k < steps; k++) {
            /* t advances by exactly the step the FMU took: t_{k+1} = t_k + h. */
            if (do_step(c, t, h, fmi2True) != fmi2OK) {
                fprintf(stderr, "fmu_dostep: step failed at t = %g\n", t);
                return 1;
            }
            t += h;
        }
        double elapsed = clock_s(CLOCK_MONOTONIC) - start;
        double cpu = clock_s(CLOCK_THREAD_CPUTIME_ID) - cpu_start;
        rate[r] = (double)steps / elapsed;
        cpu_rate[r] = (double)steps / cpu;
        printf("loop %d: %ld steps of %g s in %.3f s wall (%.3f s CPU): %.0f steps/s, "
               "%.1f us/step wall, %.1f us/step CPU\n",
               r + 1, steps, h, elapsed, cpu, rate[r], 1e6 / rate[r], 1e6 / cpu_rate[r]);
    }
    qsort(rate, (size_t)repeats, sizeof rate[0], by_value);
    qsort(cpu_rate, (size_t)repeats, sizeof cpu_rate[0], by_value);
    double median = repeats % 2 ? rate[repeats / 2]
                                : 0.5 * (rate[repeats / 2 - 1] + rate[repeats / 2]);
    double cpu_median = repeats % 2 ? cpu_rate[repeats / 2]
                                    : 0.5 * (cpu_rate[repeats / 2 - 1] + cpu_rate[repeats / 2]);
    printf("wall: median %.0f steps/s (%.1f us/step, %.1fx real time at h = %g s), best %.0f "
           "steps/s (%.1f us/step)\n",
           median, 1e6 / median, median * h, h, rate[repeats - 1], 1e6 / rate[repeats - 1]);
    printf("CPU: median %.0f steps/s (%.1f us/step), best %.0f steps/s (%.1f us/step)\n",
           cpu_median, 1e6 / cpu_median, cpu_rate[repeats - 1], 1e6 / cpu_rate[repeats - 1]);
    terminate(c);
    free_instance(c);
    dlclose(lib);
    return 0;
}
