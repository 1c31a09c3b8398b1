/* weft_mesh_new_ex: a host's interleaved single-precision vertex buffer (position, normal,
 * texture coordinate: 32 bytes per vertex) and 16-bit index buffer (a pad index per face:
 * 8 bytes per triangle) go in without conversion; the mesh and its flattening are bit for
 * bit those of weft_mesh_new on the same values converted to double / uint32. A zeroed
 * desc describes weft_mesh_new's packed layout. Bad descs get INVALID_ARGUMENT naming the
 * field before anything is read; bad data the vertex or face. Run plain and under
 * ASan+UBSan. */
#include "weft.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "meshes.h"

typedef struct host_vertex {
    float position[3];
    float normal[3];
    float uv[2];
} host_vertex;

typedef struct host_face {
    uint16_t corner[3];
    uint16_t material;
} host_face;

/* The flattened uv of `mesh` (vertex_count x 2, malloc'ed). */
static double *flatten(const weft_mesh *mesh) {
    weft_solver_options o = weft_solver_options_default();
    o.max_iterations = 30;
    weft_solver *s = NULL;
    weft_status st = weft_solver_new(mesh, NULL, &o, &s);
    CHECK(st == WEFT_OK, "solver_new %s", weft_status_name(st));
    weft_report r;
    st = weft_solver_flatten(s, &r);
    CHECK(st == WEFT_OK, "flatten %s", weft_status_name(st));
    size_t n = weft_mesh_vertex_count(mesh);
    double *uv = (double *)malloc(2 * n * sizeof(double));
    st = weft_solver_get_uv(s, uv, n);
    CHECK(st == WEFT_OK, "get_uv %s", weft_status_name(st));
    weft_solver_free(s);
    return uv;
}

static void test_same_as_weft_mesh_new(void) {
    test_mesh g = make_grid(9, 7, 1);
    size_t nv = g.vertex_count, nt = g.triangle_count;
    host_vertex *hv = (host_vertex *)calloc(nv, sizeof *hv);
    host_face *hf = (host_face *)calloc(nt, sizeof *hf);
    double *converted = (double *)malloc(3 * nv * sizeof(double));
    for (size_t v = 0; v < nv; ++v)
        for (int k = 0; k < 3; ++k) {
            hv[v].position[k] = (float)g.positions[3 * v + k];
            hv[v].normal[k] = 9.0f; /* never read */
            converted[3 * v + k] = (double)hv[v].position[k];
        }
    for (size_t t = 0; t < nt; ++t) {
        for (int k = 0; k < 3; ++k) hf[t].corner[k] = (uint16_t)g.triangles[3 * t + k];
        hf[t].material = 0xFFFF; /* never read */
    }
    weft_mesh_desc d;
    memset(&d, 0, sizeof d);
    d.positions = hv[0].position;
    d.position_type = WEFT_SCALAR_TYPE_F32;
    d.position_stride = sizeof(host_vertex);
    d.vertex_count = nv;
    d.indices = hf[0].corner;
    d.index_type = WEFT_INDEX_TYPE_U16;
    d.index_stride = sizeof(host_face);
    d.triangle_count = nt;
    weft_mesh *ex = NULL, *plain = NULL;
    EXPECT(weft_mesh_new_ex(&d, &ex), WEFT_OK, NULL, NULL);
    EXPECT(weft_mesh_new(converted, nv, g.triangles, nt, &plain), WEFT_OK, NULL, NULL);
    double *pa = (double *)malloc(3 * nv * sizeof(double)), *pb = (double *)malloc(3 * nv * sizeof(double));
    uint32_t *ta = (uint32_t *)malloc(3 * nt * sizeof(uint32_t)), *tb = (uint32_t *)malloc(3 * nt * sizeof(uint32_t));
    CHECK(weft_mesh_get_positions(ex, pa, nv) == WEFT_OK && weft_mesh_get_positions(plain, pb, nv) == WEFT_OK,
          "positions");
    CHECK(weft_mesh_get_triangles(ex, ta, nt) == WEFT_OK && weft_mesh_get_triangles(plain, tb, nt) == WEFT_OK,
          "triangles");
    CHECK(memcmp(pa, pb, 3 * nv * sizeof(double)) == 0, "positions differ");
    CHECK(memcmp(ta, tb, 3 * nt * sizeof(uint32_t)) == 0, "triangles differ");
    double *uva = flatten(ex), *uvb = flatten(plain);
    CHECK(memcmp(uva, uvb, 2 * nv * sizeof(double)) == 0, "the flattenings differ");
    free(uva);
    free(uvb);
    weft_mesh_free(ex);

    /* A zeroed desc with pointers and counts is weft_mesh_new's packed double / uint32. */
    memset(&d, 0, sizeof d);
    d.positions = converted;
    d.vertex_count = nv;
    d.indices = g.triangles;
    d.triangle_count = nt;
    EXPECT(weft_mesh_new_ex(&d, &ex), WEFT_OK, NULL, NULL);
    CHECK(weft_mesh_get_positions(ex, pa, nv) == WEFT_OK && memcmp(pa, pb, 3 * nv * sizeof(double)) == 0,
          "packed positions");
    CHECK(weft_mesh_get_triangles(ex, ta, nt) == WEFT_OK && memcmp(ta, tb, 3 * nt * sizeof(uint32_t)) == 0,
          "packed triangles");
    weft_mesh_free(ex);

    /* Double positions interleaved with other data: stride 32 bytes (x y z w). */
    double *xyzw = (double *)malloc(4 * nv * sizeof(double));
    for (size_t v = 0; v < nv; ++v) {
        memcpy(xyzw + 4 * v, converted + 3 * v, 3 * sizeof(double));
        xyzw[4 * v + 3] = NAN; /* never read */
    }
    d.positions = xyzw;
    d.position_stride = 4 * sizeof(double);
    EXPECT(weft_mesh_new_ex(&d, &ex), WEFT_OK, NULL, NULL);
    CHECK(weft_mesh_get_positions(ex, pa, nv) == WEFT_OK && memcmp(pa, pb, 3 * nv * sizeof(double)) == 0,
          "strided double positions");
    weft_mesh_free(ex);
    free(xyzw);

    weft_mesh_free(plain);
    free(pa);
    free(pb);
    free(ta);
    free(tb);
    free(converted);
    free(hv);
    free(hf);
    free_grid(&g);
}

static void test_bad_descs(void) {
    float p[4 * 3] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    uint16_t t[6] = {0, 1, 3, 0, 3, 2};
    weft_mesh_desc good;
    memset(&good, 0, sizeof good);
    good.positions = p;
    good.position_type = WEFT_SCALAR_TYPE_F32;
    good.vertex_count = 4;
    good.indices = t;
    good.index_type = WEFT_INDEX_TYPE_U16;
    good.triangle_count = 2;
    weft_mesh *m = NULL;
    EXPECT(weft_mesh_new_ex(&good, &m), WEFT_OK, NULL, NULL);
    CHECK(m != NULL && weft_mesh_triangle_count(m) == 2, "the good desc");
    weft_mesh_free(m);
    m = NULL;

    weft_mesh_desc d = good;
    d.position_stride = 8;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_INVALID_ARGUMENT, "desc.position_stride 8", "12 bytes");
    d = good;
    d.position_stride = 14;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_INVALID_ARGUMENT, "desc.position_stride 14", "multiple of 4");
    d = good;
    d.index_stride = 4;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_INVALID_ARGUMENT, "desc.index_stride 4", "6 bytes");
    d = good;
    d.positions = (const char *)p + 2;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_INVALID_ARGUMENT, "desc.positions", "aligned");
    d = good;
    d.indices = (const char *)t + 1;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_INVALID_ARGUMENT, "desc.indices is not aligned", "uint16_t");
    d = good;
    d.position_type = (weft_scalar_type)7;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_INVALID_ARGUMENT, "desc.position_type 7", NULL);
    d = good;
    d.index_type = (weft_index_type)9;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_INVALID_ARGUMENT, "desc.index_type 9", NULL);
    /* An extent past the address space is refused before anything is read. */
    d = good;
    d.vertex_count = 4000000000u;
    d.position_stride = (size_t)1 << 40;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_INVALID_ARGUMENT, "desc.positions", "address space");
    d = good;
    d.vertex_count = (size_t)UINT32_MAX + 1;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_INVALID_ARGUMENT, "desc.vertex_count", "limit");
    d = good;
    d.positions = NULL;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_NULL_ARGUMENT, "desc.positions", NULL);
    EXPECT(weft_mesh_new_ex(NULL, &m), WEFT_ERR_NULL_ARGUMENT, "desc", NULL);
    EXPECT(weft_mesh_new_ex(&good, NULL), WEFT_ERR_NULL_ARGUMENT, "out", NULL);
    CHECK(m == NULL, "no mesh made by a refused desc");

    /* Bad data: named as weft_mesh_new names it. */
    uint16_t far[6] = {0, 1, 3, 0, 3, 65535};
    d = good;
    d.indices = far;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_INVALID_MESH, "face 1", "65535");
    float nan_p[12];
    memcpy(nan_p, p, sizeof p);
    nan_p[7] = NAN;
    d = good;
    d.positions = nan_p;
    EXPECT(weft_mesh_new_ex(&d, &m), WEFT_ERR_INVALID_MESH, "vertex 2", NULL);
    CHECK(m == NULL, "no mesh made from bad data");
}

int main(void) {
    test_same_as_weft_mesh_new();
    test_bad_descs();
    printf("%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
