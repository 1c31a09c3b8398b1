/* weft_set_threads: a count of 1 computes on the calling thread alone (the process never
 * gets a second thread), a count of n starts a pool of n workers, and every count gives the
 * same uv bit for bit. Linux: threads are counted in /proc/self/task. Also built with
 * ThreadSanitizer and run with the installed suppressions (tests/c/tsan.supp). The mesh has more
 * than 16384 faces, so the setup's parallel paths run too. */
#include "weft.h"
#include "check.h"
#include "meshes.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Threads of this process whose name starts with `prefix` (all of them for ""). */
static size_t thread_count_named(const char *prefix) {
    size_t n = 0;
    DIR *dir = opendir("/proc/self/task");
    if (!dir) return 0;
    struct dirent *e;
    while ((e = readdir(dir)) != NULL) {
        if (e->d_name[0] == '.') continue;
        char path[300], name[64] = "";
        snprintf(path, sizeof path, "/proc/self/task/%s/comm", e->d_name);
        FILE *f = fopen(path, "r");
        if (f) {
            if (!fgets(name, sizeof name, f)) name[0] = '\0';
            fclose(f);
        }
        n += strncmp(name, prefix, strlen(prefix)) == 0;
    }
    closedir(dir);
    return n;
}

static size_t thread_count(void) { return thread_count_named(""); }
static size_t weft_workers(void) { return thread_count_named("weft-worker"); }

/* 8 iterations of the default solver on g; the uv (nv x 2) is malloc'ed, NULL on failure. */
static double *flatten(const test_mesh *g) {
    weft_mesh *mesh = NULL;
    weft_solver *solver = NULL;
    double *uv = NULL;
    weft_solver_options o = weft_solver_options_default();
    o.max_iterations = 8;
    weft_report report;
    if (weft_mesh_new(g->positions, g->vertex_count, g->triangles, g->triangle_count, &mesh) ==
            WEFT_OK &&
        weft_solver_new(mesh, NULL, &o, &solver) == WEFT_OK &&
        weft_solver_flatten(solver, &report) == WEFT_OK) {
        uv = (double *)malloc(2 * g->vertex_count * sizeof(double));
        if (weft_solver_get_uv(solver, uv, g->vertex_count) != WEFT_OK) {
            free(uv);
            uv = NULL;
        }
    }
    weft_solver_free(solver);
    weft_mesh_free(mesh);
    return uv;
}

int main(void) {
    test_mesh g = make_grid(120, 70, 1);
    size_t bytes = 2 * g.vertex_count * sizeof(double);
    /* 1 thread (ThreadSanitizer may add its own background thread at any time). */
    size_t base = thread_count();
    CHECK(base >= 1 && weft_workers() == 0, "threads are counted: %zu", base);

    CHECK(weft_set_threads(1) == WEFT_OK, "count 1");
    CHECK(weft_threads() == 1, "weft_threads %zu", weft_threads());
    double *one = flatten(&g);
    CHECK(one != NULL, "flattens with 1 thread");
    CHECK(weft_workers() == 0, "a count of 1 started %zu workers", weft_workers());

    CHECK(weft_set_threads(3) == WEFT_OK, "count 3");
    CHECK(weft_threads() == 3, "weft_threads %zu", weft_threads());
    double *three = flatten(&g);
    CHECK(three != NULL && one != NULL && memcmp(one, three, bytes) == 0,
          "3 threads give the bits of 1");
    CHECK(weft_workers() == 3, "3 workers: %zu", weft_workers());

    CHECK(weft_set_threads(4097) == WEFT_ERR_INVALID_ARGUMENT, "above the limit");
    CHECK(strstr(weft_last_error_message(), "4097") != NULL, "the message names the count");
    CHECK(weft_threads() == 3, "a refused count changes nothing: %zu", weft_threads());

    CHECK(weft_set_threads(0) == WEFT_OK, "automatic");
    CHECK(weft_threads() >= 1, "automatic count %zu", weft_threads());
    double *automatic = flatten(&g);
    CHECK(automatic != NULL && one != NULL && memcmp(one, automatic, bytes) == 0,
          "the automatic count gives the bits of 1");

    free(one);
    free(three);
    free(automatic);
    free_grid(&g);
    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    printf("weft_set_threads: all checks passed\n");
    return 0;
}
