/* step_timer.h: timing of REPEATS loops of STEPS simulation steps, shared by
 * bench/fmu_dostep.c and bench/mujoco_step.c so both are measured the same
 * way: CLOCK_MONOTONIC wall time and CLOCK_THREAD_CPUTIME_ID (the CPU time
 * the loop got, which a loaded machine inflates less), a line per loop, then
 * the median and best over loops. Header-only (static functions).
 */
#ifndef DEXHAND_STEP_TIMER_H
#define DEXHAND_STEP_TIMER_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

/* One simulation step at step index k; returns 0 on success. */
typedef int (*step_fn)(void *context, long k);

static double step_timer_clock(clockid_t clock) {
    struct timespec t;
    clock_gettime(clock, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int step_timer_by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double step_timer_median(double *v, int n) {
    qsort(v, (size_t)n, sizeof v[0], step_timer_by_value);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Runs 200 untimed warm-up steps, then REPEATS (1..100) timed loops of
 * STEPS steps of H seconds of simulated time; prints each loop and the
 * median / best wall and CPU rates under LABEL. Returns 0, or 1 when a step
 * failed (reported on stderr). */
static int step_timer_run(const char *label, step_fn step, void *context, long steps, double h,
                          int repeats) {
    long k = 0;
    for (; k < 200; k++) {
        if (step(context, k) != 0) {
            fprintf(stderr, "%s: warm-up step %ld failed\n", label, k);
            return 1;
        }
    }
    double rate[100], cpu_rate[100];
    for (int r = 0; r < repeats; r++) {
        double start = step_timer_clock(CLOCK_MONOTONIC);
        double cpu_start = step_timer_clock(CLOCK_THREAD_CPUTIME_ID);
        for (long i = 0; i < steps; i++, k++) {
            if (step(context, k) != 0) {
                fprintf(stderr, "%s: step %ld failed\n", label, k);
                return 1;
            }
        }
        double elapsed = step_timer_clock(CLOCK_MONOTONIC) - start;
        double cpu = step_timer_clock(CLOCK_THREAD_CPUTIME_ID) - cpu_start;
        rate[r] = (double)steps / elapsed;
        cpu_rate[r] = (double)steps / cpu;
        printf("%s loop %d: %ld steps of %g s in %.3f s wall (%.3f s CPU): %.0f steps/s, "
               "%.2f us/step wall, %.2f us/step CPU\n",
               label, r + 1, steps, h, elapsed, cpu, rate[r], 1e6 / rate[r], 1e6 / cpu_rate[r]);
    }
    double median = step_timer_median(rate, repeats);
    double cpu_median = step_timer_median(cpu_rate, repeats);
    printf("%s wall: median %.0f steps/s (%.2f us/step, %.1fx real time at h = %g s), best %.0f "
           "steps/s (%.2f us/step)\n",
           label, median, 1e6 / median, median * h, h, rate[repeats - 1],
           1e6 / rate[repeats - 1]);
    printf("%s CPU: median %.0f steps/s (%.2f us/step), best %.0f steps/s (%.2f us/step)\n",
           label, cpu_median, 1e6 / cpu_median, cpu_rate[repeats - 1],
           1e6 / cpu_rate[repeats - 1]);
    return 0;
}

#endif
