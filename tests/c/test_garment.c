/* The garment handle through the C API: a two-piece tube (a front with a bulge and a plain
 * back, each a grid over half the circumference, sewn at both side edges) is solved; each
 * seam's two uv lengths agree within 0.1 %, every piece's uv is finite, and bad input gets
 * its status and a message naming the seam, the piece and the vertex. Run plain and under
 * ASan+UBSan. */
#include "weft.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

enum { NX = 12, NY = 16, NV = (NX + 1) * (NY + 1), NT = 2 * NX * NY };
static const double PI = 3.14159265358979323846;

/* Half a tube of radius 1 and height 1.5 over the angles [theta0, theta0 + pi]; with
 * `bulge` the radius grows by up to 20 % towards the middle of the half (a bust), never at
 * its side edges, so both halves share their side edges in 3-D. */
static weft_mesh *half_tube(double theta0, int bulge) {
    double *positions = malloc(3 * NV * sizeof(double));
    uint32_t *triangles = malloc(3 * NT * sizeof(uint32_t));
    for (int j = 0; j <= NY; ++j) {
        for (int i = 0; i <= NX; ++i) {
            double s = (double)i / NX, y = (double)j / NY, theta = theta0 + PI * s;
            double r = 1.0 + (bulge ? 0.2 * sin(PI * s) * sin(PI * s) * sin(PI * y) : 0.0);
            double *p = positions + 3 * (j * (NX + 1) + i);
            p[0] = r * cos(theta);
            p[1] = r * sin(theta);
            p[2] = 1.5 * y;
        }
    }
    size_t t = 0;
    for (uint32_t j = 0; j < NY; ++j) {
        for (uint32_t i = 0; i < NX; ++i) {
            uint32_t a = j * (NX + 1) + i, b = a + 1, c = a + NX + 1, d = c + 1;
            uint32_t tri[6] = {a, b, d, a, d, c};
            for (int k = 0; k < 6; ++k) triangles[t++] = tri[k];
        }
    }
    weft_mesh *mesh = NULL;
    weft_status s = weft_mesh_new(positions, NV, triangles, NT, &mesh);
    CHECK(s == WEFT_OK, "mesh_new %s", weft_status_name(s));
    free(positions);
    free(triangles);
    return mesh;
}

/* The vertices of grid column i, bottom to top. */
static void column(uint32_t i, uint32_t *out) {
    for (uint32_t j = 0; j <= NY; ++j) out[j] = j * (NX + 1) + i;
}

/* A garment of the front (angles -pi/2 .. pi/2, bulged) and the back, seams at both sides:
 * front column NX to back column 0, back column NX to front column 0. */
static weft_garment *two_piece(void) {
    weft_garment *g = NULL;
    CHECK(weft_garment_new(&g) == WEFT_OK, "garment_new");
    const double grain[3] = {0.0, 0.0, 1.0};
    weft_mesh *front = half_tube(-0.5 * PI, 1), *back = half_tube(0.5 * PI, 0);
    size_t index = 99;
    CHECK(weft_garment_add_piece(g, "front", front, grain, -1, &index) == WEFT_OK && index == 0,
          "add front: index %zu", index);
    CHECK(weft_garment_add_piece(g, "back", back, grain, -1, &index) == WEFT_OK && index == 1,
          "add back: index %zu", index);
    /* The garment owns copies of the meshes. */
    weft_mesh_free(front);
    weft_mesh_free(back);
    uint32_t left[NY + 1], right[NY + 1];
    column(NX, right);
    column(0, left);
    CHECK(weft_garment_add_seam(g, 0, right, NY + 1, 1, left, NY + 1, 0, &index) == WEFT_OK && index == 0,
          "seam 0: index %zu", index);
    CHECK(weft_garment_add_seam(g, 1, right, NY + 1, 0, left, NY + 1, 0, &index) == WEFT_OK && index == 1,
          "seam 1: index %zu", index);
    return g;
}

static void test_solve(void) {
    weft_garment *g = two_piece();
    weft_seam_report r;
    memset(&r, 0, sizeof r);
    EXPECT(weft_garment_seam_report(g, 0, &r), WEFT_ERR_INVALID_ARGUMENT, "not solved", NULL);
    weft_status s = weft_garment_solve(g);
    CHECK(s == WEFT_OK, "solve: %s", weft_status_name(s));
    static double uv[2 * NV];
    for (size_t piece = 0; piece < 2; ++piece) {
        for (size_t k = 0; k < 2 * NV; ++k) uv[k] = NAN;
        EXPECT(weft_garment_get_uv(g, piece, uv, NV - 1), WEFT_ERR_BUFFER_TOO_SMALL, NULL, NULL);
        s = weft_garment_get_uv(g, piece, uv, NV);
        CHECK(s == WEFT_OK, "get_uv %zu: %s", piece, weft_status_name(s));
        size_t finite = 0;
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
        for (size_t k = 0; k < 2 * NV; ++k) {
            finite += isfinite(uv[k]) != 0;
            lo[k % 2] = fmin(lo[k % 2], uv[k]);
            hi[k % 2] = fmax(hi[k % 2], uv[k]);
        }
        CHECK(finite == 2 * NV, "piece %zu: %zu of %d uv finite", piece, finite, 2 * NV);
        /* Half the circumference (pi, more for the bulged front) by the height (1.5): not a
         * collapsed piece. The joint optimum eases the front's longer seams by shearing the
         * weave, which widens the box around the outline (measured 1.96 x 3.50 and
         * 1.53 x 3.36). */
        double a = hi[0] - lo[0], b = hi[1] - lo[1];
        CHECK(fmax(a, b) > 3.0 && fmax(a, b) < 4.0 && fmin(a, b) > 1.4 && fmin(a, b) < 2.2,
              "piece %zu: extents %g x %g", piece, a, b);
    }
    for (size_t seam = 0; seam < 2; ++seam) {
        memset(&r, 0, sizeof r);
        s = weft_garment_seam_report(g, seam, &r);
        CHECK(s == WEFT_OK, "seam_report %zu: %s", seam, weft_status_name(s));
        double rel = fabs(r.uv_length_a - r.uv_length_b) / fmax(r.uv_length_a, r.uv_length_b);
        printf("seam %zu: 3D %.6f / %.6f, uv %.6f / %.6f, relative difference %.3e\n", seam, r.length_3d_a,
               r.length_3d_b, r.uv_length_a, r.uv_length_b, rel);
        CHECK(rel <= 1e-3, "seam %zu: uv lengths %.9f and %.9f differ by %.3e", seam, r.uv_length_a,
              r.uv_length_b, rel);
        CHECK(fabs(r.relative_difference - rel) <= 1e-12, "seam %zu: reported %.3e, computed %.3e", seam,
              r.relative_difference, rel);
        /* The side edges are straight 1.5-long lines in 3-D, shared by both pieces. */
        CHECK(fabs(r.length_3d_a - 1.5) < 1e-12 && fabs(r.length_3d_b - 1.5) < 1e-12, "seam %zu: 3D %.15f %.15f",
              seam, r.length_3d_a, r.length_3d_b);
        CHECK(r.uv_length_a > 1.4 && r.uv_length_a < 1.7, "seam %zu: uv length %g", seam, r.uv_length_a);
    }
    memset(&r, 0, sizeof r);
    EXPECT(weft_garment_seam_report(g, 2, &r), WEFT_ERR_INVALID_ARGUMENT, "seam 2 is out of range", NULL);
    CHECK(r.uv_length_a == 0.0, "report written for a bad seam");
    EXPECT(weft_garment_get_uv(g, 2, uv, NV), WEFT_ERR_INVALID_ARGUMENT, "piece 2 is out of range", NULL);
    weft_garment_free(g);
}

static void test_bad_input(void) {
    uint32_t left[NY + 1];
    column(0, left);
    size_t index = 0;

    /* A seam naming a piece the garment does not have. */
    weft_garment *g = two_piece();
    uint32_t top[3] = {NY * (NX + 1), NY * (NX + 1) + 1, NY * (NX + 1) + 2};
    CHECK(weft_garment_add_seam(g, 0, top, 3, 7, top, 3, 0, &index) == WEFT_OK && index == 2, "add seam 2");
    EXPECT(weft_garment_solve(g), WEFT_ERR_INVALID_ARGUMENT, "seam \"seam 2\" side b names piece 7",
           "the garment has 2 pieces");
    weft_garment_free(g);

    /* A vertex beyond the piece's mesh. */
    g = two_piece();
    uint32_t far[2] = {0, 1000};
    CHECK(weft_garment_add_seam(g, 1, far, 2, 0, left, 2, 0, &index) == WEFT_OK, "add seam 2");
    EXPECT(weft_garment_solve(g), WEFT_ERR_INVALID_ARGUMENT, "seam \"seam 2\" side a (piece \"back\")",
           "vertex 1000 is out of range");
    EXPECT(weft_garment_set_shrinkage(g, 5, 3.0, 1.0), WEFT_ERR_INVALID_ARGUMENT, "piece 5", NULL);
    weft_garment_free(g);

    /* NULL where a value is required. */
    weft_mesh *mesh = half_tube(0.0, 0);
    g = two_piece();
    EXPECT(weft_garment_new(NULL), WEFT_ERR_NULL_ARGUMENT, NULL, NULL);
    EXPECT(weft_garment_add_piece(NULL, "x", mesh, NULL, -1, &index), WEFT_ERR_NULL_ARGUMENT, "garment", NULL);
    EXPECT(weft_garment_add_piece(g, NULL, mesh, NULL, -1, &index), WEFT_ERR_NULL_ARGUMENT, "name", NULL);
    EXPECT(weft_garment_add_piece(g, "x", NULL, NULL, -1, &index), WEFT_ERR_NULL_ARGUMENT, "mesh", NULL);
    EXPECT(weft_garment_add_seam(g, 0, NULL, 2, 1, left, 2, 0, &index), WEFT_ERR_NULL_ARGUMENT, "vertices_a", NULL);
    EXPECT(weft_garment_add_seam(g, 0, left, 2, 1, left, 2, 0, NULL), WEFT_ERR_NULL_ARGUMENT, "index_out", NULL);
    EXPECT(weft_garment_solve(NULL), WEFT_ERR_NULL_ARGUMENT, "garment", NULL);
    weft_seam_report r;
    EXPECT(weft_garment_seam_report(NULL, 0, &r), WEFT_ERR_NULL_ARGUMENT, "garment", NULL);
    EXPECT(weft_garment_get_uv(g, 0, NULL, NV), WEFT_ERR_NULL_ARGUMENT, NULL, NULL);
    weft_garment_free(g);
    weft_garment_free(NULL);
    weft_mesh_free(mesh);
}

int main(void) {
    test_solve();
    test_bad_input();
    printf("%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
