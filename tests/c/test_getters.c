/* The getter protocol (header preamble, docs/c-api.md "Getters"), walked for EVERY function
 * with a `capacity` parameter (tests/ffi/getters_walk.rs fails when one is missing here):
 * the `_count` function gives the rows needed (checked against the count known from the
 * test's own construction); (NULL, 0) is a size query returning WEFT_OK; NULL with a
 * non-zero capacity is WEFT_ERR_NULL_ARGUMENT; a short buffer (count - 1 rows, and 0 rows)
 * is WEFT_ERR_BUFFER_TOO_SMALL naming the count and the `_count` function, and is left as
 * it was (a sentinel fill); an exact buffer (allocated to the byte, so ASan and valgrind see
 * any write past it) and a long one (count + 3 rows) succeed with the same bytes, the long
 * one's tail untouched. Also: every function taking an input array with a count checks
 * the count before reading (a uv buffer one row short of the count claimed is refused
 * without an invalid read). Run plain, under ASan+UBSan and under valgrind. */
#include "weft.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "meshes.h"

#define SENTINEL 0xA5
static const double PI = 3.14159265358979323846;

/* One getter bound to its arguments: writes rows of `row_bytes` bytes to `buf`. */
typedef weft_status (*getter)(const void *ctx, void *buf, size_t capacity);

/* Whether `count` rows at a and b hold the same values; NULL: the same bytes. Rows that are
 * structs with padding (weft_face_metrics) are compared field by field. */
typedef int (*same_rows)(const void *a, const void *b, size_t count);

static unsigned char *filled(size_t bytes) {
    unsigned char *b = (unsigned char *)malloc(bytes ? bytes : 1);
    memset(b, SENTINEL, bytes ? bytes : 1);
    return b;
}

static int untouched(const unsigned char *b, size_t bytes) {
    for (size_t k = 0; k < bytes; ++k)
        if (b[k] != SENTINEL) return 0;
    return 1;
}

/* The walk of one getter: `count` is what its `_count` function returned, `expected` the
 * count the test knows independently, `count_fn` the function's name (the short buffer's
 * message must name it). */
static void walk(const char *name, getter call, const void *ctx, size_t row_bytes, size_t count,
                 size_t expected, const char *count_fn, same_rows same) {
    CHECK(count == expected, "%s: %s returned %zu, expected %zu", name, count_fn, count, expected);
    weft_status s = call(ctx, NULL, 0);
    CHECK(s == WEFT_OK, "%s(NULL, 0) returned %s, expected the size query's WEFT_OK", name, weft_status_name(s));
    if (count > 0) {
        s = call(ctx, NULL, count);
        CHECK(s == WEFT_ERR_NULL_ARGUMENT, "%s(NULL, %zu) returned %s", name, count, weft_status_name(s));
        char needed[32];
        snprintf(needed, sizeof needed, "%zu are needed", count);
        size_t shorts[2] = {count - 1, 0};
        for (int k = 0; k < 2; ++k) {
            unsigned char *b = filled((count + 2) * row_bytes);
            s = call(ctx, b, shorts[k]);
            const char *msg = weft_last_error_message();
            CHECK(s == WEFT_ERR_BUFFER_TOO_SMALL, "%s(short %zu of %zu) returned %s", name, shorts[k], count,
                  weft_status_name(s));
            CHECK(has(msg, needed) && has(msg, count_fn), "%s(short): message \"%s\" lacks \"%s\" or %s", name,
                  msg, needed, count_fn);
            CHECK(untouched(b, (count + 2) * row_bytes), "%s(short %zu): the buffer was written", name, shorts[k]);
            free(b);
        }
    }
    size_t exact_bytes = count * row_bytes, long_bytes = (count + 3) * row_bytes;
    unsigned char *exact = (unsigned char *)malloc(exact_bytes ? exact_bytes : 1);
    memset(exact, SENTINEL, exact_bytes);
    s = call(ctx, exact, count);
    CHECK(s == WEFT_OK, "%s(exact %zu) returned %s", name, count, weft_status_name(s));
    CHECK(count == 0 || !untouched(exact, exact_bytes), "%s(exact): nothing written", name);
    unsigned char *longer = filled(long_bytes);
    s = call(ctx, longer, count + 3);
    CHECK(s == WEFT_OK, "%s(long %zu) returned %s", name, count + 3, weft_status_name(s));
    int equal = same ? same(exact, longer, count) : memcmp(exact, longer, exact_bytes) == 0;
    CHECK(equal, "%s: the long buffer's rows differ from the exact one's", name);
    CHECK(untouched(longer + exact_bytes, long_bytes - exact_bytes), "%s: written past the count", name);
    free(exact);
    free(longer);
}

/* ---- the getters, bound to their handles ---- */

typedef struct indexed {
    const void *handle;
    size_t index;
} indexed;

static weft_status g_mesh_positions(const void *h, void *b, size_t c) {
    return weft_mesh_get_positions((const weft_mesh *)h, (double *)b, c);
}
static weft_status g_mesh_triangles(const void *h, void *b, size_t c) {
    return weft_mesh_get_triangles((const weft_mesh *)h, (uint32_t *)b, c);
}
static weft_status g_solver_uv(const void *h, void *b, size_t c) {
    return weft_solver_get_uv((const weft_solver *)h, (double *)b, c);
}
static weft_status g_solver_face_errors(const void *h, void *b, size_t c) {
    return weft_solver_face_errors((const weft_solver *)h, (double *)b, c);
}
static weft_status g_solver_shear(const void *h, void *b, size_t c) {
    return weft_solver_shear_angles((const weft_solver *)h, (double *)b, c);
}
static weft_status g_solver_metrics(const void *h, void *b, size_t c) {
    return weft_solver_face_metrics((const weft_solver *)h, (weft_face_metrics *)b, c);
}
static weft_status g_solver_history(const void *h, void *b, size_t c) {
    return weft_solver_objective_history((const weft_solver *)h, (double *)b, c);
}
static weft_status g_points_uv(const void *x, void *b, size_t c) {
    const indexed *i = (const indexed *)x;
    return weft_polylines_points_uv((const weft_polylines *)i->handle, i->index, (double *)b, c);
}
static weft_status g_points_3d(const void *x, void *b, size_t c) {
    const indexed *i = (const indexed *)x;
    return weft_polylines_points_3d((const weft_polylines *)i->handle, i->index, (double *)b, c);
}
static weft_status g_net_nodes_3d(const void *h, void *b, size_t c) {
    return weft_net_nodes_3d((const weft_net *)h, (double *)b, c);
}
static weft_status g_net_nodes_uv(const void *h, void *b, size_t c) {
    return weft_net_nodes_uv((const weft_net *)h, (double *)b, c);
}
static weft_status g_net_labels(const void *h, void *b, size_t c) {
    return weft_net_node_labels((const weft_net *)h, (int64_t *)b, c);
}
static weft_status g_net_edges(const void *h, void *b, size_t c) {
    return weft_net_edges((const weft_net *)h, (uint32_t *)b, c);
}
static weft_status g_cut_map(const void *h, void *b, size_t c) {
    return weft_cut_get_vertex_map((const weft_cut *)h, (uint32_t *)b, c);
}
static weft_status g_cut_pairs(const void *h, void *b, size_t c) {
    return weft_cut_get_seam_pairs((const weft_cut *)h, (uint32_t *)b, c);
}
/* weft_cut_get_seams has two buffers: the ranges alone (is_user_out NULL), then the flags
 * with a ranges buffer of the same capacity. */
static weft_status g_cut_seam_ranges(const void *h, void *b, size_t c) {
    return weft_cut_get_seams((const weft_cut *)h, (size_t *)b, NULL, c);
}
static weft_status g_cut_seam_flags(const void *h, void *b, size_t c) {
    size_t *ranges = b ? (size_t *)malloc(2 * (c ? c : 1) * sizeof(size_t)) : NULL;
    weft_status s = weft_cut_get_seams((const weft_cut *)h, ranges, (bool *)b, c);
    free(ranges);
    return s;
}
typedef struct seam_report_args {
    const weft_cut *cut;
    const double *uv;
    size_t vertex_count;
} seam_report_args;
static weft_status g_cut_seam_report(const void *x, void *b, size_t c) {
    const seam_report_args *a = (const seam_report_args *)x;
    return weft_cut_seam_report(a->cut, a->uv, a->vertex_count, (double *)b, c);
}
static weft_status g_deformer_positions(const void *h, void *b, size_t c) {
    return weft_deformer_get_positions((const weft_deformer *)h, (double *)b, c);
}
static weft_status g_deformer_stretch(const void *h, void *b, size_t c) {
    return weft_deformer_face_stretch((const weft_deformer *)h, (double *)b, c);
}
static weft_status g_deformer_shear(const void *h, void *b, size_t c) {
    return weft_deformer_shear_angles((const weft_deformer *)h, (double *)b, c);
}
static weft_status g_garment_uv(const void *x, void *b, size_t c) {
    const indexed *i = (const indexed *)x;
    return weft_garment_get_uv((const weft_garment *)i->handle, i->index, (double *)b, c);
}

/* The pattern output (src/ffi/export.rs, src/ffi/outline.rs): the text buffers count bytes
 * (the NUL included), the outline points, the seam allowance rows (x, y, bulge). */
typedef struct piece_args {
    const weft_solver *solver;
    const weft_mesh *mesh;
    const double *uv;
    size_t vertex_count;
    const weft_export_options *options;
} piece_args;
#define PIECE_GETTER(fn, expr)                                   \
    static weft_status fn(const void *x, void *b, size_t c) {    \
        const piece_args *a = (const piece_args *)x;             \
        return expr;                                             \
    }
PIECE_GETTER(g_svg, weft_export_svg_to_buffer(a->solver, a->options, (char *)b, c))
PIECE_GETTER(g_svg_uv, weft_export_svg_uv_to_buffer(a->mesh, a->uv, a->vertex_count, a->options, (char *)b, c))
PIECE_GETTER(g_dxf, weft_export_dxf_to_buffer(a->solver, a->options, (char *)b, c))
PIECE_GETTER(g_dxf_uv, weft_export_dxf_uv_to_buffer(a->mesh, a->uv, a->vertex_count, a->options, (char *)b, c))
PIECE_GETTER(g_obj, weft_export_obj_to_buffer(a->solver, (char *)b, c))
PIECE_GETTER(g_obj_uv, weft_export_obj_uv_to_buffer(a->mesh, a->uv, a->vertex_count, (char *)b, c))
/* weft_outline has two arrays and one capacity: each alone (the other NULL). */
PIECE_GETTER(g_outline_vertices, weft_outline(a->solver, (uint32_t *)b, NULL, c))
PIECE_GETTER(g_outline_points, weft_outline(a->solver, NULL, (double *)b, c))
PIECE_GETTER(g_outline_uv_vertices, weft_outline_uv(a->mesh, a->uv, a->vertex_count, (uint32_t *)b, NULL, c))
PIECE_GETTER(g_outline_uv_points, weft_outline_uv(a->mesh, a->uv, a->vertex_count, NULL, (double *)b, c))
PIECE_GETTER(g_seam, weft_seam_allowance(a->solver, 0.05, 0.0, (double *)b, c))
PIECE_GETTER(g_seam_sampled, weft_seam_allowance(a->solver, 0.05, 10.0, (double *)b, c))
PIECE_GETTER(g_seam_uv, weft_seam_allowance_uv(a->mesh, a->uv, a->vertex_count, 0.05, 0.0, (double *)b, c))

/* ---- fixtures ---- */

static weft_mesh *mesh_of(test_mesh *g) {
    weft_mesh *m = NULL;
    weft_status s = weft_mesh_new(g->positions, g->vertex_count, g->triangles, g->triangle_count, &m);
    CHECK(s == WEFT_OK, "mesh_new: %s", weft_status_name(s));
    return m;
}

/* A closed tube: nx quads around a unit circle, ny up a height of 1.5 (two boundary loops). */
static weft_mesh *tube(uint32_t nx, uint32_t ny) {
    size_t nv = (size_t)nx * (ny + 1), nt = (size_t)2 * nx * ny;
    double *p = (double *)malloc(3 * nv * sizeof(double));
    uint32_t *t = (uint32_t *)malloc(3 * nt * sizeof(uint32_t));
    for (uint32_t j = 0; j <= ny; ++j)
        for (uint32_t i = 0; i < nx; ++i) {
            double a = 2.0 * PI * i / nx;
            double *q = p + 3 * ((size_t)j * nx + i);
            q[0] = cos(a);
            q[1] = sin(a);
            q[2] = 1.5 * j / ny;
        }
    size_t k = 0;
    for (uint32_t j = 0; j < ny; ++j)
        for (uint32_t i = 0; i < nx; ++i) {
            uint32_t a = j * nx + i, b = j * nx + (i + 1) % nx, c = a + nx, d = b + nx;
            uint32_t tri[6] = {a, b, d, a, d, c};
            for (int e = 0; e < 6; ++e) t[k++] = tri[e];
        }
    weft_mesh *m = NULL;
    weft_status s = weft_mesh_new(p, nv, t, nt, &m);
    CHECK(s == WEFT_OK, "tube: %s", weft_status_name(s));
    free(p);
    free(t);
    return m;
}

/* A flattened solver of `mesh` (its uv copied into a new array of vertex_count x 2). */
static weft_solver *flattened(const weft_mesh *mesh, double **uv) {
    weft_solver *s = NULL;
    weft_solver_options o = weft_solver_options_default();
    o.max_iterations = 20;
    weft_status st = weft_solver_new(mesh, NULL, &o, &s);
    CHECK(st == WEFT_OK, "solver_new: %s", weft_status_name(st));
    weft_report r;
    st = weft_solver_flatten(s, &r);
    CHECK(st == WEFT_OK, "flatten: %s", weft_status_name(st));
    size_t n = weft_solver_vertex_count(s);
    *uv = (double *)malloc(2 * n * sizeof(double));
    st = weft_solver_get_uv(s, *uv, n);
    CHECK(st == WEFT_OK, "get_uv: %s", weft_status_name(st));
    return s;
}

#define WALK(call, ctx, row_bytes, count, expected, count_fn) \
    walk(#call, call, ctx, row_bytes, count, expected, #count_fn, NULL)

static int same_metrics(const void *a, const void *b, size_t count) {
    const weft_face_metrics *x = (const weft_face_metrics *)a, *y = (const weft_face_metrics *)b;
    for (size_t t = 0; t < count; ++t)
        if (memcmp(&x[t].error, &y[t].error, sizeof(double)) || memcmp(&x[t].stretch_u, &y[t].stretch_u, sizeof(double)) ||
            memcmp(&x[t].stretch_v, &y[t].stretch_v, sizeof(double)) ||
            memcmp(&x[t].yarn_angle_deg, &y[t].yarn_angle_deg, sizeof(double)) ||
            memcmp(&x[t].shear_deg, &y[t].shear_deg, sizeof(double)) || x[t].flipped != y[t].flipped)
            return 0;
    return 1;
}

static void test_mesh_and_solver(void) {
    test_mesh g = make_grid(6, 5, 1);
    weft_mesh *mesh = mesh_of(&g);
    size_t nv = g.vertex_count, nt = g.triangle_count;
    WALK(g_mesh_positions, mesh, 3 * sizeof(double), weft_mesh_vertex_count(mesh), nv, weft_mesh_vertex_count);
    WALK(g_mesh_triangles, mesh, 3 * sizeof(uint32_t), weft_mesh_triangle_count(mesh), nt,
         weft_mesh_triangle_count);

    weft_solver *s = NULL;
    CHECK(weft_solver_new(mesh, NULL, NULL, &s) == WEFT_OK, "solver_new");
    /* Before any start: the history is empty (count 0: NULL is fine whatever the capacity),
     * and the uv getter refuses also its size query, as the real call would. */
    WALK(g_solver_history, s, sizeof(double), weft_solver_objective_history_count(s), 0,
         weft_solver_objective_history_count);
    CHECK(weft_solver_objective_history(s, NULL, 5) == WEFT_OK, "an empty history with NULL, 5");
    EXPECT(weft_solver_get_uv(s, NULL, 0), WEFT_ERR_INVALID_ARGUMENT, "no uv yet", NULL);
    weft_report r;
    CHECK(weft_solver_step(s, 7, &r) == WEFT_OK && r.iterations > 0, "step");
    WALK(g_solver_uv, s, 2 * sizeof(double), weft_solver_vertex_count(s), nv, weft_solver_vertex_count);
    WALK(g_solver_face_errors, s, sizeof(double), weft_solver_triangle_count(s), nt, weft_solver_triangle_count);
    WALK(g_solver_shear, s, sizeof(double), weft_solver_triangle_count(s), nt, weft_solver_triangle_count);
    walk("g_solver_metrics", g_solver_metrics, s, sizeof(weft_face_metrics), weft_solver_triangle_count(s), nt,
         "weft_solver_triangle_count", same_metrics);
    /* The start's objective, then one per iteration. */
    WALK(g_solver_history, s, sizeof(double), weft_solver_objective_history_count(s), (size_t)r.iterations + 1,
         weft_solver_objective_history_count);
    CHECK(weft_solver_objective_history_length(s) == weft_solver_objective_history_count(s), "the old name");
    /* A NULL handle: NULL_ARGUMENT also for the size query. */
    EXPECT(weft_solver_get_uv(NULL, NULL, 0), WEFT_ERR_NULL_ARGUMENT, "solver", NULL);

    /* Isolines and the net of the flattening. */
    weft_polylines *lines = NULL;
    CHECK(weft_isolines_from_solver(s, WEFT_AXIS_BOTH, 0.2, 0.05, &lines) == WEFT_OK, "isolines");
    size_t nlines = weft_polylines_count(lines);
    CHECK(nlines >= 4, "%zu isolines", nlines);
    for (size_t k = 0; k < nlines; ++k) {
        indexed at = {lines, k};
        size_t n = weft_polylines_point_count(lines, k);
        CHECK(n >= 2, "isoline %zu has %zu points", k, n);
        WALK(g_points_uv, &at, 2 * sizeof(double), n, weft_polylines_length(lines, k), weft_polylines_point_count);
        WALK(g_points_3d, &at, 3 * sizeof(double), n, weft_polylines_length(lines, k), weft_polylines_point_count);
    }
    EXPECT(weft_polylines_points_uv(lines, nlines, NULL, 0), WEFT_ERR_INVALID_ARGUMENT, "out of range", NULL);
    weft_polylines_free(lines);

    weft_net *net = NULL;
    CHECK(weft_net_from_solver(s, 0.2, 0.05, 0.05, &net) == WEFT_OK, "net");
    size_t nodes = weft_net_node_count(net), edges = weft_net_edge_count(net);
    CHECK(nodes >= 4 && edges >= 4, "net of %zu nodes, %zu edges", nodes, edges);
    /* The edges join nodes along isolines: fewer than 2 per node, more than none. */
    CHECK(edges < 2 * nodes, "%zu edges for %zu nodes", edges, nodes);
    WALK(g_net_nodes_3d, net, 3 * sizeof(double), weft_net_node_count(net), nodes, weft_net_node_count);
    WALK(g_net_nodes_uv, net, 2 * sizeof(double), weft_net_node_count(net), nodes, weft_net_node_count);
    WALK(g_net_labels, net, 2 * sizeof(int64_t), weft_net_node_count(net), nodes, weft_net_node_count);
    WALK(g_net_edges, net, 2 * sizeof(uint32_t), weft_net_edge_count(net), edges, weft_net_edge_count);
    weft_net_free(net);

    /* The deformer of the flattening. */
    double *uv = (double *)malloc(2 * nv * sizeof(double));
    CHECK(weft_solver_get_uv(s, uv, nv) == WEFT_OK, "uv");
    weft_deformer *d = NULL;
    CHECK(weft_deformer_new(mesh, uv, nv, NULL, &d) == WEFT_OK, "deformer_new");
    WALK(g_deformer_positions, d, 3 * sizeof(double), weft_deformer_vertex_count(d), nv,
         weft_deformer_vertex_count);
    WALK(g_deformer_stretch, d, 2 * sizeof(double), weft_deformer_triangle_count(d), nt,
         weft_deformer_triangle_count);
    WALK(g_deformer_shear, d, sizeof(double), weft_deformer_triangle_count(d), nt, weft_deformer_triangle_count);
    weft_deformer_free(d);
    free(uv);
    weft_solver_free(s);
    weft_mesh_free(mesh);
    free_grid(&g);
}

static void test_cut(void) {
    enum { NX = 10, NY = 4 };
    weft_mesh *mesh = tube(NX, NY);
    weft_cut *cut = NULL;
    CHECK(weft_mesh_cut_to_disk(mesh, &cut) == WEFT_OK, "cut_to_disk");
    /* One seam joins the two boundary loops by a shortest path: NY edges, whose NY + 1
     * vertices get a second copy. */
    size_t nv = (size_t)NX * (NY + 1);
    WALK(g_cut_map, cut, sizeof(uint32_t), weft_cut_vertex_count(cut), nv + NY + 1, weft_cut_vertex_count);
    WALK(g_cut_pairs, cut, 6 * sizeof(uint32_t), weft_cut_seam_pair_count(cut), NY, weft_cut_seam_pair_count);
    WALK(g_cut_seam_ranges, cut, 2 * sizeof(size_t), weft_cut_seam_count(cut), 1, weft_cut_seam_count);
    WALK(g_cut_seam_flags, cut, sizeof(bool), weft_cut_seam_count(cut), 1, weft_cut_seam_count);

    weft_mesh *open = NULL;
    CHECK(weft_cut_get_mesh(cut, &open) == WEFT_OK, "cut_get_mesh");
    double *uv = NULL;
    weft_solver *s = flattened(open, &uv);
    seam_report_args args = {cut, uv, weft_cut_vertex_count(cut)};
    WALK(g_cut_seam_report, &args, 4 * sizeof(double), weft_cut_seam_count(cut), 1, weft_cut_seam_count);
    weft_solver_free(s);
    free(uv);
    weft_mesh_free(open);
    weft_cut_free(cut);

    /* A disk comes back uncut: every count is 0 and the getters take (NULL, 0). */
    test_mesh g = make_grid(3, 3, 0);
    weft_mesh *disk = mesh_of(&g);
    CHECK(weft_mesh_cut_to_disk(disk, &cut) == WEFT_OK, "cut a disk");
    WALK(g_cut_pairs, cut, 6 * sizeof(uint32_t), weft_cut_seam_pair_count(cut), 0, weft_cut_seam_pair_count);
    WALK(g_cut_seam_ranges, cut, 2 * sizeof(size_t), weft_cut_seam_count(cut), 0, weft_cut_seam_count);
    weft_cut_free(cut);
    weft_mesh_free(disk);
    free_grid(&g);
    weft_mesh_free(mesh);
}

static void test_garment(void) {
    enum { NX = 4, NY = 4, NV = (NX + 1) * (NY + 1) };
    weft_garment *g = NULL;
    CHECK(weft_garment_new(&g) == WEFT_OK, "garment_new");
    const double grain[3] = {0.0, 0.0, 1.0};
    const char *names[2] = {"front", "back"};
    for (int k = 0; k < 2; ++k) {
        test_mesh half = make_grid(NX, NY, 0);
        for (size_t v = 0; v < half.vertex_count; ++v) { /* half a tube: angles k pi .. (k + 1) pi */
            double *p = half.positions + 3 * v, a = PI * (k + p[0] / 2.0);
            p[2] = 1.5 * p[1];
            p[0] = cos(a);
            p[1] = sin(a);
        }
        weft_mesh *m = mesh_of(&half);
        size_t index = 0;
        CHECK(weft_garment_add_piece(g, names[k], m, grain, -1, &index) == WEFT_OK, "add piece");
        weft_mesh_free(m);
        free_grid(&half);
    }
    uint32_t left[NY + 1], right[NY + 1];
    for (uint32_t j = 0; j <= NY; ++j) {
        left[j] = j * (NX + 1);
        right[j] = j * (NX + 1) + NX;
    }
    size_t index = 0;
    CHECK(weft_garment_add_seam(g, 0, right, NY + 1, 1, left, NY + 1, 0, &index) == WEFT_OK, "seam 0");
    CHECK(weft_garment_add_seam(g, 1, right, NY + 1, 0, left, NY + 1, 0, &index) == WEFT_OK, "seam 1");
    CHECK(weft_garment_piece_count(g) == 2 && weft_garment_seam_count(g) == 2, "counts");
    EXPECT(weft_garment_get_uv(g, 0, NULL, 0), WEFT_ERR_INVALID_ARGUMENT, "not solved", NULL);
    weft_status s = weft_garment_solve(g);
    CHECK(s == WEFT_OK, "solve: %s", weft_status_name(s));
    for (size_t k = 0; k < 2; ++k) {
        indexed at = {g, k};
        WALK(g_garment_uv, &at, 2 * sizeof(double), weft_garment_piece_vertex_count(g, k), NV,
             weft_garment_piece_vertex_count);
    }
    CHECK(weft_garment_piece_vertex_count(g, 2) == 0 && weft_garment_piece_vertex_count(NULL, 0) == 0,
          "out of range and NULL count 0");
    weft_garment_free(g);
}

/* Input arrays: a count one row above the buffer the caller has is refused before the
 * buffer is read (the buffers are allocated to the byte, so ASan/valgrind would see the
 * read), with WEFT_ERR_INVALID_ARGUMENT naming the counts. */
static void test_checks_before_reads(void) {
    test_mesh g = make_grid(4, 3, 1);
    weft_mesh *mesh = mesh_of(&g);
    size_t nv = g.vertex_count, nt = g.triangle_count;
    double *uv = NULL;
    weft_solver *s = flattened(mesh, &uv);
    char text[64];
    snprintf(text, sizeof text, "uv has %zu rows", nv + 1);
    const char *counts = text;
    weft_polylines *lines = NULL;
    weft_net *net = NULL;
    weft_deformer *d = NULL;
    EXPECT(weft_isolines_from_uv(mesh, uv, nv + 1, WEFT_AXIS_U, 0.1, 0.0, &lines), WEFT_ERR_INVALID_ARGUMENT,
           counts, "vertices");
    EXPECT(weft_net_from_uv(mesh, uv, nv + 1, 0.1, 0.0, 0.0, &net), WEFT_ERR_INVALID_ARGUMENT, counts, NULL);
    EXPECT(weft_solver_set_uv(s, uv, nv + 1), WEFT_ERR_INVALID_ARGUMENT, counts, NULL);
    EXPECT(weft_deformer_new(mesh, uv, nv + 1, NULL, &d), WEFT_ERR_INVALID_ARGUMENT, counts, NULL);
    CHECK(lines == NULL && net == NULL && d == NULL, "nothing created");

    double *corner = (double *)malloc(6 * nt * sizeof(double));
    for (size_t k = 0; k < 6 * nt; ++k) corner[k] = uv[2 * g.triangles[k / 2] + k % 2];
    EXPECT(weft_deformer_new_corner_uv(mesh, corner, nt + 1, NULL, &d), WEFT_ERR_INVALID_ARGUMENT,
           "corner_uv has", "triangles");
    CHECK(weft_deformer_new_corner_uv(mesh, corner, nt, NULL, &d) == WEFT_OK, "corner uv deformer");
    EXPECT(weft_deformer_set_positions(d, g.positions, nv + 1), WEFT_ERR_INVALID_ARGUMENT, "positions has", NULL);
    CHECK(weft_deformer_set_positions(d, g.positions, nv) == WEFT_OK, "set_positions");
    weft_deformer_free(d);
    free(corner);

    weft_cut *cut = NULL;
    CHECK(weft_mesh_cut_to_disk(mesh, &cut) == WEFT_OK, "cut");
    double report[4];
    EXPECT(weft_cut_seam_report(cut, uv, nv + 1, report, 1), WEFT_ERR_INVALID_ARGUMENT, counts, NULL);
    EXPECT(weft_cut_write_obj(cut, uv, nv + 1, "/nonexistent/x.obj"), WEFT_ERR_INVALID_ARGUMENT, counts, NULL);
    weft_cut_free(cut);
    weft_solver_free(s);
    free(uv);
    weft_mesh_free(mesh);
    free_grid(&g);
}

/* The size in bytes of the file at `path` + 1 (the NUL of the buffer's text). */
static size_t file_size_plus_nul(const char *path) {
    FILE *f = fopen(path, "rb");
    CHECK(f != NULL, "cannot read %s", path);
    if (!f) return 0;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fclose(f);
    remove(path);
    return (size_t)n + 1;
}

/* A count written to *n by a weft_*_count function that returned `s` (read here, after the
 * call: argument evaluation order is unspecified). */
static size_t counted(weft_status s, const size_t *n, const char *what) {
    CHECK(s == WEFT_OK, "%s: %s", what, weft_status_name(s));
    return *n;
}

/* The pattern-output getters: the texts' sizes against the files weft_export_* write (the
 * same bytes, so the file's size + 1), the outline's against the grid's boundary
 * (2 (nx + ny) points), the seam allowance's solver and uv forms against each other. */
static void test_pattern_output(void) {
    enum { NX = 6, NY = 4 };
    test_mesh g = make_grid(NX, NY, 1);
    weft_mesh *mesh = mesh_of(&g);
    double *uv = NULL;
    weft_solver *s = flattened(mesh, &uv);
    size_t nv = g.vertex_count, n = 0;
    weft_export_options o = weft_export_options_default();
    o.seam_allowance = 0.05;
    o.isoline_spacing = 0.2;
    piece_args a = {s, mesh, uv, nv, &o};
    char path[64];
    snprintf(path, sizeof path, "getters_walk_%ld.txt", (long)getpid());

    CHECK(weft_export_svg(s, &o, path) == WEFT_OK, "svg file");
    size_t bytes = file_size_plus_nul(path);
    WALK(g_svg, &a, 1, counted(weft_export_svg_count(s, &o, &n), &n, "svg count"), bytes, weft_export_svg_count);
    WALK(g_svg_uv, &a, 1, counted(weft_export_svg_uv_count(mesh, uv, nv, &o, &n), &n, "svg uv count"), bytes,
         weft_export_svg_uv_count);
    CHECK(weft_export_dxf(s, &o, path) == WEFT_OK, "dxf file");
    bytes = file_size_plus_nul(path);
    WALK(g_dxf, &a, 1, counted(weft_export_dxf_count(s, &o, &n), &n, "dxf count"), bytes, weft_export_dxf_count);
    WALK(g_dxf_uv, &a, 1, counted(weft_export_dxf_uv_count(mesh, uv, nv, &o, &n), &n, "dxf uv count"), bytes,
         weft_export_dxf_uv_count);
    CHECK(weft_export_obj(s, path) == WEFT_OK, "obj file");
    bytes = file_size_plus_nul(path);
    WALK(g_obj, &a, 1, counted(weft_export_obj_count(s, &n), &n, "obj count"), bytes, weft_export_obj_count);
    WALK(g_obj_uv, &a, 1, counted(weft_export_obj_uv_count(mesh, uv, nv, &n), &n, "obj uv count"), bytes,
         weft_export_obj_uv_count);

    size_t points = 2 * (NX + NY);
    WALK(g_outline_vertices, &a, sizeof(uint32_t), counted(weft_outline_count(s, &n), &n, "outline count"), points,
         weft_outline_count);
    WALK(g_outline_points, &a, 2 * sizeof(double), counted(weft_outline_count(s, &n), &n, "outline count"), points,
         weft_outline_count);
    WALK(g_outline_uv_vertices, &a, sizeof(uint32_t),
         counted(weft_outline_uv_count(mesh, uv, nv, &n), &n, "outline uv count"), points, weft_outline_uv_count);
    WALK(g_outline_uv_points, &a, 2 * sizeof(double),
         counted(weft_outline_uv_count(mesh, uv, nv, &n), &n, "outline uv count"), points, weft_outline_uv_count);
    /* Both arrays with one capacity: one short capacity refuses both, untouched. */
    uint32_t vertices[2 * (NX + NY)];
    double pts[4 * (NX + NY)];
    memset(vertices, SENTINEL, sizeof vertices);
    memset(pts, SENTINEL, sizeof pts);
    EXPECT(weft_outline(s, vertices, pts, points - 1), WEFT_ERR_BUFFER_TOO_SMALL, "weft_outline_count", NULL);
    CHECK(untouched((unsigned char *)vertices, sizeof vertices) && untouched((unsigned char *)pts, sizeof pts),
          "outline: a short capacity writes neither array");
    CHECK(weft_outline(s, vertices, pts, points) == WEFT_OK, "outline, both arrays");

    /* Bulges: at least one arc per outline corner; sampled every 10 degrees: more rows. */
    size_t rows = counted(weft_seam_allowance_uv_count(mesh, uv, nv, 0.05, 0.0, &n), &n, "seam uv count");
    CHECK(rows >= points, "%zu seam rows for %zu outline points", rows, points);
    WALK(g_seam, &a, 3 * sizeof(double), counted(weft_seam_allowance_count(s, 0.05, 0.0, &n), &n, "seam count"), rows,
         weft_seam_allowance_count);
    WALK(g_seam_uv, &a, 3 * sizeof(double), rows, counted(weft_seam_allowance_count(s, 0.05, 0.0, &n), &n, "seam"),
         weft_seam_allowance_uv_count);
    size_t sampled = counted(weft_seam_allowance_count(s, 0.05, 10.0, &n), &n, "sampled count");
    CHECK(sampled > rows, "sampled %zu rows, %zu with bulges", sampled, rows);
    size_t sampled_uv = counted(weft_seam_allowance_uv_count(mesh, uv, nv, 0.05, 10.0, &n), &n, "sampled uv count");
    WALK(g_seam_sampled, &a, 3 * sizeof(double), sampled, sampled_uv, weft_seam_allowance_count);

    /* The counts run the other checks: a NULL count, a bad option, a wrong uv row count. */
    EXPECT(weft_export_svg_count(s, &o, NULL), WEFT_ERR_NULL_ARGUMENT, "count", NULL);
    EXPECT(weft_outline_uv_count(mesh, uv, nv + 1, &n), WEFT_ERR_INVALID_ARGUMENT, "rows", NULL);
    EXPECT(weft_seam_allowance_count(s, -1.0, 0.0, &n), WEFT_ERR_INVALID_ARGUMENT, NULL, NULL);
    weft_export_options bad = weft_export_options_default();
    bad.units = 9;
    EXPECT(weft_export_dxf_uv_count(mesh, uv, nv, &bad, &n), WEFT_ERR_INVALID_ARGUMENT, "options.units", NULL);
    weft_solver_free(s);
    free(uv);
    weft_mesh_free(mesh);
    free_grid(&g);
}

int main(void) {
    test_mesh_and_solver();
    test_cut();
    test_garment();
    test_checks_before_reads();
    test_pattern_output();
    printf("%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
