// Shared declarations of the C++ comparison tests (tests/cpp). No CGAL here: CGAL lives in
// cgal_methods.cpp only, so that the slow-to-compile headers are parsed once.
#ifndef WEFT_TESTS_CPP_COMMON_HPP
#define WEFT_TESTS_CPP_COMMON_HPP

#include <cstdint>
#include <string>
#include <vector>

namespace wt {

/** A triangle mesh as flat arrays (the layout weft.h uses). */
struct MeshData {
    std::string name;
    std::vector<double> pos;       // 3 per vertex
    std::vector<std::uint32_t> tri;  // 3 per face
    bool developable = false;      // an isometry to the plane exists (Chebyshev error -> 0)
    std::size_t nv() const { return pos.size() / 3; }
    std::size_t nf() const { return tri.size() / 3; }
};

// ---- generated meshes (meshes.cpp); coordinates are multiples of 2^-21 (float32-exact, and
//      exact through OpenMesh's OBJ writer) except the two polyhedral caps ----
MeshData hemisphere(int rings);
MeshData noisy_hemisphere(int rings, double noise);
MeshData saddle(int n);
MeshData cylinder_patch(int n);
MeshData wavy_plane(int n);
MeshData sheared_square(int n);
/** Octahedron minus one face, each face flat-subdivided into k*k: all areas equal, 3 cones. */
MeshData octahedron_cap(int k);
/** Icosahedron minus one face, flat-subdivided into k*k: all areas equal (to rounding), 9 cones. */
MeshData icosahedron_cap(int k);
/** The six generated disk meshes of the comparison. */
std::vector<MeshData> generated_meshes();

// ---- geometry helpers (meshes.cpp) ----
double area3d(const MeshData &m);
double diameter3d(const MeshData &m);            // bounding-box diagonal
double uv_signed_area(const MeshData &m, const std::vector<double> &uv);
double uv_diameter(const std::vector<double> &uv);  // bounding-box diagonal
/** Two boundary vertices far apart: double sweep of edge-path (Dijkstra) distances. */
void far_boundary_pair(const MeshData &m, std::uint32_t &a, std::uint32_t &b);
/** RMS distance after the best similarity z -> s z + t (complex least squares) maps `from`
 *  onto `to`. */
double similarity_rms(const std::vector<double> &from, const std::vector<double> &to);
/** Isometric (ARAP) energy sum A_t ||B_t - R_t||^2 / sum A_t, R_t the closest rotation. */
double arap_energy(const MeshData &m, const std::vector<double> &uv);
/** The Chebyshev error computed here independently of weft: sum A_t D_t^2 / sum A_t with
 *  D^2 = (|J1| - 1)^2 + (|J2| - 1)^2, J = B^-1; counts faces with det B <= 0 in *flipped. */
double chebyshev_error_avg(const MeshData &m, const std::vector<double> &uv, unsigned *flipped);
/** Scales uv about its centroid so that its area equals the 3D area. */
void rescale_to_area(const MeshData &m, std::vector<double> &uv);

// ---- CGAL (cgal_methods.cpp) ----
enum class CgalMethod { LSCM, ARAP, DiscreteConformal, DiscreteAuthalic, MeanValue, Barycentric, IterativeAuthalic };
constexpr CgalMethod kAllCgalMethods[] = {CgalMethod::LSCM, CgalMethod::ARAP, CgalMethod::DiscreteConformal,
                                          CgalMethod::DiscreteAuthalic, CgalMethod::MeanValue,
                                          CgalMethod::Barycentric, CgalMethod::IterativeAuthalic};
const char *cgal_method_name(CgalMethod m);
/** Whether the method fixes the border on a circle (its scale is arbitrary). */
bool cgal_fixed_border(CgalMethod m);
struct CgalResult {
    int status = -1;          // CGAL::Surface_mesh_parameterization::Error_code (0 = OK)
    std::vector<double> uv;   // 2 per vertex, in the input vertex order
    double seconds = 0;       // parameterize() only
};
/** Runs one CGAL parameterizer on a copy of the mesh in a CGAL::Surface_mesh. LSCM uses
 *  Two_vertices_parameterizer_3(pin_a, pin_b), which puts them at (0, 0.5) and (1, 0.5);
 *  ARAP uses its default border parameterizer; the others the circular arc-length border.
 *  The iterative authalic method runs silenced in a temporary folder. */
CgalResult cgal_parameterize(CgalMethod method, const MeshData &m, std::uint32_t pin_a, std::uint32_t pin_b);

} // namespace wt

#endif
