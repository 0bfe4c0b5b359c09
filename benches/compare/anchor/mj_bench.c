// MuJoCo on the seed's chain: times `mj_forward` (no integration step) at one state.
//
// argv[1]: the MJCF file (anchor_models.mjcf: point masses with a placeholder inertia,
// zeroed here after loading, contacts off, no damping or armature).
// stdin: n, q and v in MuJoCo's relative angles (n + 1 each), the cart force f.
// stdout: JSON lines (timing.h), and the accelerations `mj_forward` gives ("udot_rel").
#include <mujoco/mujoco.h>
#include <stdio.h>

#include "timing.h"

struct ctx {
    const mjModel *m;
    mjData *d;
};

static void call_forward(void *c) {
    struct ctx *x = (struct ctx *)c;
    mj_forward(x->m, x->d);
}

int main(int argc, char **argv) {
    if (argc != 2) return 2;
    char err[1000];
    mjModel *m = mj_loadXML(argv[1], NULL, err, sizeof err);
    if (!m) {
        fprintf(stderr, "mj_loadXML: %s\n", err);
        return 1;
    }
    for (int i = 0; i < 3 * m->nbody; i++) m->body_inertia[i] = 0.0;
    mjData *d = mj_makeData(m);
    int n;
    if (scanf("%d", &n) != 1 || n + 1 != m->nv) return 2;
    for (int i = 0; i <= n; i++)
        if (scanf("%lf", &d->qpos[i]) != 1) return 2;
    for (int i = 0; i <= n; i++)
        if (scanf("%lf", &d->qvel[i]) != 1) return 2;
    if (scanf("%lf", &d->qfrc_applied[0]) != 1) return 2;
    struct ctx c = {m, d};
    mj_forward(m, d);
    anchor_print_vec("mujoco", n, "udot_rel", d->qacc, n + 1);
    anchor_time("mujoco_mj_forward", n, call_forward, &c);
    mj_deleteData(d);
    mj_deleteModel(m);
    return 0;
}
