// Every capability of the C API used through weft.hpp alone (no weft_* call here): meshes,
// constraints with a grain, the solver and its callback, threads, the deformer with
// handles and colliders, cuts, isolines, nets, the garment, the pattern export and the
// error paths. Built twice
// (tests/c/CMakeLists.txt): with exceptions, and with -fno-exceptions, where every
// fallible call returns a weft::result that OK() unwraps and failure_of() reads.
// Argument: a writable directory for the OBJ file of the cut test (default ".").
#include "weft.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>
#if __cplusplus >= 202002L && defined(__has_include)
#if __has_include(<span>)
#include <span>
#endif
#endif

static int failures = 0;
#define EXPECT(cond)                                                                       \
    do {                                                                                   \
        if (!(cond)) {                                                                     \
            ++failures;                                                                    \
            std::fprintf(stderr, "%s:%d: EXPECT(%s) failed\n", __FILE__, __LINE__, #cond); \
        }                                                                                  \
    } while (0)

// OK(call): the value of a call that must succeed, in either error mode.
#if WEFT_HPP_EXCEPTIONS
#define OK(...) (__VA_ARGS__)
#else
template <class T>
static T unwrap(weft::result<T> &&r, const char *what, int line) {
    if (!r) {
        std::fprintf(stderr, "%s:%d: %s failed: %s %s\n", __FILE__, line, what, weft::status_name(r.status()),
                     r.message().c_str());
        std::abort();
    }
    return std::move(r).value();
}
static void unwrap(weft::result<void> &&r, const char *what, int line) {
    if (!r) {
        std::fprintf(stderr, "%s:%d: %s failed: %s %s\n", __FILE__, line, what, weft::status_name(r.status()),
                     r.message().c_str());
        std::abort();
    }
}
#define OK(...) unwrap((__VA_ARGS__), #__VA_ARGS__, __LINE__)
#endif

// The status and message a call fails with (WEFT_OK and "" when it succeeds).
struct Failure {
    weft_status status;
    std::string message;
    bool has(const char *text) const { return message.find(text) != std::string::npos; }
};
#if WEFT_HPP_EXCEPTIONS
template <class F>
static Failure failure_of(F f) {
    try {
        (void)f();
    } catch (const weft::Error &e) {
        return Failure{e.status(), e.message()};
    }
    return Failure{WEFT_OK, ""};
}
#else
template <class F>
static Failure failure_of(F f) {
    auto r = f();
    return Failure{r.status(), r.message()};
}
#endif
// The failure of one call (a reference result, as of a chained setter, is not copied).
#define FAILURE(...) failure_of([&]() -> decltype(auto) { return __VA_ARGS__; })

static const double pi = 3.14159265358979323846;

struct Arrays {
    std::vector<double> p;
    std::vector<std::uint32_t> t;
};

// kind 0: the unit square at z = 0; kind 1: 2 radians of the unit cylinder, height 1.5.
static Arrays grid(unsigned nx, unsigned ny, int kind) {
    Arrays a;
    for (unsigned j = 0; j <= ny; ++j)
        for (unsigned i = 0; i <= nx; ++i) {
            double x = double(i) / nx, y = double(j) / ny;
            if (kind == 0) {
                a.p.insert(a.p.end(), {x, y, 0.0});
            } else {
                a.p.insert(a.p.end(), {std::cos(2.0 * x), std::sin(2.0 * x), 1.5 * y});
            }
        }
    for (unsigned j = 0; j < ny; ++j)
        for (unsigned i = 0; i < nx; ++i) {
            std::uint32_t v = j * (nx + 1) + i, b = v + 1, c = v + nx + 1, d = c + 1;
            a.t.insert(a.t.end(), {v, b, d, v, d, c});
        }
    return a;
}

// A closed tube (two boundary loops: not a disk): n vertices per ring, radius 1, height 1.5.
static Arrays tube(unsigned n, unsigned ny) {
    Arrays a;
    for (unsigned j = 0; j <= ny; ++j)
        for (unsigned i = 0; i < n; ++i) {
            double theta = 2.0 * pi * i / n;
            a.p.insert(a.p.end(), {std::cos(theta), std::sin(theta), 1.5 * j / ny});
        }
    for (unsigned j = 0; j < ny; ++j)
        for (unsigned i = 0; i < n; ++i) {
            std::uint32_t v = j * n + i, b = j * n + (i + 1) % n, c = v + n, d = b + n;
            a.t.insert(a.t.end(), {v, b, d, v, d, c});
        }
    return a;
}

// Half a tube over the angles [theta0, theta0 + pi], height 1.5; `bulge` widens its middle.
static Arrays half_tube(double theta0, bool bulge, unsigned nx, unsigned ny) {
    Arrays a;
    for (unsigned j = 0; j <= ny; ++j)
        for (unsigned i = 0; i <= nx; ++i) {
            double s = double(i) / nx, y = double(j) / ny, theta = theta0 + pi * s;
            double r = 1.0 + (bulge ? 0.2 * std::sin(pi * s) * std::sin(pi * s) * std::sin(pi * y) : 0.0);
            a.p.insert(a.p.end(), {r * std::cos(theta), r * std::sin(theta), 1.5 * y});
        }
    for (unsigned j = 0; j < ny; ++j)
        for (unsigned i = 0; i < nx; ++i) {
            std::uint32_t v = j * (nx + 1) + i, b = v + 1, c = v + nx + 1, d = c + 1;
            a.t.insert(a.t.end(), {v, b, d, v, d, c});
        }
    return a;
}

static double dist(const double *a, const double *b, int dim) {
    double s = 0.0;
    for (int k = 0; k < dim; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
    return std::sqrt(s);
}

// The length of a polyline of `dim`-vectors (closing it when `closed`).
static double polyline_length(const std::vector<double> &p, int dim, bool closed) {
    const std::size_t n = p.size() / dim;
    double len = 0.0;
    for (std::size_t k = 0; k + 1 < n; ++k) len += dist(&p[dim * k], &p[dim * (k + 1)], dim);
    if (closed && n > 1) len += dist(&p[dim * (n - 1)], &p[0], dim);
    return len;
}

static double max_abs_diff(const std::vector<double> &a, const std::vector<double> &b) {
    if (a.size() != b.size()) return INFINITY;
    double m = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) m = std::fmax(m, std::fabs(a[k] - b[k]));
    return m;
}

static std::uint32_t second_of_two(weft::span<const std::uint32_t> s) { return s.size() == 2 ? s[1] : 0; }

// Spans: every kind of contiguous argument reaches the C call with its pointer and count.
static void test_spans() {
    const Arrays g = grid(2, 1, 0);  // 6 vertices, 4 triangles
    const std::array<std::uint32_t, 12> tri_array = {{0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4}};
    double pos_c[18];
    for (int k = 0; k < 18; ++k) pos_c[k] = g.p[k];
    weft::Mesh a = OK(weft::Mesh::create(g.p, g.t));                         // std::vector
    weft::Mesh b = OK(weft::Mesh::create(pos_c, tri_array));                 // C array, std::array
    weft::Mesh c = OK(weft::Mesh::create({g.p.data(), 18}, {g.t.data(), 12}));  // pointer + count
    EXPECT(a.vertex_count() == 6 && b.vertex_count() == 6 && c.vertex_count() == 6);
    EXPECT(OK(b.triangles()) == g.t && OK(c.positions()) == g.p);
#if __cplusplus >= 202002L && defined(__cpp_lib_span)
    std::span<const double> sp(g.p);
    weft::Mesh d = OK(weft::Mesh::create(sp, std::span<const std::uint32_t, 12>(tri_array)));
    EXPECT(OK(d.positions()) == g.p);
    std::printf("spans: std::span accepted (C++20)\n");
#endif
    // Output spans write into the caller's buffer.
    std::vector<double> buffer(18, -1.0);
    OK(a.positions(weft::span<double>(buffer)));
    EXPECT(buffer == g.p);
    std::array<std::uint32_t, 12> tri_out{};
    OK(a.triangles(tri_out));
    EXPECT(std::vector<std::uint32_t>(tri_out.begin(), tri_out.end()) == g.t);
    double small[6];
    Failure f = FAILURE(a.positions(small));
    EXPECT(f.status == WEFT_ERR_BUFFER_TOO_SMALL && f.has("needed"));
    // A braced list of two values is a 2-element span, never {null pointer, 2}.
    // (As an argument only: a braced list's array ends with the full expression.)
    EXPECT(second_of_two({0, 1000}) == 1000);
    static_assert(!std::is_constructible<weft::span<double>, std::vector<double> &&>::value,
                  "a writable span of a temporary is refused");
    static_assert(!std::is_constructible<weft::span<const std::uint32_t>, std::vector<int> &>::value,
                  "element types must match");
    static_assert(std::is_constructible<weft::span<const double>, std::vector<double> &&>::value,
                  "a read-only span of a temporary argument is fine");
}

// Mesh constructors, queries and their failures.
static void test_mesh() {
    Failure f = FAILURE(weft::Mesh::create({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 7}));
    EXPECT(f.status == WEFT_ERR_INVALID_MESH && f.has("face 0"));
    EXPECT(weft::last_error_message() == f.message);
    f = FAILURE(weft::Mesh::create({0, 0, 0, 1}, {0, 1, 2}));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("rows of 3"));
    f = FAILURE(weft::Mesh::create(weft::span<const double>(), weft::span<const std::uint32_t>()));
    EXPECT(f.status == WEFT_ERR_INVALID_MESH);  // the library's diagnosis of an empty mesh, not a NULL argument
    f = FAILURE(weft::Mesh::from_file("/nonexistent/weft.obj"));
    EXPECT(f.status == WEFT_ERR_IO);
    f = FAILURE(weft::Mesh::from_obj("/nonexistent/weft.obj"));
    EXPECT(f.status == WEFT_ERR_IO);
    const Arrays t = tube(12, 3);
    weft::Mesh closed = OK(weft::Mesh::create(t.p, t.t));
    f = FAILURE(closed.validate());
    EXPECT(f.status == WEFT_ERR_NOT_DISK);
    f = FAILURE(weft::Solver::create(closed));
    EXPECT(f.status == WEFT_ERR_NOT_DISK);
    weft::Mesh moved = std::move(closed);
    EXPECT(moved.vertex_count() == 12 * 4 && closed.vertex_count() == 0);
    f = FAILURE(closed.validate());
    EXPECT(f.status == WEFT_ERR_NULL_ARGUMENT);
#if WEFT_HPP_EXCEPTIONS
    try {
        weft::Mesh bad({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 7});
        EXPECT(false);
    } catch (const weft::Error &e) {
        EXPECT(std::strstr(e.what(), "WEFT_ERR_INVALID_MESH") != nullptr && e.status() == WEFT_ERR_INVALID_MESH);
    }
#else
    weft::result<weft::Mesh> bad = weft::Mesh::create({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 7});
    EXPECT(!bad && !bad.has_value() && bad.status() == WEFT_ERR_INVALID_MESH);
    weft::result<weft::Mesh> good = weft::Mesh::create({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
    EXPECT(good && good.status() == WEFT_OK && good.message().empty() && good->vertex_count() == 3);
    weft::result<void> not_disk = moved.validate();
    EXPECT(!not_disk && not_disk.status() == WEFT_ERR_NOT_DISK && !not_disk.message().empty());
    static_assert(std::is_same<decltype(moved.validate()), weft::result<void>>::value, "result API");
    static_assert(std::is_same<decltype(moved.positions()), weft::result<std::vector<double>>>::value, "result API");
    EXPECT(weft::result<int>(WEFT_ERR_IO, "x").value_or(7) == 7 && weft::result<int>(3).value_or(7) == 3);
#endif
}

// A host's interleaved float vertex buffer (normal, position, uv per vertex) and a 16-bit
// index buffer with a material id per face go in through weft::MeshDesc without conversion:
// the library converts float to double and 16 to 32 bits exactly, so the mesh, and every
// flattening of it, is bit for bit that of the packed double / uint32 arrays of the same
// values. Also the _count getters' C++ names, and weft::OutOfMemory.
struct HostVertex {
    float normal[3];
    float position[3];
    float uv[2];
};
struct HostFace {
    std::uint16_t corner[3];
    std::uint16_t material;
};
static void test_mesh_desc() {
    // Doubly curved (not developable), so that the flattening takes many iterations.
    const Arrays g = half_tube(0.0, true, 12, 6);
    const std::size_t nv = g.p.size() / 3, nt = g.t.size() / 3;
    std::vector<HostVertex> vertices(nv);
    std::vector<double> as_double(3 * nv);  // the float values, exactly, as doubles
    for (std::size_t v = 0; v < nv; ++v) {
        for (int k = 0; k < 3; ++k) {
            vertices[v].normal[k] = 9.0f;
            vertices[v].position[k] = static_cast<float>(g.p[3 * v + k]);
            as_double[3 * v + k] = vertices[v].position[k];
        }
        vertices[v].uv[0] = vertices[v].uv[1] = -1.0f;
    }
    std::vector<HostFace> faces(nt);
    for (std::size_t t = 0; t < nt; ++t) {
        for (int k = 0; k < 3; ++k) faces[t].corner[k] = static_cast<std::uint16_t>(g.t[3 * t + k]);
        faces[t].material = 7;
    }
    // The buffers as a host hands them over: from vertex 0's position to the end.
    const weft::span<const float> position_field(vertices[0].position, nv * sizeof(HostVertex) / sizeof(float) - 3);
    const weft::span<const std::uint16_t> corners(faces[0].corner, nt * sizeof(HostFace) / sizeof(std::uint16_t));
    weft::MeshDesc desc;
    desc.positions(position_field, sizeof(HostVertex)).indices(corners, sizeof(HostFace));
    EXPECT(desc.vertex_count() == nv && desc.triangle_count() == nt && desc.problem().empty());
    weft::Mesh host = OK(weft::Mesh::create(desc));
    weft::Mesh packed = OK(weft::Mesh::create(as_double, g.t));
    EXPECT(host.vertex_count() == nv && host.triangle_count() == nt);
    EXPECT(OK(host.positions()) == as_double && OK(host.triangles()) == g.t);
    // Packed double / uint32 through a desc, explicit counts: the same mesh.
    weft::Mesh same = OK(weft::Mesh::create(weft::MeshDesc(as_double, g.t)));
    EXPECT(OK(same.positions()) == as_double && OK(same.triangles()) == g.t);
    weft::Mesh counted =
        OK(weft::Mesh::create(weft::MeshDesc().positions(as_double, 0, nv).indices(g.t, 3 * sizeof(std::uint32_t), nt)));
    EXPECT(counted.vertex_count() == nv && counted.triangle_count() == nt);
#if WEFT_HPP_EXCEPTIONS
    weft::Mesh constructed(desc);
    EXPECT(constructed.vertex_count() == nv);
#endif

    // Same bits in, same bits out: the flattenings are identical, not merely close.
    weft::Solver a = OK(weft::Solver::create(host)), b = OK(weft::Solver::create(packed));
    const weft_report ra = OK(a.flatten()), rb = OK(b.flatten());
    EXPECT(ra.iterations == rb.iterations && ra.iterations >= 10 && ra.error_avg == rb.error_avg);
    const std::vector<double> uva = OK(a.uv()), uvb = OK(b.uv());
    EXPECT(uva.size() == 2 * nv && std::memcmp(uva.data(), uvb.data(), uva.size() * sizeof(double)) == 0);
    EXPECT(ra.error_avg > 1e-6 && OK(a.error()).flipped == 0);  // a bulge cannot flatten exactly

    // The _count getters size the vectors; the 0.1.0 names are the same numbers.
    const std::vector<double> history = OK(a.objective_history());
    EXPECT(history.size() == a.objective_history_count() && a.objective_history_count() == a.objective_history_length());
    EXPECT(history.size() == a.iterations() + 1u);
    weft::Isolines lines = OK(weft::Isolines::from_solver(a, WEFT_AXIS_U, 0.25));
    EXPECT(lines.count() > 0);
    for (std::size_t k = 0; k < lines.count(); ++k) {
        EXPECT(lines.point_count(k) >= 2 && lines.point_count(k) == lines.length(k));
        EXPECT(OK(lines.points_uv(k)).size() == 2 * lines.point_count(k));
    }
    EXPECT(lines.point_count(lines.count()) == 0);

    // Refusals: a span that does not cover the count (before the C call), a stride that is
    // no multiple of the float's alignment and one below a row (the library names the field).
    Failure f = FAILURE(weft::Mesh::create(weft::MeshDesc().positions(position_field, sizeof(HostVertex), nv + 1)
                                               .indices(corners, sizeof(HostFace))));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("positions") && f.has(std::to_string(nv + 1).c_str()));
    f = FAILURE(weft::Mesh::create(weft::MeshDesc().positions(as_double).indices(corners, sizeof(HostFace), nt + 1)));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("indices"));
    f = FAILURE(weft::Mesh::create(weft::MeshDesc().positions(position_field, 14).indices(corners, sizeof(HostFace))));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("desc.position_stride 14"));
    f = FAILURE(weft::Mesh::create(weft::MeshDesc().positions(as_double).indices(corners, 4)));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("desc.index_stride 4"));
    faces[3].corner[1] = static_cast<std::uint16_t>(nv);  // one past the last vertex
    f = FAILURE(weft::Mesh::create(desc));
    EXPECT(f.status == WEFT_ERR_INVALID_MESH && f.has("face 3"));
    f = FAILURE(weft::Mesh::create(weft::MeshDesc()));
    EXPECT(f.status == WEFT_ERR_INVALID_MESH);  // empty

    // Out of memory has its status name, and its own exception type under weft::Error.
    EXPECT(std::string(weft::status_name(WEFT_ERR_OUT_OF_MEMORY)) == "WEFT_ERR_OUT_OF_MEMORY");
    weft::result<void> oom(WEFT_ERR_OUT_OF_MEMORY, "the copy of the mesh positions (24 bytes)");
    EXPECT(!oom && oom.status() == WEFT_ERR_OUT_OF_MEMORY);
#if WEFT_HPP_EXCEPTIONS
    bool typed = false, base = false;
    try {
        oom.value();
    } catch (const weft::OutOfMemory &e) {
        typed = e.status() == WEFT_ERR_OUT_OF_MEMORY && e.message() == "the copy of the mesh positions (24 bytes)" &&
                std::strstr(e.what(), "WEFT_ERR_OUT_OF_MEMORY: the copy") != nullptr;
    }
    try {
        (void)weft::result<int>(WEFT_ERR_OUT_OF_MEMORY, "x").value();
    } catch (const weft::Error &e) {
        base = e.status() == WEFT_ERR_OUT_OF_MEMORY && dynamic_cast<const weft::OutOfMemory *>(&e) != nullptr;
    }
    EXPECT(typed && base);
    bool other = false;
    try {
        (void)weft::result<int>(WEFT_ERR_IO, "x").value();
    } catch (const weft::Error &e) {
        other = dynamic_cast<const weft::OutOfMemory *>(&e) == nullptr;
    }
    EXPECT(other);
#endif
    std::printf("mesh desc: %zu interleaved float vertices (stride %zu), %zu uint16 faces (stride %zu): uv bit-identical "
                "to double/uint32 after %u iterations\n",
                nv, sizeof(HostVertex), nt, sizeof(HostFace), ra.iterations);
}

// Flattening with pins, yarn lines, a grain and a grain curve; every solver getter; the
// callback cancels and the solver resumes; one thread gives the bits of two.
static void test_solver() {
    const Arrays g = grid(16, 8, 1);
    const std::size_t nv = 17 * 9, nt = 256;
    weft::Mesh mesh = OK(weft::Mesh::create(g.p, g.t));
    weft_solver_options o = weft::solver_options_default();
    o.tolerance = 1e-9;

    // The grain along the cylinder's axis (z) through vertex 4 + 3 * 17: the warp runs
    // along z at that vertex (within 0.5 degrees) and the developable patch unrolls exactly.
    weft::Constraints grain = OK(weft::Constraints::create());
    OK(grain.set_grain(0.0, 0.0, 1.0, 4 + 3 * 17));
    weft::Solver s = OK(weft::Solver::create(mesh, grain, o));
    EXPECT(s.vertex_count() == nv && s.triangle_count() == nt);
    Failure f = FAILURE(s.uv());
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);  // no uv before a start
    OK(s.init_drape());
    weft_report r = OK(s.flatten());
    EXPECT(r.converged && r.error_avg <= 1e-12);
    weft_grain_report gr = OK(s.grain());
    EXPECT(gr.vertex == 4 + 3 * 17 && gr.angle_deg <= 0.5 && std::fabs(gr.direction[2] - 1.0) < 1e-9);
    weft_error_summary err = OK(s.error());
    // (Shear is free for a Chebyshev net: only the yarn lengths are pinned down.)
    EXPECT(err.flipped == 0 && err.error_avg <= 1e-12 && err.max_shear_deg < 1.0);
    EXPECT(OK(s.overlaps()) == 0);
    std::vector<double> uv = OK(s.uv());
    EXPECT(uv.size() == 2 * nv);
    std::vector<double> into(2 * nv);
    OK(s.uv(into));
    EXPECT(into == uv);
    std::vector<double> fe = OK(s.face_errors()), sh = OK(s.shear_angles());
    std::vector<weft_face_metrics> fm = OK(s.face_metrics());
    EXPECT(fe.size() == nt && sh.size() == nt && fm.size() == nt);
    double worst = 0.0;
    for (std::size_t k = 0; k < nt; ++k) {
        worst = std::fmax(worst, std::fabs(fm[k].stretch_u - 1.0) + std::fabs(fm[k].stretch_v - 1.0));
        EXPECT(fm[k].error == fe[k] && fm[k].shear_deg == sh[k] && !fm[k].flipped);
    }
    EXPECT(worst < 1e-5);  // an isometry: unit stretch along both yarns
    std::vector<double> fe_into(nt), sh_into(nt);
    std::vector<weft_face_metrics> fm_into(nt);
    OK(s.face_errors(fe_into));
    OK(s.shear_angles(sh_into));
    OK(s.face_metrics(fm_into));
    EXPECT(fe_into == fe && sh_into == sh && fm_into[7].stretch_u == fm[7].stretch_u);
    std::vector<double> history = OK(s.objective_history());
    EXPECT(history.size() == s.objective_history_length() && history.size() == s.iterations() + 1u);
    bool monotone = true;
    // Non-increasing up to the rounding of the start's objective (near 0 it jitters by 1e-17).
    for (std::size_t k = 1; k < history.size(); ++k)
        monotone = monotone && history[k] <= history[k - 1] + 1e-12 * history[0];
    EXPECT(monotone);
    std::vector<double> history_into(history.size());
    OK(s.objective_history(history_into));
    EXPECT(history_into == history);

    // Warm start from the result: the error stays; a uv of odd length is refused.
    OK(s.set_uv(uv));
    EXPECT(OK(s.error()).error_avg <= 1e-12 && s.iterations() == 0);
    f = FAILURE(s.set_uv({1.0, 2.0, 3.0}));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("2 values per vertex"));
    f = FAILURE(s.set_uv({1.0, 2.0}));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);  // one vertex, the mesh has 153
    OK(s.init_lscm());
    OK(s.set_injective(false));
    OK(s.set_stop_rule(WEFT_STOP_RULE_MOTION));
    EXPECT(OK(s.flatten()).error_avg <= 1e-9);

    // Pins and yarn lines, chained: vertex 0 at (1, 2), vertices 0..2 share v.
    weft::Constraints c = OK(weft::Constraints::create());
#if WEFT_HPP_EXCEPTIONS
    c.pin_uv(0, 1.0, 2.0).same_v({0, 1, 2});
#else
    OK(c.pin_uv(0, 1.0, 2.0));
    OK(c.same_v({0, 1, 2}));
#endif
    const std::uint32_t column[] = {5, 5 + 17, 5 + 34};
    OK(c.same_u(column));
    weft::Solver pinned = OK(weft::Solver::create(mesh, c));
    OK(pinned.flatten());
    std::vector<double> puv = OK(pinned.uv());
    EXPECT(puv[0] == 1.0 && puv[1] == 2.0 && std::fabs(puv[5] - 2.0) < 1e-12);
    EXPECT(std::fabs(puv[2 * 22] - puv[2 * 5]) < 1e-12 && std::fabs(puv[2 * 39] - puv[2 * 5]) < 1e-12);
    f = FAILURE(c.same_u(weft::span<const std::uint32_t>()));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);  // at least one vertex, said by the library

    // A grain curve: the middle row is one warp yarn (its vertices share v).
    std::vector<std::uint32_t> row;
    for (std::uint32_t i = 0; i <= 16; ++i) row.push_back(4 * 17 + i);
    weft::Constraints curve;
    OK(curve.set_grain_curve(row));
    weft::Solver cs = OK(weft::Solver::create(mesh, &curve, o));
    OK(cs.flatten());
    std::vector<double> cuv = OK(cs.uv());
    double spread = 0.0;
    for (std::uint32_t v : row) spread = std::fmax(spread, std::fabs(cuv[2 * v + 1] - cuv[2 * row[0] + 1]));
    EXPECT(spread < 1e-9);
    OK(curve.clear_grain());
    weft::Solver plain = OK(weft::Solver::create(mesh, &curve, o));
    f = FAILURE(plain.init_drape());
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);
    f = FAILURE(plain.grain());
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);
    f = FAILURE(grain.set_grain(0.0, 0.0, 0.0));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);
    weft::Constraints far;
    OK(far.pin_uv(100000, 0.0, 0.0));
    f = FAILURE(weft::Solver::create(mesh, far));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("100000"));

    // Cancel with the callback, then resume: every iteration runs under the motion rule at
    // tolerance 0 (the quality rule would stop this exact cylinder at once).
    weft_solver_options o2 = weft::solver_options_default();
    o2.tolerance = 0.0;
    o2.max_iterations = 6;
    weft::Solver s2 = OK(weft::Solver::create(mesh, nullptr, o2));
    OK(s2.set_stop_rule(WEFT_STOP_RULE_MOTION));
    unsigned calls = 0;
    weft_status busy = WEFT_OK;
    s2.set_progress([&](std::uint32_t it, double objective) {
        ++calls;
        // The solver is mid-iteration: handing it back to weft is refused.
        busy = FAILURE(s2.uv()).status;
        return it < 2 && std::isfinite(objective);
    });
    f = FAILURE(s2.flatten());
    EXPECT(f.status == WEFT_ERR_CANCELLED);
    EXPECT(calls == 2 && s2.iterations() == 2 && busy == WEFT_ERR_BUSY);
    s2.set_progress(nullptr);
    EXPECT(OK(s2.step(3)).iterations == 3 && s2.iterations() == 5);
    EXPECT(OK(s2.flatten()).iterations == 6 && s2.iterations() == 11);
#if WEFT_HPP_EXCEPTIONS
    s2.set_progress([](std::uint32_t it, double) -> bool {
        if (it == 14) throw std::logic_error("from the callback");
        return true;
    });
    try {
        (void)s2.flatten();
        EXPECT(false);
    } catch (const std::logic_error &e) {
        EXPECT(std::string(e.what()) == "from the callback");
    }
    EXPECT(s2.iterations() == 14);
    s2.set_progress(nullptr);
#endif

    // Threads: one (the caller's) gives the bits of two; above 4096 is refused, unchanged.
    OK(weft::set_threads(1));
    EXPECT(weft::threads() == 1);
    weft::Solver one = OK(weft::Solver::create(mesh, grain, o));
    OK(one.flatten());
    OK(weft::set_threads(2));
    EXPECT(weft::threads() == 2);
    weft::Solver two = OK(weft::Solver::create(mesh, grain, o));
    OK(two.flatten());
    EXPECT(OK(one.uv()) == OK(two.uv()));
    f = FAILURE(weft::set_threads(5000));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && weft::threads() == 2);
    OK(weft::set_threads(0));
    EXPECT(weft::threads() >= 1);
    std::printf("solver: error_avg %.2e, grain angle %.2e deg, %zu objective values\n", r.error_avg, gr.angle_deg,
                history.size());
}

// Isolines and the Chebyshev net of the exactly unrolled cylinder patch: with the warp along
// the axis (z), u-isolines are the horizontal sections, whose polygon is the 16 chords of
// the facets, 16 * 2 sin(1/16) long in 3D and in uv; v-isolines are vertical, 1.5 long.
static void test_isolines_and_net() {
    const Arrays g = grid(16, 8, 1);
    weft::Mesh mesh = OK(weft::Mesh::create(g.p, g.t));
    weft_solver_options o = weft::solver_options_default();
    o.tolerance = 1e-9;
    weft::Constraints grain;
    OK(grain.set_grain(0.0, 0.0, 1.0, 4 + 3 * 17));
    weft::Solver s = OK(weft::Solver::create(mesh, grain, o));
    OK(s.flatten());
    std::vector<double> uv = OK(s.uv());
    const double h = 0.25, chords = 16 * 2 * std::sin(1.0 / 16);

    weft::Isolines lines = OK(weft::Isolines::from_solver(s, WEFT_AXIS_BOTH, h, 0.1));
    std::size_t nu = 0, nv = 0;
    double worst_u = 0.0, worst_v = 0.0, worst_level = 0.0;
    for (std::size_t k = 0; k < lines.count(); ++k) {
        std::vector<double> p3 = OK(lines.points_3d(k)), p2 = OK(lines.points_uv(k));
        EXPECT(p3.size() == 3 * lines.length(k) && p2.size() == 2 * lines.length(k) && !lines.is_closed(k));
        const int c = lines.axis(k) == WEFT_AXIS_U ? 0 : 1;
        const double level = lines.level(k);
        // levels are k h + 0.1
        EXPECT(std::fabs(std::remainder(level - 0.1, h)) < 1e-9);
        for (std::size_t q = 0; q < p2.size() / 2; ++q) worst_level = std::fmax(worst_level, std::fabs(p2[2 * q + c] - level));
        double expected = c == 0 ? chords : 1.5;
        double e3 = std::fabs(polyline_length(p3, 3, false) - expected), e2 = std::fabs(polyline_length(p2, 2, false) - expected);
        if (c == 0) {
            ++nu;
            worst_u = std::fmax(worst_u, std::fmax(e3, e2));
        } else {
            ++nv;
            worst_v = std::fmax(worst_v, std::fmax(e3, e2));
        }
    }
    std::printf("isolines: %zu u-lines (|length - %.6f| <= %.2e), %zu v-lines (|length - 1.5| <= %.2e)\n", nu, chords,
                worst_u, nv, worst_v);
    // The u range is 1.5 = 6 h long, the v range 16 chords = 7.99 h: 6 u-levels fall in (5 or
    // 7 with a level within rounding of an end) and 7 or 8 v-levels.
    EXPECT(nu >= 5 && nu <= 7 && nv >= 7 && nv <= 8);
    EXPECT(worst_u < 1e-6 && worst_v < 1e-6 && worst_level < 1e-12);
    // The same lines from the uv, into caller buffers; out of range is named.
    weft::Isolines again = OK(weft::Isolines::from_uv(mesh, uv, WEFT_AXIS_U, h, 0.1));
    EXPECT(again.count() == nu);
    std::vector<double> buf(3 * again.length(0));
    OK(again.points_3d(0, buf));
    EXPECT(buf == OK(lines.points_3d(0)));
    std::vector<double> buf2(2 * again.length(0));
    OK(again.points_uv(0, buf2));
    EXPECT(buf2 == OK(lines.points_uv(0)));
    Failure f = FAILURE(again.points_uv(99));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("99"));
    EXPECT(again.length(99) == 0 && again.axis(99) == WEFT_AXIS_BOTH && std::isnan(again.level(99)));
    f = FAILURE(weft::Isolines::from_uv(mesh, uv, WEFT_AXIS_U, 0.0));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);
    f = FAILURE(weft::Isolines::from_solver(s, 9, h));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("axis 9"));

    // The net: nodes at (i h + 0.1, j h + 0.05) in uv, edges joining labels one apart, h
    // long in uv and, the uv being an isometry, at most h in 3D; the chord of a path of
    // length h that turns by at most (h / facet + 1) facet angles 1/8 is >= h cos(3/16).
    weft::Net net = OK(weft::Net::from_solver(s, h, 0.1, 0.05));
    std::vector<double> n3 = OK(net.nodes_3d()), n2 = OK(net.nodes_uv());
    std::vector<std::int64_t> ij = OK(net.node_labels());
    std::vector<std::uint32_t> edges = OK(net.edges());
    EXPECT(net.node_count() > 20 && net.edge_count() > 20);
    EXPECT(n3.size() == 3 * net.node_count() && n2.size() == 2 * net.node_count() && ij.size() == 2 * net.node_count());
    EXPECT(edges.size() == 2 * net.edge_count());
    double worst_node = 0.0, worst_uv = 0.0, shortest = INFINITY, longest = 0.0;
    bool labels_ok = true;
    for (std::size_t k = 0; k < net.node_count(); ++k) {
        worst_node = std::fmax(worst_node, std::fabs(n2[2 * k] - (double(ij[2 * k]) * h + 0.1)));
        worst_node = std::fmax(worst_node, std::fabs(n2[2 * k + 1] - (double(ij[2 * k + 1]) * h + 0.05)));
    }
    for (std::size_t e = 0; e < net.edge_count(); ++e) {
        const std::uint32_t a = edges[2 * e], b = edges[2 * e + 1];
        const long long di = std::llabs(static_cast<long long>(ij[2 * a] - ij[2 * b]));
        const long long dj = std::llabs(static_cast<long long>(ij[2 * a + 1] - ij[2 * b + 1]));
        labels_ok = labels_ok && di + dj == 1;
        worst_uv = std::fmax(worst_uv, std::fabs(dist(&n2[2 * a], &n2[2 * b], 2) - h));
        const double d3 = dist(&n3[3 * a], &n3[3 * b], 3);
        shortest = std::fmin(shortest, d3);
        longest = std::fmax(longest, d3);
    }
    std::printf("net: %zu nodes, %zu edges, 3D edge lengths %.6f .. %.6f (h %.2f)\n", net.node_count(), net.edge_count(),
                shortest, longest, h);
    EXPECT(labels_ok && worst_node < 1e-12 && worst_uv < 1e-12);
    EXPECT(longest <= h + 1e-6 && shortest >= h * std::cos(3.0 / 16) - 1e-9);
    weft::Net from_uv = OK(weft::Net::from_uv(mesh, uv, h, 0.1, 0.05));
    EXPECT(from_uv.node_count() == net.node_count() && from_uv.edge_count() == net.edge_count());
    std::vector<double> n3_into(n3.size()), n2_into(n2.size());
    std::vector<std::int64_t> ij_into(ij.size());
    std::vector<std::uint32_t> edges_into(edges.size());
    OK(from_uv.nodes_3d(n3_into));
    OK(from_uv.nodes_uv(n2_into));
    OK(from_uv.node_labels(ij_into));
    OK(from_uv.edges(edges_into));
    EXPECT(n3_into == n3 && n2_into == n2 && ij_into == ij && edges_into == edges);
    std::vector<std::uint32_t> short_edges(2);
    f = FAILURE(from_uv.edges(short_edges));
    EXPECT(f.status == WEFT_ERR_BUFFER_TOO_SMALL);
    f = FAILURE(weft::Net::from_uv(mesh, uv, -1.0));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);
}

// The deformer: a unit square with every boundary vertex a handle, moved to the pure shear
// p = u e1 + v e2, e1 = (1, 0, 0), e2 = (sin a, cos a, 0), which keeps both yarns at unit
// length: the interior follows with shear a and unit stretch on every face. Then the
// colliders: a falling sheet never enters a sphere, a plane or a closed box.
static void test_deformer() {
    const unsigned n = 8;
    const Arrays g = grid(n, n, 0);
    weft::Mesh mesh = OK(weft::Mesh::create(g.p, g.t));
    std::vector<double> uv;
    for (std::size_t k = 0; k < g.p.size(); k += 3) uv.insert(uv.end(), {g.p[k], g.p[k + 1]});
    weft_deformer_options o = weft::deformer_options_default();
    o.tolerance = 1e-12;
    o.max_iterations = 3000;
    weft::Deformer d = OK(weft::Deformer::create(mesh, uv, o));
    EXPECT(d.vertex_count() == (n + 1) * (n + 1) && d.triangle_count() == 2 * n * n);
    std::vector<std::uint32_t> boundary;
    std::vector<double> rest, sheared;
    const double a = 20.0 * pi / 180.0;
    for (unsigned j = 0; j <= n; ++j)
        for (unsigned i = 0; i <= n; ++i)
            if (i == 0 || j == 0 || i == n || j == n) {
                std::uint32_t v = j * (n + 1) + i;
                double u = uv[2 * v], w = uv[2 * v + 1];
                boundary.push_back(v);
                rest.insert(rest.end(), {u, w, 0.0});
                sheared.insert(sheared.end(), {u + w * std::sin(a), w * std::cos(a), 0.0});
            }
    OK(d.set_handles(boundary, rest));
    weft_deform_report r = OK(d.deform());
    EXPECT(max_abs_diff(OK(d.positions()), g.p) < 1e-12);  // at rest it stays
    OK(d.move_handles(boundary, sheared));
    r = OK(d.deform());
    std::vector<double> stretch = OK(d.face_stretch()), shear = OK(d.shear_angles());
    EXPECT(stretch.size() == 2 * d.triangle_count() && shear.size() == d.triangle_count());
    double worst_stretch = 0.0, worst_shear = 0.0;
    for (double s : stretch) worst_stretch = std::fmax(worst_stretch, std::fabs(s - 1.0));
    for (double s : shear) worst_shear = std::fmax(worst_shear, std::fabs(s - 20.0));
    std::vector<double> p = OK(d.positions()), expected;
    for (std::size_t v = 0; v < uv.size() / 2; ++v)
        expected.insert(expected.end(), {uv[2 * v] + uv[2 * v + 1] * std::sin(a), uv[2 * v + 1] * std::cos(a), 0.0});
    const double off = max_abs_diff(p, expected);
    std::printf("deformer: shear 20 deg in %u iterations (converged %d): |shear - 20| <= %.2e deg, |stretch - 1| <= "
                "%.2e, positions off by %.2e\n",
                r.iterations, int(r.converged), worst_shear, worst_stretch, off);
    EXPECT(worst_shear < 1e-4 && worst_stretch < 1e-6 && off < 1e-6);
    std::vector<double> p_into(p.size()), stretch_into(stretch.size()), shear_into(shear.size());
    OK(d.positions(p_into));
    OK(d.face_stretch(stretch_into));
    OK(d.shear_angles(shear_into));
    EXPECT(p_into == p && stretch_into == stretch && shear_into == shear);
    // Handle errors: mismatched targets, a vertex that is no handle, one out of range.
    Failure f = FAILURE(d.set_handles({0, 1}, {0.0, 0.0, 0.0}));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("3 values per handle"));
    f = FAILURE(d.move_handles({40}, {0.0, 0.0, 0.0}));  // 40 is interior
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("40"));
    f = FAILURE(d.set_handles({1000}, {0.0, 0.0, 0.0}));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("1000"));
    OK(d.clear_handles());
    OK(d.set_positions(g.p));
    EXPECT(OK(d.positions()) == g.p);
    f = FAILURE(d.set_positions({0.0, 0.0}));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);

    // Colliders: the square lifted to z = 0.35 and centred falls under gravity (implicit
    // Euler, h = 0.01, no handles) onto a sphere of radius 0.3 at the origin.
    std::vector<double> lifted = g.p;
    for (std::size_t k = 0; k < lifted.size(); k += 3) {
        lifted[k] -= 0.5;
        lifted[k + 1] -= 0.5;
        lifted[k + 2] = 0.35;
    }
    weft::Mesh sheet = OK(weft::Mesh::create(lifted, g.t));
    weft_deformer_options dyn = weft::deformer_options_default();
    dyn.gravity[2] = -9.81;
    dyn.time_step = 0.01;
    dyn.damping = 0.02;
    dyn.tolerance = 0.0;
    weft::Deformer fall = OK(weft::Deformer::create(sheet, uv, dyn));
    const std::array<double, 3> centre = {{0.0, 0.0, 0.0}};
    OK(fall.add_sphere(centre, 0.3));
    double closest = INFINITY;
    std::uint32_t pushed = 0;
    for (int k = 0; k < 60; ++k) {
        pushed = std::max(pushed, OK(fall.step(1)).pushed);
        std::vector<double> q = OK(fall.positions());
        for (std::size_t v = 0; v < q.size(); v += 3) closest = std::fmin(closest, dist(&q[v], centre.data(), 3));
    }
    EXPECT(closest >= 0.3 * (1.0 - 1e-12) && pushed > 0);
    // A floor plane at z = 0.2 instead.
    OK(fall.clear_colliders());
    OK(fall.set_positions(lifted));
    OK(fall.add_plane({0.0, 0.0, 0.2}, {0.0, 0.0, 1.0}));
    double lowest = INFINITY;
    pushed = 0;
    for (int k = 0; k < 40; ++k) {
        pushed = std::max(pushed, OK(fall.step(1)).pushed);
        std::vector<double> q = OK(fall.positions());
        for (std::size_t v = 2; v < q.size(); v += 3) lowest = std::fmin(lowest, q[v]);
    }
    EXPECT(lowest >= 0.2 - 1e-12 && lowest < 0.2 + 1e-3 && pushed > 0);
    // A closed box [-2, 2]^2 x [-1, 0.1] (outward corners counter-clockwise) as a mesh.
    const double box_p[] = {-2, -2, -1, 2, -2, -1, 2, 2, -1, -2, 2, -1, -2, -2, 0.1, 2, -2, 0.1, 2, 2, 0.1, -2, 2, 0.1};
    const std::uint32_t box_t[] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                   1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    weft::Mesh box = OK(weft::Mesh::create(box_p, box_t));
    OK(fall.clear_colliders());
    OK(fall.set_positions(lifted));
    OK(fall.add_mesh_collider(box));
    lowest = INFINITY;
    pushed = 0;
    for (int k = 0; k < 40; ++k) {
        pushed = std::max(pushed, OK(fall.step(1)).pushed);
        std::vector<double> q = OK(fall.positions());
        for (std::size_t v = 2; v < q.size(); v += 3) lowest = std::fmin(lowest, q[v]);
    }
    std::printf("colliders: closest to the sphere %.6f (radius 0.3), lowest z on the box %.6f (top 0.1)\n", closest,
                lowest);
    EXPECT(lowest >= 0.1 - 1e-9 && lowest < 0.1 + 1e-3 && pushed > 0);
    f = FAILURE(fall.add_sphere(centre, -1.0));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);
    f = FAILURE(fall.add_plane({0.0, 0.0}, {0.0, 0.0, 1.0}));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("3 values"));
    weft_deformer_options bad = dyn;
    bad.damping = 2.0;
    f = FAILURE(fall.set_options(bad));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);
    OK(fall.set_options(o));

    // Per-corner uv (6 values per face) of the same square: at rest it stays.
    std::vector<double> corner;
    for (std::uint32_t v : g.t) corner.insert(corner.end(), {uv[2 * v], uv[2 * v + 1]});
    weft::Deformer dc = OK(weft::Deformer::from_corner_uv(mesh, corner));
    OK(dc.step(5));
    EXPECT(max_abs_diff(OK(dc.positions()), g.p) < 1e-12);
    f = FAILURE(weft::Deformer::from_corner_uv(mesh, {0.0, 1.0}));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("6 values per face"));
    std::vector<double> zero_area(uv.size(), 0.0);
    f = FAILURE(weft::Deformer::create(mesh, zero_area));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("face"));
}

// Cuts: a closed tube of 24 facets cut open automatically gets one seam up its side (6 edges,
// 7 vertex copies); flattened, each side of the seam is 1.5 long as in 3D, and the OBJ
// written with the original vertices reads back.
static void test_cut(const std::string &dir) {
    const unsigned n = 24, ny = 6;
    const Arrays t = tube(n, ny);
    weft::Mesh mesh = OK(weft::Mesh::create(t.p, t.t));
    weft::Cut cut = OK(weft::Cut::to_disk(mesh));
    EXPECT(cut.original_vertex_count() == n * (ny + 1));
    EXPECT(cut.vertex_count() == n * (ny + 1) + ny + 1);
    EXPECT(cut.seam_count() == 1 && cut.seam_pair_count() == ny);
    std::vector<std::uint32_t> map = OK(cut.vertex_map());
    bool identity = map.size() == cut.vertex_count();
    for (std::uint32_t v = 0; identity && v < n * (ny + 1); ++v) identity = map[v] == v;
    EXPECT(identity);
    std::vector<weft::CutSeamPair> pairs = OK(cut.seam_pairs());
    EXPECT(pairs.size() == ny);
    bool sides = true;
    for (const weft::CutSeamPair &p : pairs)
        sides = sides && map[p.left_a] == p.a && map[p.right_a] == p.a && map[p.left_b] == p.b &&
                map[p.right_b] == p.b && p.left_a != p.right_a;
    EXPECT(sides);
    std::vector<std::uint32_t> flat_pairs(6 * ny), map_into(map.size());
    OK(cut.seam_pairs(flat_pairs));
    OK(cut.vertex_map(map_into));
    EXPECT(flat_pairs[0] == pairs[0].a && flat_pairs[5] == pairs[0].right_b && map_into == map);
    std::vector<weft::CutSeam> seams = OK(cut.seams());
    EXPECT(seams.size() == 1 && seams[0].first_pair == 0 && seams[0].pair_count == ny && !seams[0].is_user);

    weft::Mesh open = OK(cut.mesh());
    OK(open.validate());
    weft_solver_options o = weft::solver_options_default();
    o.tolerance = 1e-9;
    weft::Solver s = OK(weft::Solver::create(open, nullptr, o));
    OK(s.flatten());
    std::vector<double> uv = OK(s.uv());
    std::vector<weft::CutSeamReport> report = OK(cut.seam_report(uv));
    EXPECT(report.size() == 1);
    std::printf("cut: seam 3D %.9f, uv left %.9f, right %.9f, difference %.2e\n", report[0].length_3d,
                report[0].uv_length_left, report[0].uv_length_right, report[0].difference);
    EXPECT(std::fabs(report[0].length_3d - 1.5) < 1e-12);
    EXPECT(std::fabs(report[0].uv_length_left - 1.5) < 1e-6 && std::fabs(report[0].uv_length_right - 1.5) < 1e-6);
    EXPECT(std::fabs(report[0].difference) < 1e-6);
    Failure f = FAILURE(cut.seam_report({0.0, 0.0}));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);

    // One file per build of this test: ctest runs both builds at the same time.
    const std::string path = dir + (WEFT_HPP_EXCEPTIONS ? "/weft_hpp_all_cut.obj" : "/weft_hpp_all_cut_result.obj");
    OK(cut.write_obj(uv, path));
    weft::Mesh back = OK(weft::Mesh::from_obj(path));
    weft::Mesh back2 = OK(weft::Mesh::from_file(path));
    EXPECT(back.vertex_count() == n * (ny + 1) && back.triangle_count() == mesh.triangle_count());
    EXPECT(OK(back2.triangles()) == t.t);
    std::size_t vt = 0;
    if (std::FILE *file = std::fopen(path.c_str(), "r")) {
        char line[256];
        while (std::fgets(line, sizeof line, file)) vt += std::strncmp(line, "vt ", 3) == 0;
        std::fclose(file);
    }
    EXPECT(vt == cut.vertex_count());
    std::remove(path.c_str());
    f = FAILURE(cut.write_obj(uv, "/nonexistent/dir/x.obj"));
    EXPECT(f.status == WEFT_ERR_IO);

    // User seams: the column i = 0, as a list of paths and as flat arrays.
    std::vector<std::uint32_t> column;
    for (std::uint32_t j = 0; j <= ny; ++j) column.push_back(j * n);
    weft::Cut user = OK(weft::Cut::along(mesh, {column}, false));
    std::vector<weft::CutSeam> us = OK(user.seams());
    EXPECT(us.size() == 1 && us[0].is_user && us[0].pair_count == ny && user.vertex_count() == cut.vertex_count());
    const std::size_t lengths[] = {column.size()};
    weft::Cut flat = OK(weft::Cut::along(mesh, column, lengths, true));
    EXPECT(flat.seam_count() == 1 && flat.vertex_count() == user.vertex_count());
    f = FAILURE(weft::Cut::along(mesh, {{0, 2 * n}}, false));  // not an edge
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("seam 0"));
}

// The garment: a front and a back sewn at both sides match within 0.1 %; with 10 % warp
// shrinkage the cut seams (which run along the warp) are 1 / 0.9 times the finished ones.
static void test_garment() {
    const unsigned nx = 8, ny = 8;
    auto column = [&](unsigned i) {
        std::vector<std::uint32_t> out;
        for (unsigned j = 0; j <= ny; ++j) out.push_back(j * (nx + 1) + i);
        return out;
    };
    const Arrays front = half_tube(-0.5 * pi, true, nx, ny), back = half_tube(0.5 * pi, false, nx, ny);
    weft::Mesh fm = OK(weft::Mesh::create(front.p, front.t)), bm = OK(weft::Mesh::create(back.p, back.t));
    weft::Garment g = OK(weft::Garment::create());
    const std::array<double, 3> up = {{0.0, 0.0, 1.0}};
    const double up_c[3] = {0.0, 0.0, 1.0};
    EXPECT(OK(g.add_piece("front", fm, up)) == 0);
    EXPECT(OK(g.add_piece("back", bm, up_c)) == 1);
    EXPECT(OK(g.add_seam(0, column(nx), 1, column(0))) == 0);
    EXPECT(OK(g.add_seam(1, column(nx), 0, column(0), true)) == 1);
    Failure f = FAILURE(g.seam_report(0));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("not solved"));
    OK(g.set_shrinkage(10.0, 0.0));
    OK(g.solve());
    std::vector<weft_seam_report> all = OK(g.seam_report());
    EXPECT(all.size() == 2 && g.seam_count() == 2 && g.piece_count() == 2);
    // Shrinkage scales u by 1 / 0.9 and keeps v: a side at angle t to the warp gets longer
    // by sqrt(cos^2 t / 0.81 + sin^2 t), between 1 and 1 / 0.9, and at least 1.1 when the
    // side runs within 18.9 degrees of the warp, as these vertical sides do.
    for (const weft_seam_report &r : all) {
        EXPECT(r.relative_difference <= 1e-3 && r.uv_length_a > 1.4 && r.uv_length_a < 1.7);
        for (double ratio : {r.cut_length_a / r.uv_length_a, r.cut_length_b / r.uv_length_b})
            EXPECT(ratio >= 1.1 && ratio <= 1.0 / 0.9 + 1e-12);
    }
    EXPECT(OK(g.seam_report(1)).uv_length_b == all[1].uv_length_b);
    // The piece reports carry the shrinkage; options and the solve's report.
    std::vector<weft_piece_report> pieces = OK(g.piece_report());
    EXPECT(pieces.size() == 2 && pieces[1].shrinkage_warp_pct == 10.0 && pieces[1].shrinkage_weft_pct == 0.0);
    EXPECT(OK(g.piece_report(0)).error_avg == pieces[0].error_avg && pieces[0].flipped == 0);
    EXPECT(pieces[0].error_avg <= 3.0 * pieces[0].reference_error_avg);
    f = FAILURE(g.piece_report(2));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("piece 2"));
    weft_garment_options o = weft::garment_options_default();
    o.newton_iterations = 0;
    weft_garment_report rep = OK(g.solve(o));
    EXPECT(rep.newton_iterations == 0 && rep.max_seam_mismatch <= 1e-3 && rep.iterations >= 1);
    o.max_balance = 0.5;
    f = FAILURE(g.solve(o));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("options.max_balance:"));
    f = FAILURE(g.piece_report(0));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("not solved"));
    OK(g.solve());
    std::vector<double> uv = OK(g.uv(0)), into(uv.size());
    OK(g.uv(0, into));
    EXPECT(uv.size() == 2 * (nx + 1) * (ny + 1) && into == uv);
    f = FAILURE(g.uv(2));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("piece 2"));
    f = FAILURE(g.set_shrinkage(1.0, 1.0, 5));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT);
    f = FAILURE(g.add_piece("x", fm, {0.0, 1.0}));
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("3 values"));
    EXPECT(OK(g.add_seam(1, {0, 1000}, 0, {0, 1})) == 2);
    f = FAILURE(g.solve());
    EXPECT(f.status == WEFT_ERR_INVALID_ARGUMENT && f.has("piece \"back\"") && f.has("vertex 1000 is out of range"));
    weft::Garment moved = std::move(g);
    EXPECT(moved.piece_count() == 2 && moved.seam_count() == 3);
    weft::Garment plain;
    EXPECT(OK(plain.add_piece("solo", fm)) == 0 && plain.piece_count() == 1);
    std::printf("garment: seams %.6f / %.6f, cut with 10%% warp shrinkage %.6f / %.6f (ratios %.5f / %.5f)\n",
                all[0].uv_length_a, all[0].uv_length_b, all[0].cut_length_a, all[0].cut_length_b,
                all[0].cut_length_a / all[0].uv_length_a, all[0].cut_length_b / all[0].uv_length_b);
}

static void test_pattern_export(const std::string &dir);

int main(int argc, char **argv) {
    const std::string dir = argc > 1 ? argv[1] : ".";
    char version[32];
    std::snprintf(version, sizeof version, "%d.%d.%d", WEFT_VERSION_MAJOR, WEFT_VERSION_MINOR, WEFT_VERSION_PATCH);
    EXPECT(weft::version() == version);
    EXPECT(std::string(weft::status_name(WEFT_ERR_NOT_DISK)) == "WEFT_ERR_NOT_DISK");
    test_spans();
    test_mesh();
    test_mesh_desc();
    test_solver();
    test_isolines_and_net();
    test_deformer();
    test_cut(dir);
    test_garment();
    test_pattern_export(dir);
    std::printf("weft.hpp, every capability (%s): %d failures\n",
                WEFT_HPP_EXCEPTIONS ? "exceptions" : "no exceptions, weft::result", failures);
    return failures == 0 ? 0 : 1;
}

// weft::Pattern in either error mode: the texts from a solver and from its uv agree and are
// the files' bytes; the outline of a 6 x 4 grid has 2 (6 + 4) points; the seam allowance
// lies outside; the errors (odd uv, a closed mesh's outline, a bad option, an unwritable
// path) come back as weft::Error or weft::result.
static void test_pattern_export(const std::string &dir) {
    const Arrays a = grid(6, 4, 1);
    weft::Mesh mesh = OK(weft::Mesh::create(a.p, a.t));
    weft::Solver s = OK(weft::Solver::create(mesh));
    OK(s.flatten());
    weft::Pattern from_solver(s);
    weft::Pattern from_uv = OK(weft::Pattern::create(mesh, OK(s.uv())));
    weft::ExportOptions o;
    o.name = "Sleeve";
    o.c.seam_allowance = 0.05;
    const std::string svg = OK(from_solver.svg(o)), dxf = OK(from_uv.dxf(o)), obj = OK(from_solver.obj());
    EXPECT(svg == OK(from_uv.svg(o)) && dxf == OK(from_solver.dxf(o)) && obj == OK(from_uv.obj()));
    EXPECT(svg.find("<g id=\"cut_line\"") != std::string::npos && dxf.find("SEW_LINE") != std::string::npos);
    EXPECT(svg.find('\0') == std::string::npos && obj.find("\nvt ") != std::string::npos);
    const std::string path = dir + "/weft_hpp_all_pattern.svg";
    OK(from_uv.write_svg(path, o));
    std::FILE *f = std::fopen(path.c_str(), "rb");
    std::string file;
    if (f) {
        char buf[4096];
        for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) file.append(buf, n);
        std::fclose(f);
    }
    std::remove(path.c_str());
    EXPECT(file == svg);
    std::vector<std::uint32_t> vertices = OK(from_solver.outline_vertices());
    std::vector<double> points = OK(from_uv.outline_uv());
    EXPECT(vertices.size() == 20 && points.size() == 40);
    std::vector<double> cut = OK(from_solver.seam_allowance(0.05, 10.0));
    EXPECT(cut.size() % 3 == 0 && cut.size() / 3 > vertices.size());
    weft_boundary_segment_report whole = OK(from_uv.boundary_segment(0, 0));
    EXPECT(whole.edge_count == 20);

    Failure fail = FAILURE(weft::Pattern::create(mesh, {0.0, 1.0, 2.0}));
    EXPECT(fail.status == WEFT_ERR_INVALID_ARGUMENT && fail.has("2 values per vertex"));
    weft::ExportOptions bad;
    bad.c.units = 9;
    fail = FAILURE(from_solver.dxf(bad));
    EXPECT(fail.status == WEFT_ERR_INVALID_ARGUMENT && fail.has("options.units"));
    fail = FAILURE(from_solver.seam_allowance(-1.0));
    EXPECT(fail.status == WEFT_ERR_INVALID_ARGUMENT);
    fail = FAILURE(from_solver.write_obj(dir + "/no-such-folder/p.obj"));
    EXPECT(fail.status == WEFT_ERR_IO && fail.has("no-such-folder"));
    fail = FAILURE(from_solver.boundary_segment(0, 1000));
    EXPECT(fail.status == WEFT_ERR_INVALID_ARGUMENT);
    const Arrays t = tube(12, 3);
    weft::Mesh closed = OK(weft::Mesh::create(t.p, t.t));
    weft::Pattern tube_pattern = OK(weft::Pattern::create(closed, std::vector<double>(2 * closed.vertex_count())));
    fail = FAILURE(tube_pattern.outline_uv());
    EXPECT(fail.status == WEFT_ERR_NOT_DISK);
    std::printf("pattern: svg %zu bytes, dxf %zu bytes, outline %zu points, seam allowance %zu rows\n", svg.size(),
                dxf.size(), vertices.size(), cut.size() / 3);
}
