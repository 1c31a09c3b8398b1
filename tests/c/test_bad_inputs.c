/* The C API: every bad input is refused with its specific status and a message
 * naming the element at fault (never a crash, never WEFT_ERR_PANIC); a non-finite solve is
 * WEFT_ERR_SOLVE_FAILED with the previous uv intact; 8 threads may read one const solver
 * and mesh at once (header "Thread safety"). Run plain, under ASan+UBSan and under valgrind.
 * Usage: weft_c_bad_inputs [TMPDIR] */
#include "weft.h"
#include "meshes.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static const char *tmpdir = "/tmp";

#include "check.h"

/* A 3 x 3-cell grid (16 vertices, 18 faces), as in tests/support/robustness_common.rs. */
static test_mesh grid3(void) { return make_grid(3, 3, 0); }

static weft_mesh *mesh_of(const test_mesh *m) {
    weft_mesh *out = NULL;
    weft_status s = weft_mesh_new(m->positions, m->vertex_count, m->triangles, m->triangle_count, &out);
    CHECK(s == WEFT_OK, "mesh_new %s", weft_status_name(s));
    return out;
}

static void test_arrays(void) {
    test_mesh g = grid3();
    weft_mesh *out = (weft_mesh *)&g, *sentinel = out;
    EXPECT(weft_mesh_new(g.positions, 0, g.triangles, 0, &out), WEFT_ERR_INVALID_MESH, "empty", NULL);
    EXPECT(weft_mesh_new(g.positions, 16, g.triangles, 0, &out), WEFT_ERR_INVALID_MESH, "empty", NULL);
    g.triangles[3 * 5 + 2] = 98;
    EXPECT(weft_mesh_new(g.positions, 16, g.triangles, 18, &out), WEFT_ERR_INVALID_MESH, "face 5", "vertex 98");
    g.triangles[3 * 5 + 2] = 10;
    double bad[] = {NAN, INFINITY, -INFINITY, 1e300};
    for (int k = 0; k < 4; ++k) {
        double keep = g.positions[3 * 5 + 1];
        g.positions[3 * 5 + 1] = bad[k];
        EXPECT(weft_mesh_new(g.positions, 16, g.triangles, 18, &out), WEFT_ERR_INVALID_MESH, "vertex 5", NULL);
        g.positions[3 * 5 + 1] = keep;
    }
    /* Counts past the limits are refused before the (16-vertex) arrays are read or copied. */
#if SIZE_MAX > UINT32_MAX
    EXPECT(weft_mesh_new(g.positions, (size_t)UINT32_MAX + 1, g.triangles, 18, &out), WEFT_ERR_INVALID_ARGUMENT,
           "vertex_count 4294967296", "limit of 4294967295 vertices");
    EXPECT(weft_mesh_new(g.positions, SIZE_MAX, g.triangles, 18, &out), WEFT_ERR_INVALID_ARGUMENT,
           "vertex_count 18446744073709551615", "limit of 4294967295 vertices");
#endif
    EXPECT(weft_mesh_new(g.positions, 16, g.triangles, (size_t)UINT32_MAX / 3 + 1, &out), WEFT_ERR_INVALID_ARGUMENT,
           "triangle_count 1431655766", "limit of 1431655765 triangles");
    CHECK(out == sentinel, "out written on failure");
    free_grid(&g);
}

/* Before any start the solver has no uv: get_uv says so (and which calls give one) and
 * leaves the buffer alone; a refused set_uv gives none either. */
static void test_uv_before_start(void) {
    test_mesh g = grid3();
    weft_mesh *mesh = mesh_of(&g);
    weft_solver *s = NULL;
    CHECK(weft_solver_new(mesh, NULL, NULL, &s) == WEFT_OK, "solver_new");
    double uv[32];
    for (int k = 0; k < 32; ++k) uv[k] = -7.0;
    EXPECT(weft_solver_get_uv(s, uv, 16), WEFT_ERR_INVALID_ARGUMENT, "no uv yet", "weft_solver_init_lscm");
    CHECK(uv[0] == -7.0 && uv[31] == -7.0, "uv_out written on failure");
    uv[5] = NAN;
    EXPECT(weft_solver_set_uv(s, uv, 16), WEFT_ERR_INVALID_ARGUMENT, "vertex 2", "not finite");
    EXPECT(weft_solver_get_uv(s, uv, 16), WEFT_ERR_INVALID_ARGUMENT, "no uv yet", "weft_solver_flatten");
    CHECK(weft_solver_init_lscm(s) == WEFT_OK, "init_lscm");
    CHECK(weft_solver_get_uv(s, uv, 16) == WEFT_OK && uv[5] == uv[5] && uv[31] != -7.0, "get_uv after init_lscm");
    weft_solver_free(s);
    CHECK(weft_solver_new(mesh, NULL, NULL, &s) == WEFT_OK && weft_solver_step(s, 1, NULL) == WEFT_OK, "step");
    CHECK(weft_solver_get_uv(s, uv, 16) == WEFT_OK, "get_uv after step");
    weft_solver_free(s);
    weft_mesh_free(mesh);
    free_grid(&g);
}

static void write_file(const char *path, const char *text, size_t n) {
    FILE *f = fopen(path, "wb");
    CHECK(f != NULL, "cannot write %s", path);
    if (f) {
        fwrite(text, 1, n, f);
        fclose(f);
    }
}

static void test_files(void) {
    struct {
        const char *name, *text, *n1, *n2;
        weft_status status;
    } cases[] = {
        {"empty.obj", "", "empty", NULL, WEFT_ERR_INVALID_MESH},
        {"empty.off", "", "line 1", "OFF header", WEFT_ERR_INVALID_MESH},
        {"garbage.obj", "hello world\n", "line 1", "'hello'", WEFT_ERR_INVALID_MESH},
        {"binary.obj", "v 0 0 0\n\xff\xfe\x01", "line 2", "UTF-8", WEFT_ERR_INVALID_MESH},
        {"trunc.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2", "line 4", "at least 3", WEFT_ERR_INVALID_MESH},
        {"trunc2.obj", "v 0 0 0\nv 1 0", "line 2", "needs 3 numbers", WEFT_ERR_INVALID_MESH},
        {"trunc.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 3\n3 0 3", "line 8", "face 1", WEFT_ERR_INVALID_MESH},
        {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "line 4", "vertex 9", WEFT_ERR_INVALID_MESH},
        {"nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", "vertex 1", "not finite", WEFT_ERR_INVALID_MESH},
        {"big.obj", "v 0 0 0\nv 1 1e300 0\nv 0 1 0\nf 1 2 3\n", "vertex 1", "too large", WEFT_ERR_INVALID_MESH},
    };
    char path[512];
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        snprintf(path, sizeof path, "%s/weft-bad-%d-%s", tmpdir, (int)getpid(), cases[k].name);
        write_file(path, cases[k].text, strlen(cases[k].text));
        weft_mesh *out = NULL;
        weft_status got = weft_mesh_from_file(path, &out);
        const char *msg = weft_last_error_message();
        CHECK(got == cases[k].status, "%s: %s", cases[k].name, weft_status_name(got));
        CHECK(has(msg, cases[k].n1), "%s: message lacks %s", cases[k].name, cases[k].n1);
        CHECK(has(msg, cases[k].n2), "%s: message lacks %s", cases[k].name, cases[k].n2);
        CHECK(out == NULL, "%s: out written", cases[k].name);
        weft_mesh_free(out);
        unlink(path);
    }
    snprintf(path, sizeof path, "%s/weft-bad-%d-missing.obj", tmpdir, (int)getpid());
    EXPECT(weft_mesh_from_file(path, &(weft_mesh *){NULL}), WEFT_ERR_IO, "missing.obj", NULL);
}

/* Validation cases: edit the grid, expect the status from validate and solver_new. */
static void expect_invalid(test_mesh *m, weft_status status, const char *n1, const char *n2) {
    weft_mesh *mesh = mesh_of(m);
    EXPECT(weft_mesh_validate(mesh), status, n1, n2);
    weft_solver *s = NULL;
    EXPECT(weft_solver_new(mesh, NULL, NULL, &s), status, n1, n2);
    CHECK(s == NULL, "solver written on failure");
    weft_solver_free(s);
    weft_mesh_free(mesh);
}

static void test_validation(void) {
    test_mesh g = grid3();
    double p1[3] = {g.positions[3], g.positions[4], g.positions[5]};
    /* vertex 1 at the midpoint of segment 0-5 (vertex 0 is the origin): face 0 collinear */
    g.positions[3] = 0.5 * g.positions[15];
    g.positions[4] = 0.5 * g.positions[16];
    expect_invalid(&g, WEFT_ERR_INVALID_MESH, "face 0", "zero area");
    g.positions[4] += 1e-12; /* a hair off the line: a needle */
    expect_invalid(&g, WEFT_ERR_INVALID_MESH, "face 0", "zero area");
    memcpy(g.positions + 3, p1, sizeof p1);
    uint32_t keep = g.triangles[3 * 3 + 1];
    g.triangles[3 * 3 + 1] = g.triangles[3 * 3];
    expect_invalid(&g, WEFT_ERR_INVALID_MESH, "face 3", "more than once");
    g.triangles[3 * 3 + 1] = keep;
    uint32_t t8 = g.triangles[3 * 8 + 1];
    g.triangles[3 * 8 + 1] = g.triangles[3 * 8 + 2];
    g.triangles[3 * 8 + 2] = t8;
    expect_invalid(&g, WEFT_ERR_INVALID_MESH, "8", "orientation");
    g.triangles[3 * 8 + 2] = g.triangles[3 * 8 + 1];
    g.triangles[3 * 8 + 1] = t8;

    /* Bigger arrays for the duplicate, fin, touching triangle and second component. */
    test_mesh h;
    h.positions = (double *)malloc(3 * 32 * sizeof(double));
    h.triangles = (uint32_t *)malloc(3 * 36 * sizeof(uint32_t));
    memcpy(h.positions, g.positions, 3 * 16 * sizeof(double));
    memcpy(h.triangles, g.triangles, 3 * 18 * sizeof(uint32_t));
    h.vertex_count = 16;
    h.triangle_count = 19;
    memcpy(h.triangles + 3 * 18, g.triangles + 3 * 4, 3 * sizeof(uint32_t));
    expect_invalid(&h, WEFT_ERR_INVALID_MESH, "face 18", "face 4");
    double extra[6] = {1.5, 1.5, 1.0, 4.0, 4.0, 0.0};
    memcpy(h.positions + 3 * 16, extra, 3 * sizeof(double));
    uint32_t fin[3] = {5, 6, 16};
    memcpy(h.triangles + 3 * 18, fin, sizeof fin);
    h.vertex_count = 17;
    expect_invalid(&h, WEFT_ERR_INVALID_MESH, "edge 5-6", "3 faces");
    double touch[6] = {4.0, 3.0, 0.0, 4.0, 4.0, 0.0};
    memcpy(h.positions + 3 * 16, touch, sizeof touch);
    uint32_t tri[3] = {15, 16, 17};
    memcpy(h.triangles + 3 * 18, tri, sizeof tri);
    h.vertex_count = 18;
    expect_invalid(&h, WEFT_ERR_INVALID_MESH, "vertex 15", "fans");
    for (int v = 0; v < 16; ++v) {
        h.positions[3 * (16 + v)] = g.positions[3 * v] + 10.0;
        h.positions[3 * (16 + v) + 1] = g.positions[3 * v + 1];
        h.positions[3 * (16 + v) + 2] = 0.0;
    }
    for (int k = 0; k < 3 * 18; ++k) h.triangles[3 * 18 + k] = g.triangles[k] + 16;
    h.vertex_count = 32;
    h.triangle_count = 36;
    expect_invalid(&h, WEFT_ERR_NOT_DISK, "2 connected components", "vertex 16");
    free_grid(&h);

    double tp[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    uint32_t tt[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
    test_mesh tet = {tp, tt, 4, 4};
    expect_invalid(&tet, WEFT_ERR_NOT_DISK, "not a topological disk", "0 boundary loop");
    /* The centre cell removed: a hole. */
    memmove(g.triangles + 3 * 8, g.triangles + 3 * 10, 3 * 8 * sizeof(uint32_t));
    g.triangle_count = 16;
    expect_invalid(&g, WEFT_ERR_NOT_DISK, "2 boundary loops", NULL);
    free_grid(&g);
}

static void test_constraints_and_options(void) {
    test_mesh g = grid3();
    weft_mesh *mesh = mesh_of(&g);
    weft_constraints *c = NULL;
    weft_solver *s = NULL;
    weft_constraints_new(&c);
    weft_constraints_pin_uv(c, 3, 0.0, 0.0);
    weft_constraints_pin_uv(c, 3, 1.0, 0.0);
    EXPECT(weft_solver_new(mesh, c, NULL, &s), WEFT_ERR_INVALID_ARGUMENT, "vertex 3", "pinned twice");
    weft_constraints_free(c);
    weft_constraints_new(&c);
    uint32_t line[2] = {2, 9};
    weft_constraints_pin_uv(c, 2, 0.0, 0.0);
    weft_constraints_pin_uv(c, 9, 1.0, 1.0);
    weft_constraints_same_u(c, line, 2);
    EXPECT(weft_solver_new(mesh, c, NULL, &s), WEFT_ERR_INVALID_ARGUMENT, "vertex 9", "vertex 2");
    EXPECT(weft_constraints_pin_uv(c, 4, NAN, 0.0), WEFT_ERR_INVALID_ARGUMENT, "vertex 4", NULL);
    EXPECT(weft_constraints_same_v(c, line, 0), WEFT_ERR_INVALID_ARGUMENT, "at least one", NULL);
    weft_constraints_free(c);
    weft_constraints_new(&c);
    weft_constraints_pin_uv(c, 16, 0.0, 0.0);
    EXPECT(weft_solver_new(mesh, c, NULL, &s), WEFT_ERR_INVALID_ARGUMENT, "vertex 16", NULL);
    weft_constraints_free(c);

    weft_solver_options o = weft_solver_options_default();
    o.tolerance = -1.0;
    EXPECT(weft_solver_new(mesh, NULL, &o, &s), WEFT_ERR_INVALID_ARGUMENT, "tolerance", NULL);
    o = weft_solver_options_default();
    o.shear_limit_deg = NAN;
    EXPECT(weft_solver_new(mesh, NULL, &o, &s), WEFT_ERR_INVALID_ARGUMENT, "shear limit", NULL);
    o = weft_solver_options_default();
    o.max_iterations = 0;
    EXPECT(weft_solver_new(mesh, NULL, &o, &s), WEFT_ERR_INVALID_ARGUMENT, "max_iterations", NULL);
    o = weft_solver_options_default();
    o.method = (weft_method)7;
    EXPECT(weft_solver_new(mesh, NULL, &o, &s), WEFT_ERR_INVALID_ARGUMENT, "method", NULL);
    o = weft_solver_options_default();
    o.anderson_history = 51;
    EXPECT(weft_solver_new(mesh, NULL, &o, &s), WEFT_ERR_INVALID_ARGUMENT, "anderson", NULL);
    CHECK(s == NULL, "solver written on failure");
    weft_mesh_free(mesh);
    free_grid(&g);
}

static void test_solve_failed_keeps_uv(void) {
    test_mesh g = make_grid(6, 5, 1);
    weft_mesh *mesh = mesh_of(&g);
    weft_solver *s = NULL;
    CHECK(weft_solver_new(mesh, NULL, NULL, &s) == WEFT_OK, "solver_new");
    size_t n = g.vertex_count;
    double *uv = (double *)malloc(2 * n * sizeof(double)), *after = (double *)malloc(2 * n * sizeof(double));
    for (size_t v = 0; v < n; ++v) {
        uv[2 * v] = DBL_MAX * ((double)(v % 7) / 7.0);
        uv[2 * v + 1] = -DBL_MAX * ((double)(v % 3) / 3.0);
    }
    CHECK(weft_solver_set_uv(s, uv, n) == WEFT_OK, "set_uv");
    weft_report r = {777, false, 0, 0, 0};
    EXPECT(weft_solver_step(s, 5, &r), WEFT_ERR_SOLVE_FAILED, "non-finite", NULL);
    CHECK(r.iterations == 777, "report written on failure");
    CHECK(weft_solver_get_uv(s, after, n) == WEFT_OK, "get_uv");
    CHECK(memcmp(uv, after, 2 * n * sizeof(double)) == 0, "uv changed by a failed solve");
    uv[7] = NAN;
    EXPECT(weft_solver_set_uv(s, uv, n), WEFT_ERR_INVALID_ARGUMENT, "vertex 3", "not finite");
    EXPECT(weft_solver_set_uv(s, uv, n - 1), WEFT_ERR_INVALID_ARGUMENT, "rows", NULL);
    CHECK(weft_solver_init_lscm(s) == WEFT_OK && weft_solver_step(s, 5, NULL) == WEFT_OK, "recovers");
    weft_solver_free(s);
    weft_mesh_free(mesh);
    free(uv);
    free(after);
    free_grid(&g);
}

/* 8 threads read one const solver and mesh concurrently; each must see the serial values. */
typedef struct {
    const weft_solver *s;
    const weft_mesh *m;
    const double *uv, *errors;
    size_t n, nt;
    int bad;
} reader;

static void *read_shared(void *arg) {
    reader *r = (reader *)arg;
    double *uv = (double *)malloc(2 * r->n * sizeof(double)), *e = (double *)malloc(r->nt * sizeof(double));
    for (int k = 0; k < 20; ++k) {
        weft_error_summary sum;
        if (weft_solver_get_uv(r->s, uv, r->n) != WEFT_OK || memcmp(uv, r->uv, 2 * r->n * sizeof(double)) != 0) r->bad = 1;
        if (weft_solver_face_errors(r->s, e, r->nt) != WEFT_OK || memcmp(e, r->errors, r->nt * sizeof(double)) != 0) r->bad = 1;
        if (weft_solver_error(r->s, &sum) != WEFT_OK || weft_mesh_validate(r->m) != WEFT_OK) r->bad = 1;
    }
    free(uv);
    free(e);
    return NULL;
}

static void test_shared_const_handles(void) {
    test_mesh g = make_grid(10, 8, 1);
    weft_mesh *mesh = mesh_of(&g);
    weft_solver *s = NULL;
    CHECK(weft_solver_new(mesh, NULL, NULL, &s) == WEFT_OK && weft_solver_step(s, 10, NULL) == WEFT_OK, "setup");
    size_t n = g.vertex_count, nt = g.triangle_count;
    double *uv = (double *)malloc(2 * n * sizeof(double)), *e = (double *)malloc(nt * sizeof(double));
    weft_solver_get_uv(s, uv, n);
    weft_solver_face_errors(s, e, nt);
    pthread_t th[8];
    reader rd[8];
    for (int k = 0; k < 8; ++k) {
        rd[k] = (reader){s, mesh, uv, e, n, nt, 0};
        pthread_create(&th[k], NULL, read_shared, &rd[k]);
    }
    for (int k = 0; k < 8; ++k) {
        pthread_join(th[k], NULL);
        CHECK(!rd[k].bad, "reader %d saw different values", k);
    }
    free(uv);
    free(e);
    weft_solver_free(s);
    weft_mesh_free(mesh);
    free_grid(&g);
}

int main(int argc, char **argv) {
    if (argc > 1) tmpdir = argv[1];
    test_arrays();
    test_files();
    test_validation();
    test_constraints_and_options();
    test_uv_before_start();
    test_solve_failed_keeps_uv();
    test_shared_const_handles();
    printf("%d checks, %d failures\n", checks, failures);
    return failures ? 1 : 0;
}
