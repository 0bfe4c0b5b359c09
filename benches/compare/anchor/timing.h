// Shared timing loop of the anchor's C and C++ benchmarks (benches/compare/anchor_time.py).
//
// A batch is K calls of the function under test, K doubled until a batch takes at least
// 2 ms; then BATCHES batches are timed with CLOCK_MONOTONIC and the median and the fastest
// batch, in ns per call, are printed as one JSON line:
//   {"engine": ..., "n": ..., "median_ns": ..., "min_ns": ..., "calls_per_batch": K, "batches": B}
#ifndef ANCHOR_TIMING_H
#define ANCHOR_TIMING_H
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define ANCHOR_BATCHES 51

static double anchor_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int anchor_cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

// Time `call(ctx)`; prints the JSON line for `engine` at `n` links.
static void anchor_time(const char *engine, int n, void (*call)(void *), void *ctx) {
    long k = 1;
    for (;;) {
        double t0 = anchor_now();
        for (long i = 0; i < k; i++) call(ctx);
        if (anchor_now() - t0 >= 2e6 || k >= (1L << 30)) break;
        k *= 2;
    }
    double per[ANCHOR_BATCHES];
    for (int b = 0; b < ANCHOR_BATCHES; b++) {
        double t0 = anchor_now();
        for (long i = 0; i < k; i++) call(ctx);
        per[b] = (anchor_now() - t0) / (double)k;
    }
    qsort(per, ANCHOR_BATCHES, sizeof per[0], anchor_cmp);
    printf("{\"engine\": \"%s\", \"n\": %d, \"median_ns\": %.1f, \"min_ns\": %.1f, "
           "\"calls_per_batch\": %ld, \"batches\": %d}\n",
           engine, n, per[ANCHOR_BATCHES / 2], per[0], k, ANCHOR_BATCHES);
    fflush(stdout);
}

// Print a vector as a JSON line {"engine": ..., "n": ..., "<what>": [...]}.
static void anchor_print_vec(const char *engine, int n, const char *what, const double *v, int len) {
    printf("{\"engine\": \"%s\", \"n\": %d, \"%s\": [", engine, n, what);
    for (int i = 0; i < len; i++) printf("%s%.17g", i ? ", " : "", v[i]);
    printf("]}\n");
    fflush(stdout);
}
#endif
