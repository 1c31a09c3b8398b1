/* Flattens a mesh with weft and writes the flattened piece.
 *
 *   flatten INPUT.obj OUTPUT.obj
 *
 * Reads INPUT (OBJ or OFF), runs the Chebyshev (woven fabric) flattening, prints the error
 * summary and writes OUTPUT with the 3D positions (v), the flattening (vt) and the faces
 * (f a/a b/b c/c). Exit status: 0 on success, 1 on a weft error, 2 on a usage/file error. */
#include "weft.h"

#include <stdio.h>
#include <stdlib.h>

static int fail(const char *what, weft_status status) {
    fprintf(stderr, "%s failed: %s: %s\n", what, weft_status_name(status), weft_last_error_message());
    return 1;
}

static int progress(uint32_t iteration, double objective, void *user_data) {
    (void)user_data;
    if (iteration % 50 == 0) fprintf(stderr, "  iteration %u: objective %.6e\n", iteration, objective);
    return 0; /* non-zero would cancel */
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s INPUT.obj OUTPUT.obj   (weft %s)\n", argv[0], weft_version());
        return 2;
    }
    weft_mesh *mesh = NULL;
    weft_status st = weft_mesh_from_file(argv[1], &mesh);
    if (st != WEFT_OK) return fail("reading the mesh", st);

    weft_solver_options options = weft_solver_options_default();
    options.progress = progress;
    weft_solver *solver = NULL;
    st = weft_solver_new(mesh, NULL, &options, &solver);
    if (st != WEFT_OK) {
        weft_mesh_free(mesh);
        return fail("preparing the solver", st);
    }
    weft_report report;
    weft_error_summary summary;
    st = weft_solver_flatten(solver, &report);
    if (st == WEFT_OK) st = weft_solver_error(solver, &summary);
    if (st != WEFT_OK) {
        weft_solver_free(solver);
        weft_mesh_free(mesh);
        return fail("flattening", st);
    }
    printf("%zu vertices, %zu triangles: %u iterations (%s) in %.3f s\n", weft_mesh_vertex_count(mesh),
           weft_mesh_triangle_count(mesh), report.iterations, report.converged ? "converged" : "not converged",
           report.seconds);
    printf("Chebyshev error: avg %.6e  sum %.6e  face min %.3e max %.3e  flipped %u  max shear %.2f deg\n",
           summary.error_avg, summary.error_sum, summary.face_min, summary.face_max, summary.flipped,
           summary.max_shear_deg);

    size_t nv = weft_mesh_vertex_count(mesh), nt = weft_mesh_triangle_count(mesh);
    double *positions = malloc(3 * nv * sizeof *positions);
    double *uv = malloc(2 * nv * sizeof *uv);
    uint32_t *triangles = malloc(3 * nt * sizeof *triangles);
    int rc = 0;
    if (!positions || !uv || !triangles) {
        fprintf(stderr, "out of memory\n");
        rc = 2;
    } else if ((st = weft_mesh_get_positions(mesh, positions, nv)) != WEFT_OK ||
               (st = weft_mesh_get_triangles(mesh, triangles, nt)) != WEFT_OK ||
               (st = weft_solver_get_uv(solver, uv, nv)) != WEFT_OK) {
        rc = fail("reading the results", st);
    } else {
        FILE *out = fopen(argv[2], "w");
        if (!out) {
            perror(argv[2]);
            rc = 2;
        } else {
            fprintf(out, "# flattened by weft %s: error_avg %.6e\n", weft_version(), summary.error_avg);
            for (size_t i = 0; i < nv; ++i)
                fprintf(out, "v %.17g %.17g %.17g\n", positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
            for (size_t i = 0; i < nv; ++i) fprintf(out, "vt %.17g %.17g\n", uv[2 * i], uv[2 * i + 1]);
            for (size_t t = 0; t < nt; ++t) {
                uint32_t a = triangles[3 * t] + 1, b = triangles[3 * t + 1] + 1, c = triangles[3 * t + 2] + 1;
                fprintf(out, "f %u/%u %u/%u %u/%u\n", a, a, b, b, c, c);
            }
            if (fclose(out) != 0) {
                perror(argv[2]);
                rc = 2;
            } else {
                printf("wrote %s\n", argv[2]);
            }
        }
    }
    free(positions);
    free(uv);
    free(triangles);
    weft_solver_free(solver);
    weft_mesh_free(mesh);
    return rc;
}
