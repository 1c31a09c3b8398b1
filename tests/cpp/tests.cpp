// weft's C++ comparison tests: OpenMesh in and out, weft through weft.hpp, CGAL 5.5's
// Surface_mesh_parameterization methods as the reference. One executable, one ctest entry per
// subcommand (see CMakeLists.txt). Exit status: 0 pass, 1 fail, 77 skipped.
#include "common.hpp"
#include "openmesh_io.hpp"

#include <weft.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace wt;

namespace {

constexpr int kSkip = 77;

std::string fmt(const char *f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char *f, ...) {
    char buf[1024];
    va_list ap;
    va_start(ap, f);
    std::vsnprintf(buf, sizeof buf, f, ap);
    va_end(ap);
    return buf;
}

/** Counts checks; prints one line per check. */
struct Checks {
    int run = 0, failed = 0;
    void operator()(bool ok, const std::string &what) {
        ++run;
        failed += ok ? 0 : 1;
        std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
    }
    int finish(const char *name) const {
        std::printf("%s: %d checks, %d failed\n", name, run, failed);
        return failed == 0 && run > 0 ? 0 : 1;
    }
};

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

weft::Mesh to_weft(const MeshData &m) { return weft::Mesh(m.pos, m.tri); }

weft_solver_options options(weft_method method, weft_lscm_weighting w = WEFT_LSCM_WEIGHTING_AREA) {
    weft_solver_options o = weft_solver_options_default();
    o.method = method;
    o.lscm_weighting = w;
    return o;
}

struct WeftRun {
    std::vector<double> uv;
    weft_error_summary error{};
    weft_report report{};
    double seconds = 0;  // solver construction + flatten
};

/** weft's method as the paper states it: the unconstrained iterations, compared with CGAL's
 *  methods, none of which guarantees injectivity either. weft's default adds the injectivity
 *  safeguards (a different, cuttable optimum on folding pieces such as Octo_cut2; its
 *  numbers are in BENCHMARKS.md). */
WeftRun run_weft(const weft::Mesh &mesh, const weft_solver_options &o, const weft::Constraints *c = nullptr) {
    WeftRun r;
    const double t0 = now();
    weft::Solver s(mesh, c, o);
    s.set_injective(false);
    r.report = s.flatten();
    r.seconds = now() - t0;
    r.uv = s.uv();
    r.error = s.error();
    return r;
}

/** weft's Chebyshev error of any uv (set as a warm start of an LSCM solver, never iterated). */
weft_error_summary measure(const weft::Mesh &mesh, const std::vector<double> &uv) {
    weft::Solver s(mesh, nullptr, options(WEFT_METHOD_LSCM));
    s.set_uv(uv);
    return s.error();
}

/** Weft LSCM with the two pins where CGAL's Two_vertices_parameterizer_3 puts them. */
std::vector<double> weft_lscm_pinned(const MeshData &m, std::uint32_t a, std::uint32_t b, weft_lscm_weighting w) {
    weft::Constraints c;
    c.pin_uv(a, 0.0, 0.5).pin_uv(b, 1.0, 0.5);
    return run_weft(to_weft(m), options(WEFT_METHOD_LSCM, w), &c).uv;
}

// ------------------------------------------------------------------------------------------
// generate DIR: the generated meshes as OBJ files written by OpenMesh (fixture of other tests)
int test_generate(const fs::path &dir) {
    Checks check;
    fs::create_directories(dir);
    for (const MeshData &m : generated_meshes()) {
        save_openmesh(to_openmesh(m), (dir / (m.name + ".obj")).string());
        check(fs::exists(dir / (m.name + ".obj")), fmt("%s.obj written (%zu vertices, %zu faces)", m.name.c_str(), m.nv(), m.nf()));
    }
    return check.finish("generate");
}

// openmesh_io DIR: OpenMesh load -> weft -> uv as OpenMesh texcoords -> save -> reload
int test_openmesh_io(const fs::path &dir) {
    Checks check;
    for (const MeshData &gen : generated_meshes()) {
        const std::string in = (dir / (gen.name + ".obj")).string();
        OMesh om = load_openmesh(in);
        const MeshData m = from_openmesh(om, gen.name);
        check(m.pos == gen.pos && m.tri == gen.tri,
              fmt("%s: OpenMesh reads back the float32-exact coordinates and faces bit for bit", m.name.c_str()));
        // weft reads the decimal text as f64, OpenMesh through float32: equal up to float32 rounding.
        const weft::Mesh own = weft::Mesh::from_file(in);
        const std::vector<double> own_pos = own.positions();
        double rel = 0;
        for (std::size_t i = 0; i < own_pos.size() && own_pos.size() == m.pos.size(); ++i)
            rel = std::max(rel, std::abs(own_pos[i] - m.pos[i]) / std::max(std::abs(m.pos[i]), 1e-30));
        check(own.triangles() == m.tri && own_pos.size() == m.pos.size() && rel <= 0x1p-24,
              fmt("%s: weft_mesh_from_file reads the same faces as OpenMesh, coordinates equal up to float32 rounding (max relative %.2e <= 2^-24)",
                  m.name.c_str(), rel));

        const weft::Mesh wm = to_weft(m);
        weft::Solver solver(wm);
        const weft_report rep = solver.flatten();
        const std::vector<double> uv = solver.uv();
        om.request_vertex_texcoords2D();
        for (auto v : om.vertices()) om.set_texcoord2D(v, OMesh::TexCoord2D(uv[2 * v.idx()], uv[2 * v.idx() + 1]));
        const std::string out = (dir / (m.name + "_weft.obj")).string();
        save_openmesh(om, out, true);

        OMesh back = load_openmesh(out, true);
        double worst = 0;
        bool same_faces = back.n_faces() == om.n_faces() && back.n_vertices() == om.n_vertices();
        for (auto v : back.vertices())
            for (int c = 0; c < 2; ++c) worst = std::max(worst, std::abs(back.texcoord2D(v)[c] - uv[2 * v.idx() + c]));
        const double scale = uv_diameter(uv);
        check(same_faces && worst <= 1e-6 * scale,
              fmt("%s: %u iterations, error_avg %.3g; uv saved as texcoords and read back within %.1e of the uv diameter (float32: <= 1e-6)",
                  m.name.c_str(), rep.iterations, rep.error_avg, worst / scale));
        const weft_error_summary e = measure(wm, [&] {
            std::vector<double> t(uv.size());
            for (auto v : back.vertices()) t[2 * v.idx()] = back.texcoord2D(v)[0], t[2 * v.idx() + 1] = back.texcoord2D(v)[1];
            return t;
        }());
        check(std::abs(e.error_avg - rep.error_avg) <= 1e-5 * std::max(rep.error_avg, 1e-3),
              fmt("%s: the saved texcoords keep the Chebyshev error (%.6g vs %.6g)", m.name.c_str(), e.error_avg, rep.error_avg));
    }
    return check.finish("openmesh_io");
}

// check_textured FILE MAX_ERROR: a textured OBJ (the example's output) has usable uv
int test_check_textured(const std::string &path, double max_error) {
    Checks check;
    OMesh om = load_openmesh(path, true);
    const MeshData m = from_openmesh(om, path);
    std::vector<double> uv(2 * m.nv());
    for (auto v : om.vertices()) uv[2 * v.idx()] = om.texcoord2D(v)[0], uv[2 * v.idx() + 1] = om.texcoord2D(v)[1];
    const weft_error_summary e = measure(to_weft(m), uv);
    check(e.flipped == 0 && e.error_avg < max_error,
          fmt("%s: %zu faces, texcoords give Chebyshev error_avg %.3g (< %g), %u flipped", path.c_str(), m.nf(), e.error_avg, max_error, e.flipped));
    return check.finish("check_textured");
}

// ------------------------------------------------------------------------------------------
double area_spread(const MeshData &m) {
    double lo = 1e300, hi = 0;
    for (std::size_t f = 0; f < m.nf(); ++f) {
        MeshData one;
        one.pos = m.pos;
        one.tri = {m.tri[3 * f], m.tri[3 * f + 1], m.tri[3 * f + 2]};
        const double a = area3d(one);
        lo = std::min(lo, a), hi = std::max(hi, a);
    }
    return hi / lo;
}

// lscm_uniform: weft LSCM == CGAL LSCM up to a similarity on equal-area meshes, same pins
int test_lscm_uniform() {
    Checks check;
    for (const MeshData &m : {octahedron_cap(8), icosahedron_cap(6), sheared_square(16)}) {
        std::uint32_t a, b;
        far_boundary_pair(m, a, b);
        const CgalResult cg = cgal_parameterize(CgalMethod::LSCM, m, a, b);
        if (cg.status != 0) {
            check(false, fmt("%s: CGAL LSCM failed with code %d", m.name.c_str(), cg.status));
            continue;
        }
        const std::vector<double> w = weft_lscm_pinned(m, a, b, WEFT_LSCM_WEIGHTING_AREA);
        const double diam = uv_diameter(cg.uv);
        const double rms = similarity_rms(w, cg.uv) / diam;
        double raw = 0;
        for (std::size_t i = 0; i < w.size(); ++i) raw = std::max(raw, std::abs(w[i] - cg.uv[i]));
        check(area_spread(m) < 1 + 1e-9 && rms < 1e-6,
              fmt("%s (%zu faces, area max/min %.12f, pins %u %u): weft LSCM vs CGAL LSCM, RMS after similarity %.2e of the uv diameter (< 1e-6); max |du| without similarity %.2e",
                  m.name.c_str(), m.nf(), area_spread(m), a, b, rms, raw / diam));
    }
    return check.finish("lscm_uniform");
}

// lscm_weighting: on irregular meshes CGAL's LSCM is the area^2-weighted one
int test_lscm_weighting() {
    Checks check;
    for (const MeshData &m : {noisy_hemisphere(12, 0.6), hemisphere(12), saddle(24)}) {
        std::uint32_t a, b;
        far_boundary_pair(m, a, b);
        const CgalResult cg = cgal_parameterize(CgalMethod::LSCM, m, a, b);
        if (cg.status != 0) {
            check(false, fmt("%s: CGAL LSCM failed with code %d", m.name.c_str(), cg.status));
            continue;
        }
        const double diam = uv_diameter(cg.uv);
        const double r1 = similarity_rms(weft_lscm_pinned(m, a, b, WEFT_LSCM_WEIGHTING_AREA), cg.uv) / diam;
        const double r2 = similarity_rms(weft_lscm_pinned(m, a, b, WEFT_LSCM_WEIGHTING_AREA_SQUARED), cg.uv) / diam;
        check(r2 < 1e-6 && r1 > 1e-5,
              fmt("%s (area max/min %.2f): RMS to CGAL LSCM after similarity: weft area-weighted %.2e (> 1e-5), weft area^2-weighted %.2e (< 1e-6)",
                  m.name.c_str(), area_spread(m), r1, r2));
    }
    return check.finish("lscm_weighting");
}

// ------------------------------------------------------------------------------------------
struct Row {
    std::string mesh, method;
    std::size_t faces = 0;
    int status = 0;  // CGAL error code, 0 = OK
    bool measured = false;
    weft_error_summary error{};
    double arap = 0;  // isometric energy, area-averaged
    double seconds = 0;
    bool rescaled = false;
};

void print_table(const std::vector<Row> &rows, const std::string &title, const fs::path &file) {
    std::string t = "### " + title + "\n\n";
    t += "error_avg = sum A D^2 / sum A (weft_solver_error); `*` = uv rescaled to the 3D area first; "
         "ARAP energy = sum A ||B - R||^2 / sum A; seconds = wall time of the method alone (the ARAP rows: best of up to 5 runs); "
         "a CGAL code is a failed parameterize() whose uv is still shown\n\n";
    t += "| mesh | faces | method | error_avg | flipped | max shear (deg) | ARAP energy | seconds |\n";
    t += "|---|---|---|---|---|---|---|---|\n";
    for (const Row &r : rows) {
        const std::string method = r.method + (r.rescaled ? " *" : "") + (r.status != 0 ? fmt(" (CGAL code %d)", r.status) : "");
        if (!r.measured) {
            t += fmt("| %s | %zu | %s | no uv | | | | %.4f |\n", r.mesh.c_str(), r.faces, method.c_str(), r.seconds);
            continue;
        }
        t += fmt("| %s | %zu | %s | %.3e | %u | %.1f | %.3e | %.4f |\n", r.mesh.c_str(), r.faces, method.c_str(),
                 r.error.error_avg, r.error.flipped, r.error.max_shear_deg, r.arap, r.seconds);
    }
    std::printf("\n%s\n", t.c_str());
    std::ofstream(file) << t;
}

/** The smallest of `first` and further timings by f(), run while the total stays under 0.5 s
 *  (at most 5 runs in all). */
template <typename F>
double best_time(double first, F f) {
    double best = first, total = first;
    for (int i = 1; i < 5 && total < 0.5; ++i) {
        const double t = f();
        best = std::min(best, t), total += t;
    }
    return best;
}

/** All methods on the meshes; the Chebyshev and ARAP assertions. */
int compare(const std::vector<MeshData> &meshes, const std::string &suite) {
    Checks check;
    std::vector<Row> rows;
    double weft_arap_total = 0, cgal_arap_total = 0, worst_query_diff = 0;
    int flip_mismatch = 0;
    for (const MeshData &m : meshes) {
        const weft::Mesh wm = to_weft(m);
        std::vector<Row> mine;
        auto add = [&](const std::string &method, const std::vector<double> &uv, double seconds, int status, bool rescaled) {
            Row r;
            r.mesh = m.name, r.method = method, r.faces = m.nf(), r.status = status, r.seconds = seconds, r.rescaled = rescaled;
            // A failed CGAL run still leaves its uv (e.g. ARAP before a refused post-processing):
            // measure it when it is finite and not collapsed.
            r.measured = std::all_of(uv.begin(), uv.end(), [](double x) { return std::isfinite(x); }) &&
                         std::abs(uv_signed_area(m, uv)) > 0;
            if (r.measured) {
                r.error = measure(wm, uv), r.arap = arap_energy(m, uv);
                unsigned flipped = 0;
                const double mine_avg = chebyshev_error_avg(m, uv, &flipped);
                worst_query_diff = std::max(worst_query_diff, std::abs(mine_avg - r.error.error_avg) / std::max(r.error.error_avg, 1e-12));
                flip_mismatch += flipped != r.error.flipped;
            }
            mine.push_back(r);
        };
        const WeftRun cheb = run_weft(wm, options(WEFT_METHOD_CHEBYSHEV));
        add("weft Chebyshev", cheb.uv, cheb.seconds, 0, false);
        const WeftRun arap = run_weft(wm, options(WEFT_METHOD_ARAP));
        add("weft ARAP", arap.uv, arap.seconds, 0, false);
        const WeftRun lscm = run_weft(wm, options(WEFT_METHOD_LSCM));
        add("weft LSCM", lscm.uv, lscm.seconds, 0, false);
        std::uint32_t a, b;
        far_boundary_pair(m, a, b);
        for (CgalMethod cm : kAllCgalMethods) {
            CgalResult cg = cgal_parameterize(cm, m, a, b);
            const bool rescale = cm != CgalMethod::ARAP;
            if (rescale && std::abs(uv_signed_area(m, cg.uv)) > 0) rescale_to_area(m, cg.uv);
            add(cgal_method_name(cm), cg.uv, cg.seconds, cg.status, rescale);
        }

        const Row &c = mine[0];
        if (m.developable) {
            check(c.error.error_avg < 1e-8 && c.error.flipped == 0,
                  fmt("%s (developable): weft Chebyshev error_avg %.2e < 1e-8, %u flipped", m.name.c_str(), c.error.error_avg, c.error.flipped));
        } else {
            const Row *best_other = nullptr;
            for (std::size_t i = 1; i < mine.size(); ++i)
                if (mine[i].measured && (!best_other || mine[i].error.error_avg < best_other->error.error_avg)) best_other = &mine[i];
            const bool lowest = best_other && c.error.error_avg < best_other->error.error_avg;
            const std::string what =
                fmt("%s (curved): weft Chebyshev error_avg %.3e is the lowest; next %.3e (%s)", m.name.c_str(), c.error.error_avg,
                    best_other ? best_other->error.error_avg : 0.0, best_other ? best_other->method.c_str() : "none");
            check(lowest, what);
        }
        for (const Row &r : mine)
            if (r.status != 0)
                std::printf("note %s: %s returned CGAL code %d%s\n", m.name.c_str(), r.method.c_str(), r.status,
                            r.measured ? "; its uv is measured anyway" : "; no usable uv");
        // The ARAP timings compared: the best of up to 5 runs (while they total under 0.5 s each).
        mine[1].seconds = best_time(mine[1].seconds, [&] { return run_weft(wm, options(WEFT_METHOD_ARAP)).seconds; });
        mine[4].seconds = best_time(mine[4].seconds, [&] { return cgal_parameterize(CgalMethod::ARAP, m, a, b).seconds; });
        const Row &wa = mine[1], &ca = mine[4];
        if (ca.measured) {
            check(wa.arap <= 1.01 * ca.arap,
                  fmt("%s: weft ARAP energy %.4e <= 1.01 x CGAL ARAP's %.4e (ratio %.4f)", m.name.c_str(), wa.arap, ca.arap, wa.arap / ca.arap));
            check(wa.seconds < ca.seconds,
                  fmt("%s: weft ARAP %.4f s < CGAL ARAP %.4f s (%.1fx faster)", m.name.c_str(), wa.seconds, ca.seconds, ca.seconds / wa.seconds));
            weft_arap_total += wa.seconds, cgal_arap_total += ca.seconds;
        } else {
            std::printf("note %s: CGAL ARAP left no usable uv: no ARAP comparison\n", m.name.c_str());
        }
        rows.insert(rows.end(), mine.begin(), mine.end());
    }
    check(worst_query_diff < 1e-9 && flip_mismatch == 0,
          fmt("weft_solver_error agrees with an independent computation of sum A D^2 / sum A on all %zu results (max relative difference %.1e < 1e-9; flipped counts equal)",
              rows.size(), worst_query_diff));
    print_table(rows, "weft vs CGAL 5.5: " + suite, fs::path("table_" + suite + ".md"));
    std::printf("ARAP total time: weft %.3f s, CGAL %.3f s\n", weft_arap_total, cgal_arap_total);
    return check.finish(("compare_" + suite).c_str());
}

int test_compare_shared(const fs::path &dir) {
    if (!fs::is_directory(dir)) {
        std::printf("skipped: %s not found (the shared benchmark meshes are not part of the repository)\n", dir.string().c_str());
        return kSkip;
    }
    std::vector<fs::path> files;
    for (const auto &e : fs::directory_iterator(dir))
        if (e.path().extension() == ".obj") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::vector<MeshData> meshes;
    for (const fs::path &f : files) {
        MeshData m = from_openmesh(load_openmesh(f.string()), f.stem().string());
        try {
            to_weft(m).validate();
        } catch (const weft::Error &e) {
            std::printf("note: %s skipped, not a valid disk as OpenMesh read it: %s\n", f.filename().string().c_str(), e.what());
            continue;
        }
        meshes.push_back(std::move(m));
    }
    if (meshes.empty()) {
        std::printf("skipped: no usable .obj in %s\n", dir.string().c_str());
        return kSkip;
    }
    return compare(meshes, "shared");
}

int usage() {
    std::fprintf(stderr,
                 "usage: weft_cpp_tests generate DIR | openmesh_io DIR | check_textured FILE MAX_ERROR | lscm_uniform | "
                 "lscm_weighting | compare_generated | compare_shared DIR\n");
    return 2;
}

} // namespace

int main(int argc, char **argv) {
    if (argc < 2) return usage();
    omlog().disable();  // OpenMesh logs every file it writes
    const std::string cmd = argv[1];
    try {
        if (cmd == "generate" && argc == 3) return test_generate(argv[2]);
        if (cmd == "openmesh_io" && argc == 3) return test_openmesh_io(argv[2]);
        if (cmd == "check_textured" && argc == 4) return test_check_textured(argv[2], std::atof(argv[3]));
        if (cmd == "lscm_uniform") return test_lscm_uniform();
        if (cmd == "lscm_weighting") return test_lscm_weighting();
        if (cmd == "compare_generated") return compare(generated_meshes(), "generated");
        if (cmd == "compare_shared" && argc == 3) return test_compare_shared(argv[2]);
    } catch (const std::exception &e) {
        std::printf("FAIL %s: exception: %s\n", cmd.c_str(), e.what());
        return 1;
    }
    return usage();
}
