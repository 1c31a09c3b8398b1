/* Call overhead of the C API against the solve it wraps, at ~3k faces.
 *
 *   bench_overhead [nx ny]     (default 40 x 38 -> 3040 faces, a doubly curved patch)
 *
 * Prints: the cost of one boundary crossing (a trivial call, and a failing call that sets
 * the thread-local message), the per-iteration cost of the progress callback, and the
 * time of one flatten through the C API, with the number of C calls it takes. */
#include "weft.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int count_cb(uint32_t iteration, double objective, void *user_data) {
    (void)iteration;
    (void)objective;
    ++*(unsigned long *)user_data;
    return 0;
}

int main(int argc, char **argv) {
    unsigned nx = argc > 2 ? (unsigned)atoi(argv[1]) : 40, ny = argc > 2 ? (unsigned)atoi(argv[2]) : 38;
    size_t nv = (size_t)(nx + 1) * (ny + 1), nt = (size_t)2 * nx * ny;
    double *p = malloc(3 * nv * sizeof *p), *uv = malloc(2 * nv * sizeof *uv);
    uint32_t *t = malloc(3 * nt * sizeof *t);
    for (unsigned j = 0; j <= ny; ++j)
        for (unsigned i = 0; i <= nx; ++i) {
            double x = (double)i / nx - 0.5, y = (double)j / ny - 0.5, *q = p + 3 * (j * (nx + 1) + i);
            q[0] = x; q[1] = y; q[2] = 0.3 * (x * x - y * y); /* saddle, like pringles */
        }
    size_t k = 0;
    for (unsigned j = 0; j < ny; ++j)
        for (unsigned i = 0; i < nx; ++i) {
            uint32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            t[k++] = a; t[k++] = b; t[k++] = d; t[k++] = a; t[k++] = d; t[k++] = c;
        }
    weft_mesh *mesh = NULL;
    if (weft_mesh_new(p, nv, t, nt, &mesh) != WEFT_OK) return 1;

    const int calls = 2000000;
    volatile size_t sink = 0;
    double t0 = now();
    for (int i = 0; i < calls; ++i) sink += weft_mesh_vertex_count(mesh);
    double trivial_ns = (now() - t0) / calls * 1e9;
    t0 = now();
    for (int i = 0; i < calls / 10; ++i) sink += (size_t)weft_mesh_validate(NULL);
    double failing_ns = (now() - t0) / (calls / 10) * 1e9;

    const int runs = 5;
    double best_plain = 1e30, best_cb = 1e30;
    unsigned iterations = 0;
    unsigned long cb_calls = 0;
    for (int r = 0; r < 2 * runs; ++r) {
        weft_solver_options o = weft_solver_options_default();
        if (r % 2) {
            o.progress = count_cb;
            o.user_data = &cb_calls;
        }
        weft_solver *s = NULL;
        weft_report rep;
        double s0 = now();
        if (weft_solver_new(mesh, NULL, &o, &s) != WEFT_OK || weft_solver_flatten(s, &rep) != WEFT_OK ||
            weft_solver_get_uv(s, uv, nv) != WEFT_OK)
            return 1;
        double el = now() - s0;
        weft_solver_free(s);
        iterations = rep.iterations;
        if (r % 2) best_cb = el < best_cb ? el : best_cb;
        else best_plain = el < best_plain ? el : best_plain;
    }
    /* 4 C calls per flatten (new, flatten, get_uv, free) + 1 callback per iteration. */
    double overhead_s = 4 * trivial_ns * 1e-9;
    printf("mesh: %zu vertices, %zu faces; flatten: %u iterations\n", nv, nt, iterations);
    printf("trivial call (weft_mesh_vertex_count):        %8.1f ns\n", trivial_ns);
    printf("failing call (NULL -> status + message):      %8.1f ns\n", failing_ns);
    printf("solve via C API (new+flatten+get_uv+free):    %8.3f ms (best of %d)\n", best_plain * 1e3, runs);
    printf("same with a progress callback:                %8.3f ms (best of %d), callback calls %lu\n", best_cb * 1e3,
           runs, cb_calls);
    printf("boundary overhead per solve (4 calls):        %8.1f ns = %.2e of the solve\n", overhead_s * 1e9,
           overhead_s / best_plain);
    printf("(sink %zu)\n", (size_t)(sink & 1));
    weft_mesh_free(mesh);
    free(p);
    free(uv);
    free(t);
    return 0;
}
