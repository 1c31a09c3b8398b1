// Generated test meshes and small geometry helpers (no CGAL, no OpenMesh).
#include "common.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <complex>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <utility>

namespace wt {
namespace {

const double kPi = std::acos(-1.0);

/** Rounds every coordinate to a float32 that survives OpenMesh's OBJ round trip exactly:
 *  OpenMesh reads coordinates through float32 and its writer prints a fixed 9 decimals, so
 *  each value is iterated to a fixed point of x -> strtof("%.9f" of x) (one or two steps). */
void make_float_exact(MeshData &m) {
    for (double &x : m.pos) {
        float f = static_cast<float>(x);
        for (int i = 0; i < 8; ++i) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.9f", static_cast<double>(f));
            const float g = std::strtof(buf, nullptr);
            if (g == f) break;
            f = g;
        }
        x = static_cast<double>(f);
    }
}

/** Deterministic uniform numbers in [-0.5, 0.5) (a 64-bit LCG; no <random> distribution, whose
 *  output differs between standard libraries). */
struct Lcg {
    std::uint64_t s;
    double next() {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(s >> 11) / 9007199254740992.0 - 0.5;
    }
};

/** A disk of concentric rings (ring k has 6k vertices, ring 0 is the centre), zipped into
 *  triangles counter-clockwise seen from +z; place(r, phi) gives the point of radius r in [0,1]. */
MeshData ring_disk(const std::string &name, int rings, const std::function<std::array<double, 3>(double, double, int, int)> &place) {
    MeshData m;
    m.name = name;
    std::vector<std::uint32_t> first(rings + 1);
    for (int k = 0; k <= rings; ++k) {
        first[k] = static_cast<std::uint32_t>(m.nv());
        const int n = k == 0 ? 1 : 6 * k;
        for (int j = 0; j < n; ++j) {
            const auto p = place(static_cast<double>(k) / rings, 2 * kPi * j / n, k, j);
            m.pos.insert(m.pos.end(), p.begin(), p.end());
        }
    }
    auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) { m.tri.insert(m.tri.end(), {a, b, c}); };
    for (int k = 1; k <= rings; ++k) {
        const int n0 = k == 1 ? 1 : 6 * (k - 1), n1 = 6 * k;
        auto in = [&](int i) { return first[k - 1] + static_cast<std::uint32_t>(i % n0); };
        auto out = [&](int j) { return first[k] + static_cast<std::uint32_t>(j % n1); };
        if (k == 1) {
            for (int j = 0; j < n1; ++j) add(in(0), out(j), out(j + 1));
            continue;
        }
        int i = 0, j = 0;
        while (i < n0 || j < n1) {
            const double a_next = static_cast<double>(i + 1) / n0, b_next = static_cast<double>(j + 1) / n1;
            if (j < n1 && (i == n0 || b_next <= a_next)) {
                add(in(i), out(j), out(j + 1));
                ++j;
            } else {
                add(in(i), out(j), in(i + 1));
                ++i;
            }
        }
    }
    make_float_exact(m);
    return m;
}

/** A regular (n+1)^2 grid on [-1,1]^2 mapped through f, counter-clockwise seen from +z. */
MeshData grid(const std::string &name, int n, const std::function<std::array<double, 3>(double, double)> &f) {
    MeshData m;
    m.name = name;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const auto p = f(-1.0 + 2.0 * i / n, -1.0 + 2.0 * j / n);
            m.pos.insert(m.pos.end(), p.begin(), p.end());
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const std::uint32_t a = j * (n + 1) + i, b = a + 1, c = b + n + 1, d = a + n + 1;
            m.tri.insert(m.tri.end(), {a, b, c, a, c, d});
        }
    make_float_exact(m);
    return m;
}

/** The faces of a convex polyhedron with all edges of length `edge`: every triple of mutually
 *  adjacent vertices, oriented outwards. */
std::vector<std::array<std::uint32_t, 3>> polyhedron_faces(const std::vector<std::array<double, 3>> &v, double edge) {
    auto d = [&](std::size_t a, std::size_t b) {
        double s = 0;
        for (int c = 0; c < 3; ++c) s += (v[a][c] - v[b][c]) * (v[a][c] - v[b][c]);
        return std::sqrt(s);
    };
    auto adj = [&](std::size_t a, std::size_t b) { return std::abs(d(a, b) - edge) < 1e-9; };
    std::vector<std::array<std::uint32_t, 3>> f;
    for (std::size_t a = 0; a < v.size(); ++a)
        for (std::size_t b = a + 1; b < v.size(); ++b)
            for (std::size_t c = b + 1; c < v.size(); ++c) {
                if (!adj(a, b) || !adj(b, c) || !adj(a, c)) continue;
                double e1[3], e2[3], n[3], g = 0;
                for (int k = 0; k < 3; ++k) e1[k] = v[b][k] - v[a][k], e2[k] = v[c][k] - v[a][k];
                n[0] = e1[1] * e2[2] - e1[2] * e2[1];
                n[1] = e1[2] * e2[0] - e1[0] * e2[2];
                n[2] = e1[0] * e2[1] - e1[1] * e2[0];
                for (int k = 0; k < 3; ++k) g += n[k] * (v[a][k] + v[b][k] + v[c][k]);
                if (g > 0) f.push_back({std::uint32_t(a), std::uint32_t(b), std::uint32_t(c)});
                else f.push_back({std::uint32_t(a), std::uint32_t(c), std::uint32_t(b)});
            }
    return f;
}

/** The polyhedron minus its last face, every face flat-subdivided into k*k equal triangles. */
MeshData subdivided_cap(const std::string &name, const std::vector<std::array<double, 3>> &v, double edge, int k) {
    auto faces = polyhedron_faces(v, edge);
    faces.pop_back();
    MeshData m;
    m.name = name;
    std::map<std::array<long long, 3>, std::uint32_t> index;
    auto vertex = [&](const std::array<double, 3> &p) {
        std::array<long long, 3> key;
        for (int c = 0; c < 3; ++c) key[c] = std::llround(p[c] * 1e9);
        auto it = index.find(key);
        if (it != index.end()) return it->second;
        const auto id = static_cast<std::uint32_t>(m.nv());
        m.pos.insert(m.pos.end(), p.begin(), p.end());
        index.emplace(key, id);
        return id;
    };
    for (const auto &f : faces) {
        auto P = [&](int i, int j) {
            std::array<double, 3> p;
            for (int c = 0; c < 3; ++c)
                p[c] = v[f[0]][c] + (v[f[1]][c] - v[f[0]][c]) * i / k + (v[f[2]][c] - v[f[0]][c]) * j / k;
            return vertex(p);
        };
        for (int j = 0; j < k; ++j)
            for (int i = 0; i + j < k; ++i) {
                m.tri.insert(m.tri.end(), {P(i, j), P(i + 1, j), P(i, j + 1)});
                if (i + j + 1 < k) m.tri.insert(m.tri.end(), {P(i + 1, j), P(i + 1, j + 1), P(i, j + 1)});
            }
    }
    return m;
}

} // namespace

MeshData hemisphere(int rings) {
    return ring_disk("hemisphere", rings, [](double r, double phi, int, int) {
        const double t = r * kPi / 2;
        return std::array<double, 3>{std::sin(t) * std::cos(phi), std::sin(t) * std::sin(phi), std::cos(t)};
    });
}

MeshData noisy_hemisphere(int rings, double noise) {
    Lcg rng{12345};
    const double dt = kPi / 2 / rings;
    MeshData m = ring_disk("noisy_hemisphere", rings, [&](double r, double phi, int k, int) {
        // Jitter along the surface by up to `noise` of the ring spacing, and radially by 3%.
        const double t = r * kPi / 2 + (k > 0 && k < rings ? noise * dt * rng.next() : 0.0);
        const double p = phi + (k > 0 ? noise * 2 * kPi / (6 * k) * rng.next() : 0.0);
        const double s = 1.0 + 0.06 * rng.next();
        return std::array<double, 3>{s * std::sin(t) * std::cos(p), s * std::sin(t) * std::sin(p), s * std::cos(t)};
    });
    return m;
}

MeshData saddle(int n) {
    return grid("saddle", n, [](double x, double y) { return std::array<double, 3>{x, y, 0.4 * (x * x - y * y)}; });
}

MeshData cylinder_patch(int n) {
    MeshData m = grid("cylinder_patch", n, [](double x, double y) {
        const double phi = 1.2 * x;
        return std::array<double, 3>{std::sin(phi), y, std::cos(phi)};
    });
    m.developable = true;
    return m;
}

MeshData wavy_plane(int n) {
    MeshData m = grid("wavy_plane", n, [](double x, double y) { return std::array<double, 3>{x, y, 0.15 * std::sin(3 * x)}; });
    m.developable = true;
    return m;
}

MeshData sheared_square(int n) {
    MeshData m = grid("sheared_square", n, [](double x, double y) { return std::array<double, 3>{x + 0.5 * y, y, 0.0}; });
    m.developable = true;
    return m;
}

MeshData octahedron_cap(int k) {
    const std::vector<std::array<double, 3>> v = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    return subdivided_cap("octahedron_cap", v, std::sqrt(2.0), k);
}

MeshData icosahedron_cap(int k) {
    const double g = (1 + std::sqrt(5.0)) / 2;
    std::vector<std::array<double, 3>> v;
    for (double a : {-1.0, 1.0})
        for (double b : {-g, g}) {
            v.push_back({0, a, b});
            v.push_back({a, b, 0});
            v.push_back({b, 0, a});
        }
    return subdivided_cap("icosahedron_cap", v, 2.0, k);
}

std::vector<MeshData> generated_meshes() {
    return {hemisphere(12), saddle(24), noisy_hemisphere(12, 0.6), cylinder_patch(20), wavy_plane(24), sheared_square(16)};
}

namespace {
struct Frame {
    double area;
    double q1x, q2x, q2y;  // local 2D coordinates of corners 1 and 2 (corner 0 at the origin, corner 1 on +x)
};
Frame frame(const MeshData &m, std::size_t f) {
    const double *p0 = &m.pos[3 * m.tri[3 * f]], *p1 = &m.pos[3 * m.tri[3 * f + 1]], *p2 = &m.pos[3 * m.tri[3 * f + 2]];
    double e1[3], e2[3];
    for (int c = 0; c < 3; ++c) e1[c] = p1[c] - p0[c], e2[c] = p2[c] - p0[c];
    const double l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2], cz = e1[0] * e2[1] - e1[1] * e2[0];
    const double twice = std::sqrt(cx * cx + cy * cy + cz * cz);
    return {twice / 2, l1, (e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]) / l1, twice / l1};
}
} // namespace

double area3d(const MeshData &m) {
    double a = 0;
    for (std::size_t f = 0; f < m.nf(); ++f) a += frame(m, f).area;
    return a;
}

double diameter3d(const MeshData &m) {
    double lo[3], hi[3];
    for (int c = 0; c < 3; ++c) lo[c] = std::numeric_limits<double>::infinity(), hi[c] = -lo[c];
    for (std::size_t v = 0; v < m.nv(); ++v)
        for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], m.pos[3 * v + c]), hi[c] = std::max(hi[c], m.pos[3 * v + c]);
    return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

double uv_signed_area(const MeshData &m, const std::vector<double> &uv) {
    double a = 0;
    for (std::size_t f = 0; f < m.nf(); ++f) {
        const double *w0 = &uv[2 * m.tri[3 * f]], *w1 = &uv[2 * m.tri[3 * f + 1]], *w2 = &uv[2 * m.tri[3 * f + 2]];
        a += 0.5 * ((w1[0] - w0[0]) * (w2[1] - w0[1]) - (w1[1] - w0[1]) * (w2[0] - w0[0]));
    }
    return a;
}

double uv_diameter(const std::vector<double> &uv) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (std::size_t v = 0; v < uv.size() / 2; ++v)
        for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], uv[2 * v + c]), hi[c] = std::max(hi[c], uv[2 * v + c]);
    return std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
}

void far_boundary_pair(const MeshData &m, std::uint32_t &a, std::uint32_t &b) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edge_use;
    std::vector<std::vector<std::uint32_t>> nbr(m.nv());
    for (std::size_t f = 0; f < m.nf(); ++f)
        for (int c = 0; c < 3; ++c) {
            std::uint32_t i = m.tri[3 * f + c], j = m.tri[3 * f + (c + 1) % 3];
            if (++edge_use[{std::min(i, j), std::max(i, j)}] == 1) nbr[i].push_back(j), nbr[j].push_back(i);
        }
    std::vector<char> boundary(m.nv(), 0);
    for (const auto &e : edge_use)
        if (e.second == 1) boundary[e.first.first] = boundary[e.first.second] = 1;
    auto farthest = [&](std::uint32_t s) {
        std::vector<double> d(m.nv(), std::numeric_limits<double>::infinity());
        using Item = std::pair<double, std::uint32_t>;
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
        d[s] = 0;
        q.push({0, s});
        while (!q.empty()) {
            auto [dv, v] = q.top();
            q.pop();
            if (dv > d[v]) continue;
            for (auto w : nbr[v]) {
                const double *p = &m.pos[3 * v], *r = &m.pos[3 * w];
                const double nd = dv + std::sqrt((p[0] - r[0]) * (p[0] - r[0]) + (p[1] - r[1]) * (p[1] - r[1]) + (p[2] - r[2]) * (p[2] - r[2]));
                if (nd < d[w]) d[w] = nd, q.push({nd, w});
            }
        }
        std::uint32_t best = s;
        for (std::uint32_t v = 0; v < m.nv(); ++v)
            if (boundary[v] && std::isfinite(d[v]) && d[v] > d[best]) best = v;
        return best;
    };
    std::uint32_t start = 0;
    while (start < m.nv() && !boundary[start]) ++start;
    a = farthest(start);
    b = farthest(a);
}

double similarity_rms(const std::vector<double> &from, const std::vector<double> &to) {
    using C = std::complex<double>;
    const std::size_t n = from.size() / 2;
    C zc = 0, wc = 0;
    for (std::size_t i = 0; i < n; ++i) zc += C(from[2 * i], from[2 * i + 1]), wc += C(to[2 * i], to[2 * i + 1]);
    zc /= double(n), wc /= double(n);
    C num = 0;
    double den = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const C z = C(from[2 * i], from[2 * i + 1]) - zc, w = C(to[2 * i], to[2 * i + 1]) - wc;
        num += std::conj(z) * w;
        den += std::norm(z);
    }
    const C s = num / den;
    double r = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const C z = C(from[2 * i], from[2 * i + 1]) - zc, w = C(to[2 * i], to[2 * i + 1]) - wc;
        r += std::norm(s * z - w);
    }
    return std::sqrt(r / double(n));
}

double arap_energy(const MeshData &m, const std::vector<double> &uv) {
    double e = 0, at = 0;
    for (std::size_t f = 0; f < m.nf(); ++f) {
        const Frame q = frame(m, f);
        const double *w0 = &uv[2 * m.tri[3 * f]], *w1 = &uv[2 * m.tri[3 * f + 1]], *w2 = &uv[2 * m.tri[3 * f + 2]];
        // B [q1 q2] = [d1 d2] with q1 = (q1x, 0), q2 = (q2x, q2y).
        const double d1u = w1[0] - w0[0], d1v = w1[1] - w0[1], d2u = w2[0] - w0[0], d2v = w2[1] - w0[1];
        const double b11 = d1u / q.q1x, b21 = d1v / q.q1x;
        const double b12 = (d2u - b11 * q.q2x) / q.q2y, b22 = (d2v - b21 * q.q2x) / q.q2y;
        const double t = std::atan2(b21 - b12, b11 + b22), c = std::cos(t), s = std::sin(t);
        const double r = (b11 - c) * (b11 - c) + (b12 + s) * (b12 + s) + (b21 - s) * (b21 - s) + (b22 - c) * (b22 - c);
        e += q.area * r;
        at += q.area;
    }
    return e / at;
}

double chebyshev_error_avg(const MeshData &m, const std::vector<double> &uv, unsigned *flipped) {
    double e = 0, at = 0;
    unsigned nflip = 0;
    for (std::size_t f = 0; f < m.nf(); ++f) {
        const Frame q = frame(m, f);
        const double *w0 = &uv[2 * m.tri[3 * f]], *w1 = &uv[2 * m.tri[3 * f + 1]], *w2 = &uv[2 * m.tri[3 * f + 2]];
        const double d1u = w1[0] - w0[0], d1v = w1[1] - w0[1], d2u = w2[0] - w0[0], d2v = w2[1] - w0[1];
        const double b11 = d1u / q.q1x, b21 = d1v / q.q1x;
        const double b12 = (d2u - b11 * q.q2x) / q.q2y, b22 = (d2v - b21 * q.q2x) / q.q2y;
        const double det = b11 * b22 - b12 * b21;
        if (det <= 0) ++nflip;
        const double j1 = std::hypot(b22, b21) / std::abs(det), j2 = std::hypot(b12, b11) / std::abs(det);
        e += q.area * ((j1 - 1) * (j1 - 1) + (j2 - 1) * (j2 - 1));
        at += q.area;
    }
    if (flipped) *flipped = nflip;
    return e / at;
}

void rescale_to_area(const MeshData &m, std::vector<double> &uv) {
    const double s = std::sqrt(area3d(m) / std::abs(uv_signed_area(m, uv)));
    double cu = 0, cv = 0;
    const std::size_t n = uv.size() / 2;
    for (std::size_t i = 0; i < n; ++i) cu += uv[2 * i], cv += uv[2 * i + 1];
    cu /= double(n), cv /= double(n);
    for (std::size_t i = 0; i < n; ++i) uv[2 * i] = cu + s * (uv[2 * i] - cu), uv[2 * i + 1] = cv + s * (uv[2 * i + 1] - cv);
}

} // namespace wt
