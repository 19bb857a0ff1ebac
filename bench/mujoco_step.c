/* mujoco_step.c: mj_step throughput of an MJCF model from C, timed like
 * bench/fmu_dostep.c (bench/step_timer.h).
 *
 *   mujoco_step MJCF LABEL euler|implicitfast [STEPS [H [REPEATS]]]
 *
 * Loads MJCF with mj_loadXML, sets the timestep to H (default 0.001 s) and
 * the integrator, disables contacts (mjDSBL_CONTACT: joint limits and the
 * actuators stay), sets every control to the middle of its range, then
 * times REPEATS (default 5) loops of STEPS (default 5000) mj_step calls
 * after 200 untimed ones. Compiled against the headers and libmujoco of the
 * `mujoco` Python package (bench/fmu_dostep.sh).
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>

#include "step_timer.h"

struct scene {
    mjModel *m;
    mjData *d;
};

static int step(void *context, long k) {
    (void)k;
    struct scene *s = context;
    mj_step(s->m, s->d);
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: %s MJCF LABEL euler|implicitfast [STEPS [H [REPEATS]]]\n",
                argv[0]);
        return 2;
    }
    const char *path = argv[1], *label = argv[2], *integrator = argv[3];
    long steps = argc > 4 ? atol(argv[4]) : 5000;
    double h = argc > 5 ? atof(argv[5]) : 1e-3;
    int repeats = argc > 6 ? atoi(argv[6]) : 5;
    if (steps <= 0 || !(h > 0) || repeats <= 0 || repeats > 100) {
        fprintf(stderr, "mujoco_step: bad STEPS, H or REPEATS\n");
        return 2;
    }
    char error[1000] = "";
    mjModel *m = mj_loadXML(path, NULL, error, sizeof error);
    if (!m) {
        fprintf(stderr, "mujoco_step: %s: %s\n", path, error);
        return 1;
    }
    m->opt.timestep = h;
    m->opt.disableflags |= mjDSBL_CONTACT;
    if (strcmp(integrator, "euler") == 0) {
        m->opt.integrator = mjINT_EULER;
    } else if (strcmp(integrator, "implicitfast") == 0) {
        m->opt.integrator = mjINT_IMPLICITFAST;
    } else {
        fprintf(stderr, "mujoco_step: integrator `%s`: expected euler or implicitfast\n",
                integrator);
        return 2;
    }
    mjData *d = mj_makeData(m);
    for (long i = 0; i < (long)m->nu; i++) {
        d->ctrl[i] = m->actuator_ctrllimited[i]
                         ? 0.5 * (m->actuator_ctrlrange[2 * i] + m->actuator_ctrlrange[2 * i + 1])
                         : 0.0;
    }
    printf("%s: MuJoCo %s, nq = %ld, nv = %ld, nu = %ld, %s, timestep %g s, contacts off\n",
           label, mj_versionString(), (long)m->nq, (long)m->nv, (long)m->nu, integrator,
           m->opt.timestep);
    struct scene s = {m, d};
    int status = step_timer_run(label, step, &s, steps, h, repeats);
    for (long i = 0; i < (long)m->nv; i++) {
        if (d->qvel[i] != d->qvel[i]) {
            fprintf(stderr, "mujoco_step: qvel[%ld] is NaN\n", i);
            status = 1;
        }
    }
    mj_deleteData(d);
    mj_deleteModel(m);
    return status;
}
