/* weft after fork(): the parent computes once (so its worker pool exists), then a child and
 * a grandchild compute the same things again, each under alarm() so that a hang (the pool's
 * threads do not survive fork) ends as SIGALRM instead of blocking ctest. Every result of
 * the children must equal the parent's bit for bit: validation, flattening (uv, error
 * summary, per-face metrics), isolines and a deformation. The mesh has more than 16384
 * faces, so the setup's parallel paths run too. The parent computes again at the end.
 * Usage: weft_c_fork [TIMEOUT_SECONDS]   (default 120) */
#include "weft.h"
#include "meshes.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

static unsigned timeout_seconds = 120;

/* What one process computes; compared bit for bit with memcmp. */
typedef struct results {
    size_t nv, nt, isoline_points;
    double *uv;              /* nv x 2 */
    weft_face_metrics *faces; /* nt */
    double *isolines;        /* isoline_points x 3, all polylines in order */
    double *deformed;        /* nv x 3 */
    weft_error_summary summary;
    uint32_t iterations;
} results;

static void free_results(results *r) {
    free(r->uv);
    free(r->faces);
    free(r->isolines);
    free(r->deformed);
    memset(r, 0, sizeof *r);
}

#define TRY(call)                                                                          \
    do {                                                                                   \
        weft_status s_ = (call);                                                           \
        if (s_ != WEFT_OK) {                                                               \
            fprintf(stderr, "[pid %ld] %s: %s (%s)\n", (long)getpid(), #call,              \
                    weft_status_name(s_), weft_last_error_message());                      \
            return 0;                                                                      \
        }                                                                                  \
    } while (0)

/* Validates, flattens (30 iterations at most), measures, traces isolines and deforms the
 * flattening under gravity with its first row of vertices held. 1 on success. */
static int compute(const test_mesh *g, results *r) {
    memset(r, 0, sizeof *r);
    weft_mesh *mesh = NULL;
    weft_solver *solver = NULL;
    weft_polylines *lines = NULL;
    weft_deformer *deformer = NULL;
    TRY(weft_mesh_new(g->positions, g->vertex_count, g->triangles, g->triangle_count, &mesh));
    TRY(weft_mesh_validate(mesh));
    weft_solver_options options = weft_solver_options_default();
    options.max_iterations = 30;
    TRY(weft_solver_new(mesh, NULL, &options, &solver));
    weft_report report;
    TRY(weft_solver_flatten(solver, &report));
    r->iterations = report.iterations;
    r->nv = g->vertex_count;
    r->nt = g->triangle_count;
    r->uv = (double *)malloc(2 * r->nv * sizeof(double));
    r->faces = (weft_face_metrics *)malloc(r->nt * sizeof(weft_face_metrics));
    TRY(weft_solver_get_uv(solver, r->uv, r->nv));
    TRY(weft_solver_error(solver, &r->summary));
    TRY(weft_solver_face_metrics(solver, r->faces, r->nt));

    TRY(weft_isolines_from_solver(solver, WEFT_AXIS_BOTH, 0.05, 0.0, &lines));
    size_t count = weft_polylines_count(lines);
    for (size_t k = 0; k < count; ++k) r->isoline_points += weft_polylines_length(lines, k);
    r->isolines = (double *)malloc((3 * r->isoline_points + 1) * sizeof(double));
    size_t at = 0;
    for (size_t k = 0; k < count; ++k) {
        size_t n = weft_polylines_length(lines, k);
        TRY(weft_polylines_points_3d(lines, k, r->isolines + 3 * at, n));
        at += n;
    }

    weft_deformer_options dopt = weft_deformer_options_default();
    dopt.gravity[2] = -9.81;
    dopt.max_iterations = 5;
    TRY(weft_deformer_new(mesh, r->uv, r->nv, &dopt, &deformer));
    uint32_t row = (uint32_t)(r->nv / 71); /* make_grid(nx, 70): nx + 1 vertices per row */
    uint32_t *handles = (uint32_t *)malloc(row * sizeof(uint32_t));
    double *targets = (double *)malloc(3 * (size_t)row * sizeof(double));
    for (uint32_t v = 0; v < row; ++v) {
        handles[v] = v;
        memcpy(targets + 3 * v, g->positions + 3 * v, 3 * sizeof(double));
    }
    weft_status hs = weft_deformer_set_handles(deformer, handles, targets, row);
    free(handles);
    free(targets);
    TRY(hs);
    TRY(weft_deformer_step(deformer, 5, NULL));
    r->deformed = (double *)malloc(3 * r->nv * sizeof(double));
    TRY(weft_deformer_get_positions(deformer, r->deformed, r->nv));

    weft_deformer_free(deformer);
    weft_polylines_free(lines);
    weft_solver_free(solver);
    weft_mesh_free(mesh);
    return 1;
}

/* Whether two doubles have the same bits. */
static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* 0 when `got` equals `want` bit for bit, else 1 (what differs is printed). */
static int compare(const char *who, const results *want, const results *got) {
    int bad = 0;
#define SAME(field, bytes)                                                                 \
    if (memcmp(want->field, got->field, (bytes)) != 0) {                                   \
        fprintf(stderr, "%s: %s differs from the parent's\n", who, #field);                \
        bad = 1;                                                                           \
    }
    if (want->iterations != got->iterations || want->isoline_points != got->isoline_points) {
        fprintf(stderr, "%s: %u iterations and %zu isoline points, the parent %u and %zu\n", who,
                got->iterations, got->isoline_points, want->iterations, want->isoline_points);
        return 1;
    }
    SAME(uv, 2 * want->nv * sizeof(double));
    SAME(isolines, 3 * want->isoline_points * sizeof(double));
    SAME(deformed, 3 * want->nv * sizeof(double));
#undef SAME
    /* Field by field: the structs have padding. */
    for (size_t t = 0; t < want->nt; ++t) {
        const weft_face_metrics *a = &want->faces[t], *b = &got->faces[t];
        if (!same(a->error, b->error) || !same(a->stretch_u, b->stretch_u) || !same(a->stretch_v, b->stretch_v) ||
            !same(a->yarn_angle_deg, b->yarn_angle_deg) || !same(a->shear_deg, b->shear_deg) || a->flipped != b->flipped) {
            fprintf(stderr, "%s: the metrics of face %zu differ from the parent's\n", who, t);
            bad = 1;
            break;
        }
    }
    const weft_error_summary *a = &want->summary, *b = &got->summary;
    if (!same(a->error_sum, b->error_sum) || !same(a->error_avg, b->error_avg) || !same(a->face_min, b->face_min) ||
        !same(a->face_max, b->face_max) || a->flipped != b->flipped || !same(a->max_shear_deg, b->max_shear_deg)) {
        fprintf(stderr, "%s: the error summary differs from the parent's\n", who);
        bad = 1;
    }
    return bad;
}

/* In a forked child: compute under alarm() and compare; `depth` > 1 forks again first. */
static int child(const test_mesh *g, const results *want, int depth);

/* Forks, runs `child` there and reports how it ended: 0 when it matched. */
static int run_child(const test_mesh *g, const results *want, int depth) {
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        perror("fork");
        return 1;
    }
    if (pid == 0) _exit(child(g, want, depth));
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) {
        perror("waitpid");
        return 1;
    }
    if (WIFSIGNALED(status)) {
        int sig = WTERMSIG(status);
        fprintf(stderr, "fork depth %d: the child %s (signal %d)\n", depth,
                sig == SIGALRM ? "hung and was stopped by alarm()" : "was killed", sig);
        return 1;
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "fork depth %d: the child failed (exit %d)\n", depth, WEXITSTATUS(status));
        return 1;
    }
    return 0;
}

static int child(const test_mesh *g, const results *want, int depth) {
    alarm(timeout_seconds);
    char who[32];
    snprintf(who, sizeof who, "fork depth %d", depth);
    results got;
    if (!compute(g, &got)) return 2;
    int bad = compare(who, want, &got);
    free_results(&got);
    if (bad) return 1;
    alarm(0);
    return depth > 1 ? run_child(g, want, depth - 1) : 0;
}

int main(int argc, char **argv) {
    if (argc > 1) timeout_seconds = (unsigned)strtoul(argv[1], NULL, 10);
    /* 16800 faces: a cylinder patch bulged (radius 1 to 1.3), so that it is not developable
     * and the flattening iterates. */
    test_mesh g = make_grid(120, 70, 1);
    for (size_t v = 0; v < g.vertex_count; ++v) {
        double *p = g.positions + 3 * v, r = 1.0 + 0.3 * sin(3.14159265358979 * p[2] / 1.5);
        p[0] *= r;
        p[1] *= r;
    }
    results parent;
    if (!compute(&g, &parent)) return 1;
    /* A child, which forks a grandchild after its own computation. */
    int bad = run_child(&g, &parent, 2);
    results again;
    if (!compute(&g, &again)) return 1;
    bad |= compare("the parent after fork", &parent, &again);
    printf("fork: parent %u iterations, %zu isoline points; child and grandchild %s\n",
           parent.iterations, parent.isoline_points, bad ? "FAILED" : "bit-identical");
    free_results(&again);
    free_results(&parent);
    free_grid(&g);
    return bad;
}
