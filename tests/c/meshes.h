/* Test meshes generated in code: grids on z = 0 and on a cylinder (developable). */
#ifndef WEFT_TEST_MESHES_H
#define WEFT_TEST_MESHES_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

typedef struct test_mesh {
    double *positions;    /* vertex_count x 3 */
    uint32_t *triangles;  /* triangle_count x 3 */
    size_t vertex_count;
    size_t triangle_count;
} test_mesh;

/* kind 0: flat 2 x 1 rectangle; kind 1: 2 radians of a unit cylinder, height 1.5. */
static test_mesh make_grid(uint32_t nx, uint32_t ny, int kind) {
    test_mesh m;
    m.vertex_count = (size_t)(nx + 1) * (ny + 1);
    m.triangle_count = (size_t)2 * nx * ny;
    m.positions = (double *)malloc(3 * m.vertex_count * sizeof(double));
    m.triangles = (uint32_t *)malloc(3 * m.triangle_count * sizeof(uint32_t));
    for (uint32_t j = 0; j <= ny; ++j) {
        for (uint32_t i = 0; i <= nx; ++i) {
            double x = (double)i / nx, y = (double)j / ny;
            double *p = m.positions + 3 * ((size_t)j * (nx + 1) + i);
            if (kind == 0) {
                p[0] = 2.0 * x; p[1] = y; p[2] = 0.0;
            } else {
                p[0] = cos(2.0 * x); p[1] = sin(2.0 * x); p[2] = 1.5 * y;
            }
        }
    }
    size_t t = 0;
    for (uint32_t j = 0; j < ny; ++j) {
        for (uint32_t i = 0; i < nx; ++i) {
            uint32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            uint32_t tri[6] = {a, b, d, a, d, c};
            for (int k = 0; k < 6; ++k) m.triangles[t++] = tri[k];
        }
    }
    return m;
}

static void free_grid(test_mesh *m) {
    free(m->positions);
    free(m->triangles);
    m->positions = NULL;
    m->triangles = NULL;
}

#endif
