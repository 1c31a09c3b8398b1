/* The garment handle through the C API: a two-piece tube (a front with a bulge and a plain
 * back, each a grid over half the circumference, sewn at both side edges) is solved; each
 * seam's two uv lengths agree within 0.1 %, every piece's uv is finite, its area lies within
 * the bounds a Chebyshev net allows and its error within 3x its own separate flattening's;
 * the options are honoured (a shear limit, no Newton polish) and bad ones refused naming the
 * field; bad input gets its status and a message naming the seam, the piece and the vertex.
 * Run plain and under ASan+UBSan. */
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

/* The 3-D area of a grid piece (positions from the mesh) and the area of its uv. */
static double area_3d(const double *p) {
    double sum = 0.0;
    for (uint32_t j = 0; j < NY; ++j) {
        for (uint32_t i = 0; i < NX; ++i) {
            uint32_t a = j * (NX + 1) + i, b = a + 1, c = a + NX + 1, d = c + 1;
            uint32_t tri[2][3] = {{a, b, d}, {a, d, c}};
            for (int k = 0; k < 2; ++k) {
                const double *x = p + 3 * tri[k][0], *y = p + 3 * tri[k][1], *z = p + 3 * tri[k][2];
                double e[3] = {y[0] - x[0], y[1] - x[1], y[2] - x[2]}, f[3] = {z[0] - x[0], z[1] - x[1], z[2] - x[2]};
                double n[3] = {e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0]};
                sum += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            }
        }
    }
    return sum;
}

static double area_uv(const double *uv) {
    double sum = 0.0;
    for (uint32_t j = 0; j < NY; ++j) {
        for (uint32_t i = 0; i < NX; ++i) {
            uint32_t a = j * (NX + 1) + i, b = a + 1, c = a + NX + 1, d = c + 1;
            uint32_t tri[2][3] = {{a, b, d}, {a, d, c}};
            for (int k = 0; k < 2; ++k) {
                const double *x = uv + 2 * tri[k][0], *y = uv + 2 * tri[k][1], *z = uv + 2 * tri[k][2];
                sum += 0.5 * ((y[0] - x[0]) * (z[1] - x[1]) - (y[1] - x[1]) * (z[0] - x[0]));
            }
        }
    }
    return fabs(sum);
}

/* The 3-D areas of the front and the back. */
static void piece_areas(double out[2]) {
    static double p[3 * NV];
    for (int k = 0; k < 2; ++k) {
        weft_mesh *m = half_tube((k == 0 ? -0.5 : 0.5) * PI, k == 0);
        weft_status s = weft_mesh_get_positions(m, p, NV);
        CHECK(s == WEFT_OK, "get_positions %s", weft_status_name(s));
        out[k] = area_3d(p);
        weft_mesh_free(m);
    }
}

/* The checks of one solved piece that follow from the maths.
 *
 * Area: a face's Jacobian maps the unit uv steps to the yarn directions of lengths s_u, s_v
 * at the yarn angle alpha, so its 3-D area is its uv area times s_u s_v sin(alpha). With
 * sin(alpha) <= 1 and the means (sum A / p >= A^2 / sum A p, Cauchy-Schwarz on
 * |s_u - 1| + |s_v - 1| <= sqrt(2 D^2)) the uv area is at least A / (1 + sqrt(e / 2))^2
 * (e = error_avg); with sin(alpha) >= cos(max_shear) and s >= 1 - sqrt(face_max) on every
 * face it is at most A / (cos(max_shear) (1 - sqrt(face_max))^2).
 * Quality: the error is at most 3x the piece's reference, its own separate error floored at
 * EXACT_PIECE = 1e-3 of the garment's largest (GarmentOptions::piece_error_ratio docs). */
static void check_piece(weft_garment *g, size_t piece, double area) {
    static double uv[2 * NV];
    weft_piece_report p;
    memset(&p, 0, sizeof p);
    weft_status s = weft_garment_piece_report(g, piece, &p);
    CHECK(s == WEFT_OK, "piece_report %zu: %s", piece, weft_status_name(s));
    s = weft_garment_get_uv(g, piece, uv, NV);
    CHECK(s == WEFT_OK, "get_uv %zu: %s", piece, weft_status_name(s));
    double a_uv = area_uv(uv), lo = area / pow(1.0 + sqrt(0.5 * p.error_avg), 2.0),
           hi = area / (cos(p.max_shear_deg * PI / 180.0) * pow(1.0 - sqrt(p.face_max), 2.0));
    printf("piece %zu: error %.3e (separate %.3e, reference %.3e, ratio %.3f), face_max %.3e, shear %.2f deg "
           "(separate %.2f), flipped %u, overlaps %u, grain %.4f deg at %u, %u separate iterations; "
           "uv area %.6f in [%.6f, %.6f] (3-D %.6f)\n",
           piece, p.error_avg, p.separate_error_avg, p.reference_error_avg, p.error_ratio, p.face_max,
           p.max_shear_deg, p.separate_max_shear_deg, p.flipped, p.overlaps, p.grain_angle_deg, p.grain_vertex,
           p.separate_iterations, a_uv, lo, hi, area);
    CHECK(p.face_max < 1.0 && a_uv >= lo && a_uv <= hi, "piece %zu: uv area %.9f outside [%.9f, %.9f]", piece, a_uv,
          lo, hi);
    weft_piece_report other;
    CHECK(weft_garment_piece_report(g, 1 - piece, &other) == WEFT_OK, "piece_report %zu", 1 - piece);
    double reference = fmax(p.separate_error_avg, 1e-3 * fmax(p.separate_error_avg, other.separate_error_avg));
    CHECK(p.reference_error_avg == reference, "piece %zu: reference %.17g, documented %.17g", piece,
          p.reference_error_avg, reference);
    CHECK(fabs(p.error_ratio - p.error_avg / reference) <= 1e-15 * p.error_ratio, "piece %zu: ratio %.17g", piece,
          p.error_ratio);
    CHECK(p.error_avg <= 3.0 * reference, "piece %zu: error %.3e over 3 x %.3e", piece, p.error_avg, reference);
    CHECK(p.error_avg <= p.face_max && p.separate_error_avg >= 0.0, "piece %zu: error %.3e, face max %.3e", piece,
          p.error_avg, p.face_max);
    CHECK(p.flipped == 0 && p.overlaps == 0 && p.separate_flipped == 0 && p.separate_overlaps == 0,
          "piece %zu: flipped %u / %u, overlaps %u / %u", piece, p.flipped, p.separate_flipped, p.overlaps,
          p.separate_overlaps);
    CHECK(p.has_grain && p.grain_angle_deg >= 0.0 && p.grain_angle_deg <= 1.0, "piece %zu: warp %.4f deg off the grain",
          piece, p.grain_angle_deg);
    CHECK(p.separate_iterations >= 1 && p.shrinkage_warp_pct == 0.0 && p.shrinkage_weft_pct == 0.0,
          "piece %zu: %u iterations, shrinkage %g %g", piece, p.separate_iterations, p.shrinkage_warp_pct,
          p.shrinkage_weft_pct);
}

/* Solves `g` with `o` (NULL: defaults) and checks the report against the seam reports. */
static weft_garment_report solve_checked(weft_garment *g, const weft_garment_options *o) {
    weft_garment_report rep;
    memset(&rep, 0, sizeof rep);
    weft_status s = weft_garment_solve_with(g, o, &rep);
    CHECK(s == WEFT_OK, "solve_with: %s", weft_status_name(s));
    double worst = 0.0;
    for (size_t seam = 0; seam < 2; ++seam) {
        weft_seam_report r;
        memset(&r, 0, sizeof r);
        CHECK(weft_garment_seam_report(g, seam, &r) == WEFT_OK, "seam_report %zu", seam);
        worst = fmax(worst, r.relative_difference);
    }
    printf("joint: %u iterations + %u Newton steps, converged %d, seam mismatch %.3e, objective %.6e\n",
           rep.iterations, rep.newton_iterations, rep.converged, rep.max_seam_mismatch, rep.objective);
    CHECK(rep.max_seam_mismatch == worst && worst <= 1e-3, "mismatch %.3e, seams %.3e", rep.max_seam_mismatch, worst);
    CHECK(rep.objective >= 0.0 && rep.seconds_separate >= 0.0 && rep.seconds_joint >= 0.0, "objective %g",
          rep.objective);
    return rep;
}

static void test_solve(void) {
    weft_garment *g = two_piece();
    weft_seam_report r;
    memset(&r, 0, sizeof r);
    EXPECT(weft_garment_seam_report(g, 0, &r), WEFT_ERR_INVALID_ARGUMENT, "not solved", NULL);
    weft_piece_report p;
    memset(&p, 0, sizeof p);
    EXPECT(weft_garment_piece_report(g, 0, &p), WEFT_ERR_INVALID_ARGUMENT, "not solved", NULL);
    weft_status s = weft_garment_solve(g);
    CHECK(s == WEFT_OK, "solve: %s", weft_status_name(s));
    static double uv[2 * NV], uv_default[2][2 * NV];
    for (size_t piece = 0; piece < 2; ++piece) {
        for (size_t k = 0; k < 2 * NV; ++k) uv[k] = NAN;
        EXPECT(weft_garment_get_uv(g, piece, uv, NV - 1), WEFT_ERR_BUFFER_TOO_SMALL, NULL, NULL);
        s = weft_garment_get_uv(g, piece, uv_default[piece], NV);
        CHECK(s == WEFT_OK, "get_uv %zu: %s", piece, weft_status_name(s));
        size_t finite = 0;
        for (size_t k = 0; k < 2 * NV; ++k) finite += isfinite(uv_default[piece][k]) != 0;
        CHECK(finite == 2 * NV, "piece %zu: %zu of %d uv finite", piece, finite, 2 * NV);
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
    memset(&p, 0, sizeof p);
    EXPECT(weft_garment_piece_report(g, 2, &p), WEFT_ERR_INVALID_ARGUMENT, "piece 2 is out of range", NULL);
    CHECK(p.error_avg == 0.0 && !p.has_grain, "piece report written for a bad piece");
    EXPECT(weft_garment_piece_report(g, 0, NULL), WEFT_ERR_NULL_ARGUMENT, "out", NULL);
    EXPECT(weft_garment_piece_report(NULL, 0, &p), WEFT_ERR_NULL_ARGUMENT, "garment", NULL);

    /* The defaults, explicitly: the same result bit for bit, and the bounds of the maths. */
    double area[2];
    piece_areas(area);
    weft_garment_options o = weft_garment_options_default();
    weft_garment_report rep = solve_checked(g, &o);
    CHECK(rep.newton_iterations <= o.newton_iterations, "%u Newton steps over the cap %u", rep.newton_iterations,
          o.newton_iterations);
    for (size_t piece = 0; piece < 2; ++piece) {
        CHECK(weft_garment_get_uv(g, piece, uv, NV) == WEFT_OK &&
                  memcmp(uv, uv_default[piece], sizeof uv) == 0,
              "piece %zu: the default options differ from weft_garment_solve", piece);
    }
    for (size_t piece = 0; piece < 2; ++piece) check_piece(g, piece, area[piece]);

    /* A shear limit: the smallest yarn angle 75 degrees keeps every face within 15 degrees of
     * square. The limit bounds the local step's targets (each face's Jacobian is projected
     * onto the Chebyshev Jacobians with a yarn angle in [75, 105] degrees); the uv fits them
     * to the residual of the fit, whose stretch part is D^2: a face's yarn angle is off its
     * target's by about as much as its yarn lengths are off 1, so the limit holds to
     * sqrt(face_max) radians (measured 0.29 degrees over it against 0.78 allowed). Without
     * the limit the joint optimum shears the back 15.1 degrees and the front 25.4. */
    o = weft_garment_options_default();
    o.shear_limit_deg = 75.0;
    solve_checked(g, &o);
    for (size_t piece = 0; piece < 2; ++piece) {
        CHECK(weft_garment_piece_report(g, piece, &p) == WEFT_OK, "piece_report %zu", piece);
        printf("shear limit 75: piece %zu shear %.4f deg (separate %.4f), error %.3e\n", piece, p.max_shear_deg,
               p.separate_max_shear_deg, p.error_avg);
        double allowed = 15.0 + sqrt(p.face_max) * 180.0 / PI;
        CHECK(p.max_shear_deg <= allowed, "piece %zu: shear %.9f deg over the limit's 15 + %.3f", piece,
              p.max_shear_deg, allowed - 15.0);
        check_piece(g, piece, area[piece]);
    }

    /* No polish: no Newton step. */
    o = weft_garment_options_default();
    o.newton_iterations = 0;
    rep = solve_checked(g, &o);
    CHECK(rep.newton_iterations == 0, "%u Newton steps with newton_iterations 0", rep.newton_iterations);

    /* Bad options: refused before anything is solved, naming the field; the garment is left
     * unsolved and the report untouched. */
    struct {
        const char *field;
        weft_garment_options o;
    } bad[5];
    for (int k = 0; k < 5; ++k) bad[k].o = weft_garment_options_default();
    bad[0].field = "options.seam_weight:", bad[0].o.seam_weight = -1.0;
    bad[1].field = "options.piece_error_ratio:", bad[1].o.piece_error_ratio = NAN;
    bad[2].field = "options.method: 7 is not a weft_method", bad[2].o.method = (weft_method)7;
    bad[3].field = "options.shear_limit_deg:", bad[3].o.shear_limit_deg = 95.0;
    bad[4].field = "options.newton_iterations:", bad[4].o.newton_iterations = 20000;
    for (int k = 0; k < 5; ++k) {
        memset(&rep, 0, sizeof rep);
        EXPECT(weft_garment_solve_with(g, &bad[k].o, &rep), WEFT_ERR_INVALID_ARGUMENT, bad[k].field, NULL);
        CHECK(rep.iterations == 0 && rep.objective == 0.0, "report written for bad options %d", k);
        EXPECT(weft_garment_piece_report(g, 0, &p), WEFT_ERR_INVALID_ARGUMENT, "not solved", NULL);
    }
    bad[0].o = weft_garment_options_default();
    bad[0].o.method = WEFT_METHOD_LSCM;
    EXPECT(weft_garment_solve_with(g, &bad[0].o, NULL), WEFT_ERR_INVALID_ARGUMENT, "options.method:", "lscm");
    EXPECT(weft_garment_solve_with(NULL, NULL, NULL), WEFT_ERR_NULL_ARGUMENT, "garment", NULL);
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
