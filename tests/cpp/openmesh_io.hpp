// OpenMesh <-> flat arrays, and OBJ writing with enough digits for float32 round trips.
#ifndef WEFT_TESTS_CPP_OPENMESH_IO_HPP
#define WEFT_TESTS_CPP_OPENMESH_IO_HPP

#include "common.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <stdexcept>
#include <string>

namespace wt {

struct OMTraits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
    using TexCoord2D = OpenMesh::Vec2d;
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<OMTraits>;

inline OMesh to_openmesh(const MeshData &m) {
    OMesh om;
    for (std::size_t v = 0; v < m.nv(); ++v) om.add_vertex(OMesh::Point(m.pos[3 * v], m.pos[3 * v + 1], m.pos[3 * v + 2]));
    for (std::size_t f = 0; f < m.nf(); ++f) {
        if (!om.add_face(OMesh::VertexHandle(int(m.tri[3 * f])), OMesh::VertexHandle(int(m.tri[3 * f + 1])),
                         OMesh::VertexHandle(int(m.tri[3 * f + 2])))
                 .is_valid())
            throw std::runtime_error(m.name + ": OpenMesh refused face " + std::to_string(f));
    }
    return om;
}

/** The positions OpenMesh holds (for OBJ/OFF files: what it read through float32). */
inline MeshData from_openmesh(const OMesh &om, const std::string &name) {
    MeshData m;
    m.name = name;
    for (auto v : om.vertices()) {
        const auto &p = om.point(v);
        m.pos.insert(m.pos.end(), {p[0], p[1], p[2]});
    }
    for (auto f : om.faces())
        for (auto v : om.fv_range(f)) m.tri.push_back(static_cast<std::uint32_t>(v.idx()));
    return m;
}

inline OMesh load_openmesh(const std::string &path, bool texcoords = false) {
    OMesh om;
    OpenMesh::IO::Options opt;
    if (texcoords) {
        om.request_vertex_texcoords2D();
        opt += OpenMesh::IO::Options::VertexTexCoord;
    }
    if (!OpenMesh::IO::read_mesh(om, path, opt)) throw std::runtime_error("OpenMesh cannot read " + path);
    return om;
}

/** Saves with 9 significant digits (a float32 round trip; OpenMesh's default is 6). */
inline void save_openmesh(const OMesh &om, const std::string &path, bool texcoords = false) {
    OpenMesh::IO::Options opt;
    if (texcoords) opt += OpenMesh::IO::Options::VertexTexCoord;
    if (!OpenMesh::IO::write_mesh(om, path, opt, 9)) throw std::runtime_error("OpenMesh cannot write " + path);
}

} // namespace wt

#endif
