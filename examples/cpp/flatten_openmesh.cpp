// Flatten a mesh read with OpenMesh into a woven-fabric (Chebyshev net) pattern with weft,
// and write it back as an OBJ whose texture coordinates are the flat pattern (true scale:
// one uv unit is one unit of yarn length on the surface).
//
//   weft_flatten_openmesh input.obj output.obj [chebyshev|arap|lscm]
#include <weft.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <cstdio>
#include <cstring>
#include <vector>

struct Traits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using TexCoord2D = OpenMesh::Vec2d;
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

int main(int argc, char **argv) {
    if (argc < 3 || argc > 4) {
        std::fprintf(stderr, "usage: %s input.obj output.obj [chebyshev|arap|lscm]\n", argv[0]);
        return 2;
    }
    omlog().disable();  // OpenMesh would log every file it writes
    Mesh mesh;
    if (!OpenMesh::IO::read_mesh(mesh, argv[1])) {  // note: OpenMesh reads coordinates as float32
        std::fprintf(stderr, "cannot read %s\n", argv[1]);
        return 1;
    }

    // OpenMesh -> flat arrays (weft.h layout: 3 doubles per vertex, 3 indices per triangle).
    std::vector<double> positions;
    std::vector<std::uint32_t> triangles;
    for (auto v : mesh.vertices()) {
        const auto &p = mesh.point(v);
        positions.insert(positions.end(), {p[0], p[1], p[2]});
    }
    for (auto f : mesh.faces())
        for (auto v : mesh.fv_range(f)) triangles.push_back(static_cast<std::uint32_t>(v.idx()));

    weft_solver_options options = weft_solver_options_default();  // Chebyshev, paper's stop rule
    if (argc == 4 && std::strcmp(argv[3], "arap") == 0) options.method = WEFT_METHOD_ARAP;
    if (argc == 4 && std::strcmp(argv[3], "lscm") == 0) options.method = WEFT_METHOD_LSCM;

    try {
        const weft::Mesh wmesh(positions, triangles);
        weft::Solver solver(wmesh, nullptr, options);
        const weft_report report = solver.flatten();
        const weft_error_summary error = solver.error();
        std::printf("%zu faces: %u iterations in %.3f s, Chebyshev error avg %.3e, max shear %.1f deg, %u flipped\n",
                    wmesh.triangle_count(), report.iterations, report.seconds, error.error_avg, error.max_shear_deg,
                    error.flipped);

        // uv -> OpenMesh vertex texture coordinates -> OBJ with "vt" lines.
        const std::vector<double> uv = solver.uv();
        mesh.request_vertex_texcoords2D();
        for (auto v : mesh.vertices()) mesh.set_texcoord2D(v, Mesh::TexCoord2D(uv[2 * v.idx()], uv[2 * v.idx() + 1]));
    } catch (const weft::Error &e) {
        std::fprintf(stderr, "weft: %s\n", e.what());
        return 1;
    }
    if (!OpenMesh::IO::write_mesh(mesh, argv[2], OpenMesh::IO::Options::VertexTexCoord, 9)) {
        std::fprintf(stderr, "cannot write %s\n", argv[2]);
        return 1;
    }
    std::printf("wrote %s\n", argv[2]);
    return 0;
}
