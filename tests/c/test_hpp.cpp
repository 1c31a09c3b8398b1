// Tests of the C++17 RAII wrapper weft.hpp.
#include "weft.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <type_traits>

static int failures = 0;
#define EXPECT(cond)                                                             \
    do {                                                                         \
        if (!(cond)) {                                                           \
            ++failures;                                                          \
            std::fprintf(stderr, "%s:%d: EXPECT(%s) failed\n", __FILE__, __LINE__, #cond); \
        }                                                                        \
    } while (0)

static_assert(!std::is_copy_constructible<weft::Solver>::value, "move-only");
static_assert(std::is_nothrow_move_constructible<weft::Mesh>::value, "movable");

static weft::Mesh cylinder(unsigned nx, unsigned ny) {
    std::vector<double> p;
    std::vector<std::uint32_t> t;
    for (unsigned j = 0; j <= ny; ++j)
        for (unsigned i = 0; i <= nx; ++i) {
            double x = 2.0 * i / nx, y = 1.5 * j / ny;
            p.insert(p.end(), {std::cos(x), std::sin(x), y});
        }
    for (unsigned j = 0; j < ny; ++j)
        for (unsigned i = 0; i < nx; ++i) {
            std::uint32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            t.insert(t.end(), {a, b, d, a, d, c});
        }
    return weft::Mesh(p, t);
}

// Half a tube over the angles [theta0, theta0 + pi], height 1.5; `bulge` widens its middle.
static weft::Mesh half_tube(double theta0, bool bulge, unsigned nx, unsigned ny) {
    const double pi = 3.14159265358979323846;
    std::vector<double> p;
    std::vector<std::uint32_t> t;
    for (unsigned j = 0; j <= ny; ++j)
        for (unsigned i = 0; i <= nx; ++i) {
            double s = double(i) / nx, y = double(j) / ny, theta = theta0 + pi * s;
            double r = 1.0 + (bulge ? 0.2 * std::sin(pi * s) * std::sin(pi * s) * std::sin(pi * y) : 0.0);
            p.insert(p.end(), {r * std::cos(theta), r * std::sin(theta), 1.5 * y});
        }
    for (unsigned j = 0; j < ny; ++j)
        for (unsigned i = 0; i < nx; ++i) {
            std::uint32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            t.insert(t.end(), {a, b, d, a, d, c});
        }
    return weft::Mesh(p, t);
}

// weft::Garment: a front and a back sewn at both sides; the seams match within 0.1 %, the uv
// is finite, and a seam naming a vertex beyond the mesh throws naming it.
static void test_garment() {
    static_assert(!std::is_copy_constructible<weft::Garment>::value, "move-only");
    const unsigned nx = 12, ny = 16;
    const double pi = 3.14159265358979323846, grain[3] = {0.0, 0.0, 1.0};
    auto column = [&](unsigned i) {
        std::vector<std::uint32_t> out;
        for (unsigned j = 0; j <= ny; ++j) out.push_back(j * (nx + 1) + i);
        return out;
    };
    weft::Garment g;
    EXPECT(g.add_piece("front", half_tube(-0.5 * pi, true, nx, ny), grain) == 0);
    EXPECT(g.add_piece("back", half_tube(0.5 * pi, false, nx, ny), grain) == 1);
    EXPECT(g.add_seam(0, column(nx), 1, column(0)) == 0);
    EXPECT(g.add_seam(1, column(nx), 0, column(0)) == 1);
    try {
        g.seam_report(0);
        EXPECT(false);
    } catch (const weft::Error &e) {
        EXPECT(e.status() == WEFT_ERR_INVALID_ARGUMENT && e.message().find("not solved") != std::string::npos);
    }
    g.solve();
    for (std::size_t k = 0; k < g.piece_count(); ++k) {
        std::vector<double> uv = g.uv(k);
        EXPECT(uv.size() == 2 * (nx + 1) * (ny + 1));
        bool finite = true;
        for (double x : uv) finite = finite && std::isfinite(x);
        EXPECT(finite);
    }
    // The piece reports: the error within 3x the piece's reference (its separate error,
    // floored at 1e-3 of the largest), no flips, the warp on the grain within 1 degree.
    std::vector<weft_piece_report> pieces = g.piece_report();
    EXPECT(pieces.size() == 2);
    const double largest = std::fmax(pieces[0].separate_error_avg, pieces[1].separate_error_avg);
    for (const weft_piece_report &p : pieces) {
        std::printf("garment piece: error %.3e (separate %.3e, ratio %.3f), shear %.2f deg, grain %.4f deg\n",
                    p.error_avg, p.separate_error_avg, p.error_ratio, p.max_shear_deg, p.grain_angle_deg);
        EXPECT(p.reference_error_avg == std::fmax(p.separate_error_avg, 1e-3 * largest));
        EXPECT(p.error_avg <= 3.0 * p.reference_error_avg && p.flipped == 0 && p.overlaps == 0);
        EXPECT(p.has_grain && p.grain_angle_deg <= 1.0);
    }
    // Options: the defaults give the same uv as solve(); no polish gives no Newton step; a
    // shear limit of 75 degrees keeps every face within 15 degrees of square to the error
    // level (sqrt(face_max) radians: see tests/c/test_garment.c); a bad field is named.
    std::vector<double> before = g.uv(0);
    weft_garment_options o = weft::garment_options_default();
    weft_garment_report rep = g.solve(o);
    EXPECT(g.uv(0) == before && rep.max_seam_mismatch <= 1e-3 && rep.newton_iterations <= o.newton_iterations);
    o.newton_iterations = 0;
    EXPECT(g.solve(o).newton_iterations == 0);
    o = weft::garment_options_default();
    o.shear_limit_deg = 75.0;
    g.solve(o);
    for (const weft_piece_report &p : g.piece_report())
        EXPECT(p.max_shear_deg <= 15.0 + std::sqrt(p.face_max) * 180.0 / pi);
    o.seam_weight = -1.0;
    try {
        g.solve(o);
        EXPECT(false);
    } catch (const weft::Error &e) {
        EXPECT(e.status() == WEFT_ERR_INVALID_ARGUMENT && e.message().find("options.seam_weight:") != std::string::npos);
    }
    try {
        g.piece_report(0);
        EXPECT(false);
    } catch (const weft::Error &e) {
        EXPECT(e.message().find("not solved") != std::string::npos);
    }
    g.solve();
    std::vector<weft_seam_report> seams = g.seam_report();
    EXPECT(seams.size() == 2);
    for (const weft_seam_report &r : seams) {
        double rel = std::fabs(r.uv_length_a - r.uv_length_b) / std::fmax(r.uv_length_a, r.uv_length_b);
        std::printf("garment seam: uv %.6f / %.6f, relative difference %.3e\n", r.uv_length_a, r.uv_length_b, rel);
        EXPECT(rel <= 1e-3 && r.uv_length_a > 1.4 && r.uv_length_a < 1.7);
    }
    try {
        g.uv(2);
        EXPECT(false);
    } catch (const weft::Error &e) {
        EXPECT(e.status() == WEFT_ERR_INVALID_ARGUMENT && e.message().find("piece 2") != std::string::npos);
    }
    g.add_seam(1, {0, 1000}, 0, {0, 1});
    try {
        g.solve();
        EXPECT(false);
    } catch (const weft::Error &e) {
        EXPECT(e.status() == WEFT_ERR_INVALID_ARGUMENT);
        EXPECT(e.message().find("piece \"back\"") != std::string::npos);
        EXPECT(e.message().find("vertex 1000 is out of range") != std::string::npos);
    }
    weft::Garment moved = std::move(g);
    EXPECT(moved.piece_count() == 2 && moved.seam_count() == 3);
}

static void test_pattern_export();

int main() {
    EXPECT(weft::version() == weft_version());
    weft::Mesh mesh = cylinder(16, 8);
    EXPECT(mesh.vertex_count() == 17 * 9 && mesh.triangle_count() == 256);
    mesh.validate();

    weft_solver_options o = weft_solver_options_default();
    o.tolerance = 1e-9;
    weft::Solver solver(mesh, nullptr, o);
    weft_report r = solver.flatten();
    EXPECT(r.error_avg < 1e-8);
    EXPECT(solver.uv().size() == 2 * mesh.vertex_count());
    EXPECT(solver.face_errors().size() == 256 && solver.shear_angles().size() == 256);
    EXPECT(solver.face_metrics().size() == 256);
    EXPECT(solver.objective_history().size() == weft_solver_objective_history_length(solver.get()));
    EXPECT(solver.objective_history().size() > solver.iterations());
    EXPECT(solver.error().flipped == 0);
    EXPECT(solver.overlaps() == 0);  // a developable patch unrolls without overlap
    {
        // One thread (the caller's) gives the bits of the automatic count.
        weft::set_threads(1);
        EXPECT(weft::threads() == 1);
        weft::Solver serial(mesh, nullptr, o);
        serial.flatten();
        EXPECT(serial.uv() == solver.uv());
        bool threw = false;
        try {
            weft::set_threads(5000);
        } catch (const weft::Error &) {
            threw = true;
        }
        EXPECT(threw && weft::threads() == 1);
        weft::set_threads(0);
        EXPECT(weft::threads() >= 1);
    }
    {
        weft::Solver fresh(mesh, nullptr, o);
        bool threw = false;
        try {
            fresh.overlaps();  // no uv yet
        } catch (const weft::Error &e) {
            threw = e.status() == WEFT_ERR_INVALID_ARGUMENT;
        }
        EXPECT(threw);
    }

    // Errors are exceptions carrying status and message.
    {
        // The grain along the cylinder's axis (z) through vertex 4 + 3 * 17.
        weft::Constraints grain;
        grain.set_grain(0.0, 0.0, 1.0, 4 + 3 * 17);
        weft::Solver g(mesh, grain, o);
        g.flatten();
        weft_grain_report gr = g.grain();
        EXPECT(gr.vertex == 4 + 3 * 17 && gr.angle_deg <= 0.5 && std::fabs(gr.direction[2] - 1.0) < 1e-9);
        EXPECT(g.error().error_avg <= 1e-12);
        try {
            grain.set_grain(0.0, 0.0, 0.0);
            EXPECT(false);
        } catch (const weft::Error &e) {
            EXPECT(e.status() == WEFT_ERR_INVALID_ARGUMENT);
        }
        try {
            (void)solver.grain();
            EXPECT(false);
        } catch (const weft::Error &e) {
            EXPECT(e.message().find("no grain") != std::string::npos);
        }
    }
    try {
        weft::Mesh bad({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 7});
        EXPECT(false);
    } catch (const weft::Error &e) {
        EXPECT(e.status() == WEFT_ERR_INVALID_MESH);
        EXPECT(e.message().find("face 0") != std::string::npos);
        EXPECT(std::strstr(e.what(), "WEFT_ERR_INVALID_MESH") != nullptr);
    }
    try {
        weft::Mesh::from_file("/nonexistent/weft.obj");
        EXPECT(false);
    } catch (const weft::Error &e) {
        EXPECT(e.status() == WEFT_ERR_IO);
    }

    // Cancel via the callback, then continue; a throwing callback is rethrown, not unwound
    // through C, and the solver stays usable.
    weft_solver_options o2 = weft_solver_options_default();
    o2.tolerance = 0.0;
    o2.max_iterations = 6;
    weft::Solver s2(mesh, nullptr, o2);
    // Every iteration runs under the motion rule at tolerance 0; the quality rule would stop
    // this exact cylinder at once.
    s2.set_stop_rule(WEFT_STOP_RULE_MOTION);
    unsigned calls = 0;
    s2.set_progress([&](std::uint32_t it, double) { ++calls; return it < 2; });
    try {
        s2.flatten();
        EXPECT(false);
    } catch (const weft::Error &e) {
        EXPECT(e.status() == WEFT_ERR_CANCELLED);
    }
    EXPECT(calls == 2 && s2.iterations() == 2);
    s2.set_progress([](std::uint32_t it, double) -> bool {
        if (it == 4) throw std::logic_error("from the callback");
        return true;
    });
    try {
        s2.flatten();
        EXPECT(false);
    } catch (const std::logic_error &e) {
        EXPECT(std::string(e.what()) == "from the callback");
    }
    EXPECT(s2.iterations() == 4);
    s2.set_progress(nullptr);
    EXPECT(s2.flatten().iterations == 6 && s2.iterations() == 10);

    weft::Constraints c;
    c.pin_uv(0, 1.0, 2.0).same_v({0, 1, 2});
    weft::Solver s3(mesh, c);
    s3.flatten();
    std::vector<double> uv = s3.uv();
    EXPECT(uv[0] == 1.0 && uv[1] == 2.0 && std::fabs(uv[5] - 2.0) < 1e-12);

    weft::Solver moved = std::move(s3);
    EXPECT(moved.vertex_count() == mesh.vertex_count());
    test_garment();
    test_pattern_export();
    std::printf("weft C++ wrapper tests: %d failures\n", failures);
    return failures == 0 ? 0 : 1;
}

// weft::Pattern: the SVG, DXF and OBJ strings equal the files, over a solver and over a uv
// array; the outline, the seam allowance and the boundary report of the unrolled cylinder.
static void test_pattern_export() {
    weft::Mesh mesh = cylinder(16, 8);
    weft::Solver solver(mesh);
    solver.flatten();
    weft::Pattern from_solver(solver);
    weft::Pattern from_uv(mesh, solver.uv());
    weft::ExportOptions o;
    o.name = "Back";
    o.c.astm = true;
    o.c.seam_allowance = 0.05;
    o.c.isoline_spacing = 0.25;
    std::string dxf = from_solver.dxf(o);
    EXPECT(dxf == from_uv.dxf(o));
    EXPECT(dxf.find("Piece Name: Back") != std::string::npos && dxf.find("\n  8\n14\n") != std::string::npos);
    EXPECT(dxf.back() == '\n' && dxf.find('\0') == std::string::npos);
    std::string svg = from_uv.svg();
    EXPECT(svg == from_solver.svg() && svg.find("<g id=\"cut_line\"") != std::string::npos);
    EXPECT(from_solver.obj() == from_uv.obj());
    const std::string path = "weft_hpp_export_test.dxf";
    from_uv.write_dxf(path, o);
    std::FILE *f = std::fopen(path.c_str(), "rb");
    std::string file;
    if (f) {
        char chunk[4096];
        std::size_t got;
        while ((got = std::fread(chunk, 1, sizeof chunk, f)) > 0) file.append(chunk, got);
        std::fclose(f);
    }
    std::remove(path.c_str());
    EXPECT(file == dxf);

    std::vector<std::uint32_t> loop = from_solver.outline_vertices();
    std::vector<double> pts = from_solver.outline_uv();
    EXPECT(loop.size() == 48 && pts.size() == 96 && loop[0] == from_uv.outline_vertices()[0]);
    std::vector<double> cut = from_solver.seam_allowance(0.05, 5.0);
    EXPECT(cut.size() % 3 == 0 && cut.size() / 3 > 48);
    weft_boundary_segment_report seg = from_solver.boundary_segment(0, 16);
    double chords = 32.0 * std::sin(1.0 / 16.0);
    EXPECT(seg.edge_count == 16 && std::fabs(seg.length_3d - chords) < 1e-12);
    EXPECT(std::fabs(seg.length_uv - chords) < 1e-4 * chords);
    try {
        (void)from_solver.boundary_segment(0, 17 * 4 + 5);
        EXPECT(false);
    } catch (const weft::Error &e) {
        EXPECT(e.status() == WEFT_ERR_INVALID_ARGUMENT && e.message().find("vertex 73") != std::string::npos);
    }
    try {
        weft::ExportOptions bad;
        bad.c.units = 9;
        (void)from_uv.svg(bad);
        EXPECT(false);
    } catch (const weft::Error &e) {
        EXPECT(e.message().find("options.units") != std::string::npos);
    }
}
