/* Pattern output from C: a generated cylinder patch is flattened and written as SVG and DXF
 * (plain and ASTM, with a seam allowance and isolines) to files and to buffers; the file and
 * the buffer hold the same bytes, the DXF has the ASTM layers and the piece name, the SVG
 * the cut and sew lines; the _count functions, the size query, short buffers and bad options get their statuses;
 * the outline, the seam allowance and the boundary report against the geometry. Run plain
 * and under ASan+UBSan; the output folder is argv[1] (default "."). */
#include "weft.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "meshes.h"

static char *read_file(const char *path, size_t *size) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc((size_t)n + 1);
    size_t got = fread(text, 1, (size_t)n, f);
    fclose(f);
    text[got] = '\0';
    *size = got;
    return text;
}

/* The DXF (dxf != 0) or SVG text of the solver's piece through its _count function (the
 * size query of the buffer function succeeds too); NULL on failure. */
static char *to_buffer(const weft_solver *solver, const weft_export_options *o, int dxf, size_t *needed) {
    weft_status s = dxf ? weft_export_dxf_count(solver, o, needed) : weft_export_svg_count(solver, o, needed);
    CHECK(s == WEFT_OK, "count: %s", weft_status_name(s));
    if (s != WEFT_OK) return NULL;
    s = dxf ? weft_export_dxf_to_buffer(solver, o, NULL, 0) : weft_export_svg_to_buffer(solver, o, NULL, 0);
    CHECK(s == WEFT_OK, "size query: %s", weft_status_name(s));
    char *buf = malloc(*needed);
    s = dxf ? weft_export_dxf_to_buffer(solver, o, buf, *needed) : weft_export_svg_to_buffer(solver, o, buf, *needed);
    CHECK(s == WEFT_OK, "fill: %s", weft_status_name(s));
    CHECK(buf[*needed - 1] == '\0' && strlen(buf) == *needed - 1, "NUL-terminated");
    return buf;
}

/* The file at `path` holds exactly `text`. */
static void same_as_file(const char *path, const char *text) {
    size_t size = 0;
    char *file = read_file(path, &size);
    CHECK(file != NULL, "cannot read %s", path);
    if (file) {
        CHECK(size == strlen(text) && memcmp(file, text, size) == 0, "%s differs from the buffer", path);
        free(file);
    }
}

int main(int argc, char **argv) {
    const char *dir = argc > 1 ? argv[1] : ".";
    char svg_path[1024], dxf_path[1024], obj_path[1024];
    /* The plain and the sanitizer build may run at once: each has its own files. */
    long pid = (long)getpid();
    snprintf(svg_path, sizeof svg_path, "%s/export_test_%ld.svg", dir, pid);
    snprintf(dxf_path, sizeof dxf_path, "%s/export_test_%ld.dxf", dir, pid);
    snprintf(obj_path, sizeof obj_path, "%s/export_test_%ld.obj", dir, pid);

    /* 2 radians of a unit cylinder, height 1.5 (kind 1): developable. */
    test_mesh g = make_grid(16, 8, 1);
    weft_mesh *mesh = NULL;
    CHECK(weft_mesh_new(g.positions, g.vertex_count, g.triangles, g.triangle_count, &mesh) == WEFT_OK, "mesh");
    weft_solver *solver = NULL;
    weft_report report;
    CHECK(weft_solver_new(mesh, NULL, NULL, &solver) == WEFT_OK, "solver");
    CHECK(weft_solver_flatten(solver, &report) == WEFT_OK, "flatten");

    /* Plain SVG with a seam allowance and isolines: cut line (a path with arcs), sew line
     * (the outline polygon), grain line, isolines, the name. */
    weft_export_options o = weft_export_options_default();
    CHECK(o.units == WEFT_UNITS_MM && o.scale == 1.0 && !o.astm && o.name == NULL && o.seam_allowance == 0.0,
          "defaults");
    o.seam_allowance = 0.05;
    o.isoline_spacing = 0.2;
    o.name = "Sleeve & cuff";
    CHECK(weft_export_svg(solver, &o, svg_path) == WEFT_OK, "svg to file");
    size_t needed = 0;
    char *svg = to_buffer(solver, &o, 0, &needed);
    if (svg) {
        same_as_file(svg_path, svg);
        CHECK(strstr(svg, "<g id=\"cut_line\"") && strstr(svg, "<path d=\"M ") && strstr(svg, " A "),
              "SVG cut line with arcs");
        CHECK(strstr(svg, "<g id=\"sew_line\"") && strstr(svg, "<polygon points=\""), "SVG sew line");
        CHECK(strstr(svg, "id=\"grain_line\"") && strstr(svg, "id=\"isolines_u\"") && strstr(svg, "data-level"),
              "SVG grain line and isolines");
        CHECK(strstr(svg, "Sleeve &amp; cuff") != NULL, "SVG label escaped");
        CHECK(strstr(svg, "width=\"") && strstr(svg, "mm\" height=\""), "SVG in mm");
        /* One byte short: refused, the buffer untouched. */
        char *small = malloc(needed);
        memset(small, 'x', needed);
        EXPECT(weft_export_svg_to_buffer(solver, &o, small, needed - 1), WEFT_ERR_BUFFER_TOO_SMALL, "bytes",
               "weft_export_svg_count");
        CHECK(small[0] == 'x' && small[needed - 1] == 'x', "short buffer untouched");
        free(small);
        free(svg);
    }

    /* ASTM DXF in cm at scale 10: layers 1, 7, 8, 14, the block and the piece name. */
    o.astm = true;
    o.units = WEFT_UNITS_CM;
    o.scale = 10.0;
    CHECK(weft_export_dxf(solver, &o, dxf_path) == WEFT_OK, "dxf to file");
    char *dxf = to_buffer(solver, &o, 1, &needed);
    if (dxf) {
        same_as_file(dxf_path, dxf);
        CHECK(strstr(dxf, "AC1009") && strstr(dxf, "$INSUNITS\n 70\n5\n"), "R12 in cm");
        const char *layers[] = {"\n  8\n1\n", "\n  8\n7\n", "\n  8\n8\n", "\n  8\n14\n"};
        for (int k = 0; k < 4; ++k) CHECK(strstr(dxf, layers[k]) != NULL, "ASTM layer %d", k);
        CHECK(strstr(dxf, "Piece Name: Sleeve & cuff") && strstr(dxf, "Quantity: 1"), "ASTM piece text");
        CHECK(strstr(dxf, "BLOCK\n") && strstr(dxf, "Sleeve___cuff") && strstr(dxf, "INSERT\n"), "ASTM block");
        free(dxf);
    }
    /* Plain DXF: named layers; the OpenSCAD flavour: one LWPOLYLINE. */
    o.astm = false;
    dxf = to_buffer(solver, &o, 1, &needed);
    if (dxf) {
        CHECK(strstr(dxf, "CUT_LINE") && strstr(dxf, "SEW_LINE") && strstr(dxf, "ISOLINES_U"), "plain layers");
        free(dxf);
    }
    o.dxf_flavor = WEFT_DXF_FLAVOR_OPENSCAD;
    dxf = to_buffer(solver, &o, 1, &needed);
    if (dxf) {
        CHECK(strstr(dxf, "LWPOLYLINE") && !strstr(dxf, "ISOLINES_U") && strstr(dxf, "AC1015"), "openscad");
        free(dxf);
    }
    o.astm = true;
    EXPECT(weft_export_dxf(solver, &o, dxf_path), WEFT_ERR_INVALID_ARGUMENT, "contradicts", NULL);

    /* Bad options name the field. */
    weft_export_options bad = weft_export_options_default();
    bad.units = 9;
    EXPECT(weft_export_svg_to_buffer(solver, &bad, NULL, 0), WEFT_ERR_INVALID_ARGUMENT, "options.units", NULL);
    EXPECT(weft_export_svg_count(solver, &bad, &needed), WEFT_ERR_INVALID_ARGUMENT, "options.units", NULL);
    bad = weft_export_options_default();
    bad.seam_allowance = -1.0;
    EXPECT(weft_export_dxf_to_buffer(solver, &bad, NULL, 0), WEFT_ERR_INVALID_ARGUMENT, "seam allowance", NULL);
    EXPECT(weft_export_svg_to_buffer(solver, NULL, NULL, 5), WEFT_ERR_NULL_ARGUMENT, "buffer", NULL);
    EXPECT(weft_export_svg_count(solver, NULL, NULL), WEFT_ERR_NULL_ARGUMENT, "count", NULL);
    EXPECT(weft_export_svg(NULL, NULL, svg_path), WEFT_ERR_NULL_ARGUMENT, "solver", NULL);

    /* OBJ from the solver and from its uv: the same bytes. */
    size_t nv = weft_solver_vertex_count(solver);
    double *uv = malloc(2 * nv * sizeof(double));
    CHECK(weft_solver_get_uv(solver, uv, nv) == WEFT_OK, "uv");
    CHECK(weft_export_obj(solver, obj_path) == WEFT_OK, "obj to file");
    size_t obj_size = 0;
    CHECK(weft_export_obj_uv_count(mesh, uv, nv, &obj_size) == WEFT_OK, "obj size");
    char *obj = malloc(obj_size);
    CHECK(weft_export_obj_uv_to_buffer(mesh, uv, nv, obj, obj_size) == WEFT_OK, "obj buffer");
    same_as_file(obj_path, obj);
    CHECK(strncmp(obj, "# written by weft", 17) == 0 && strstr(obj, "\nvt ") && strstr(obj, "\nf 1/1 "), "OBJ");
    free(obj);

    /* The outline: 2 (16 + 8) points, counter-clockwise, its area that of the unrolled
     * cylinder patch: 16 chords of 2 sin(1/16) times the height 1.5. */
    size_t count = 0;
    CHECK(weft_outline_count(solver, &count) == WEFT_OK && count == 48, "outline count %zu", count);
    uint32_t *vertices = malloc(count * sizeof(uint32_t));
    double *points = malloc(2 * count * sizeof(double));
    CHECK(weft_outline(solver, vertices, points, count) == WEFT_OK, "outline");
    double area = 0.0;
    for (size_t i = 0; i < count; ++i) {
        size_t j = (i + 1) % count;
        area += 0.5 * (points[2 * i] * points[2 * j + 1] - points[2 * j] * points[2 * i + 1]);
        CHECK(points[2 * i] == uv[2 * vertices[i]] && points[2 * i + 1] == uv[2 * vertices[i] + 1], "point %zu", i);
    }
    CHECK(fabs(area - 1.5 * 32.0 * sin(1.0 / 16.0)) < 1e-5, "outline area %.15g", area);
    EXPECT(weft_outline(solver, vertices, NULL, count - 1), WEFT_ERR_BUFFER_TOO_SMALL, "weft_outline_count", NULL);

    /* The seam allowance, arcs split every 5 degrees: every point 0.05 outside the outline. */
    size_t rows = 0;
    CHECK(weft_seam_allowance_count(solver, 0.05, 5.0, &rows) == WEFT_OK && rows > 48, "rows %zu", rows);
    double *cut = malloc(3 * rows * sizeof(double));
    CHECK(weft_seam_allowance(solver, 0.05, 5.0, cut, rows) == WEFT_OK, "seam allowance");
    double worst = 0.0;
    for (size_t r = 0; r < rows; ++r) {
        double best = INFINITY;
        for (size_t i = 0; i < count; ++i) {
            const double *a = points + 2 * i, *b = points + 2 * ((i + 1) % count);
            double ex = b[0] - a[0], ey = b[1] - a[1];
            double t = ((cut[3 * r] - a[0]) * ex + (cut[3 * r + 1] - a[1]) * ey) / (ex * ex + ey * ey);
            t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
            double dx = cut[3 * r] - a[0] - t * ex, dy = cut[3 * r + 1] - a[1] - t * ey;
            double dist = sqrt(dx * dx + dy * dy);
            if (dist < best) best = dist;
        }
        if (fabs(best - 0.05) > worst) worst = fabs(best - 0.05);
        CHECK(cut[3 * r + 2] == 0.0, "sampled rows have no bulge");
    }
    CHECK(worst < 1e-9, "seam allowance off by %g", worst);

    /* The boundary report: the bottom edge (vertex 0 to 16) is 16 chords of the unit circle
     * over 2 radians: 32 sin(1/16) in 3D, the same in the (developable) pattern. */
    weft_boundary_segment_report seg;
    CHECK(weft_boundary_segment(solver, 0, 16, &seg) == WEFT_OK, "segment");
    double chords = 32.0 * sin(1.0 / 16.0);
    CHECK(seg.edge_count == 16 && fabs(seg.length_3d - chords) < 1e-12, "3D %.15g vs %.15g", seg.length_3d, chords);
    CHECK(fabs(seg.length_uv - chords) < 1e-4 * chords, "uv %.15g vs %.15g", seg.length_uv, chords);
    weft_boundary_segment_report whole;
    CHECK(weft_boundary_segment_uv(mesh, uv, nv, 0, 0, &whole) == WEFT_OK && whole.edge_count == 48, "loop");
    CHECK(fabs(whole.length_3d - 2.0 * (chords + 1.5)) < 1e-12, "perimeter %.15g", whole.length_3d);
    EXPECT(weft_boundary_segment(solver, 0, 17 * 4 + 5, &seg), WEFT_ERR_INVALID_ARGUMENT, "vertex 73",
           "not on the boundary");

    free(cut);
    free(vertices);
    free(points);
    free(uv);
    weft_solver_free(solver);
    weft_mesh_free(mesh);
    free_grid(&g);
    remove(svg_path);
    remove(dxf_path);
    remove(obj_path);
    printf("weft C export tests: %d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
