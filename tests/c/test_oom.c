/* Out of memory is a status, not an abort: in a child process whose address space is
 * limited (setrlimit RLIMIT_AS a little above what it already uses), weft_mesh_new of a
 * mesh whose copy does not fit, and weft_solver_new of a mesh that fits but whose solver
 * does not, return WEFT_ERR_OUT_OF_MEMORY with a message saying what could not be
 * allocated; a small mesh still flattens in the same process afterwards. The parent checks
 * that the child exited normally (no SIGABRT, no "memory allocation failed" abort). Run
 * plain only: the sanitizers and valgrind reserve address space of their own. */
#include "weft.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "meshes.h"

/* The address space this process maps now, in bytes (/proc/self/statm, first field). */
static size_t mapped_bytes(void) {
    FILE *f = fopen("/proc/self/statm", "r");
    unsigned long pages = 0;
    if (f) {
        if (fscanf(f, "%lu", &pages) != 1) pages = 0;
        fclose(f);
    }
    return (size_t)pages * (size_t)sysconf(_SC_PAGESIZE);
}

/* Limits the address space to what is mapped now plus `headroom` bytes (soft limit only,
 * so it can be raised again). */
static int limit_to(size_t headroom) {
    struct rlimit r;
    if (getrlimit(RLIMIT_AS, &r) != 0) return -1;
    r.rlim_cur = (rlim_t)(mapped_bytes() + headroom);
    return setrlimit(RLIMIT_AS, &r);
}

static int child(void) {
    /* One thread: no pool (whose stacks and malloc arenas would take address space). */
    CHECK(weft_set_threads(1) == WEFT_OK, "set_threads");
    /* Warm up what a first call sets up once (the panic hook, the last-error slot). */
    weft_mesh *m = NULL;
    CHECK(weft_mesh_new(NULL, 0, NULL, 0, &m) != WEFT_OK, "warm up");

    test_mesh big = make_grid(400, 400, 1); /* 160801 vertices, 320000 faces: 3.9 + 3.8 MB */
    size_t copy = big.vertex_count * 3 * sizeof(double) + big.triangle_count * 3 * sizeof(uint32_t);

    /* 1. The mesh copy does not fit. */
    CHECK(limit_to(copy / 4) == 0, "setrlimit");
    EXPECT(weft_mesh_new(big.positions, big.vertex_count, big.triangles, big.triangle_count, &m),
           WEFT_ERR_OUT_OF_MEMORY, "out of memory", "mesh");
    CHECK(m == NULL, "no mesh on failure");

    /* 2. The mesh fits, its solver (hundreds of MB) does not. */
    CHECK(limit_to(4 * copy + ((size_t)16 << 20)) == 0, "setrlimit");
    weft_status s = weft_mesh_new(big.positions, big.vertex_count, big.triangles, big.triangle_count, &m);
    CHECK(s == WEFT_OK, "the mesh fits: %s", weft_status_name(s));
    weft_solver *solver = NULL;
    EXPECT(weft_solver_new(m, NULL, NULL, &solver), WEFT_ERR_OUT_OF_MEMORY, "out of memory", "bytes");
    CHECK(solver == NULL, "no solver on failure");
    printf("refused: %s\n", weft_last_error_message());
    weft_mesh_free(m);
    free_grid(&big);

    /* 3. The process is fine: a small mesh flattens under the same limit. */
    test_mesh small = make_grid(8, 8, 1);
    m = NULL;
    CHECK(weft_mesh_new(small.positions, small.vertex_count, small.triangles, small.triangle_count, &m) == WEFT_OK,
          "small mesh");
    weft_report r;
    CHECK(weft_solver_new(m, NULL, NULL, &solver) == WEFT_OK && weft_solver_flatten(solver, &r) == WEFT_OK &&
              r.error_avg < 1e-6,
          "the small mesh flattens (a developable cylinder patch: error_avg %g)", r.error_avg);
    weft_solver_free(solver);
    weft_mesh_free(m);
    free_grid(&small);
    printf("%d checks, %d failures\n", checks, failures);
    fflush(stdout);
    return failures == 0 ? 0 : 1;
}

int main(void) {
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0) {
        perror("fork");
        return 1;
    }
    if (pid == 0) _exit(child());
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) {
        perror("waitpid");
        return 1;
    }
    if (WIFSIGNALED(status)) {
        fprintf(stderr, "the child was killed by signal %d (an abort on allocation failure?)\n", WTERMSIG(status));
        return 1;
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "the child failed (exit %d)\n", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
        return 1;
    }
    printf("out of memory reported as a status, no abort\n");
    return 0;
}
