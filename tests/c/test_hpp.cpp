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
    std::printf("weft C++ wrapper tests: %d failures\n", failures);
    return failures == 0 ? 0 : 1;
}
