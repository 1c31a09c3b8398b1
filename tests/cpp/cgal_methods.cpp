// The only translation unit that includes CGAL (slow to compile): runs CGAL 5.5's
// Surface_mesh_parameterization methods on a copy of a mesh in a CGAL::Surface_mesh.
#include "common.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Surface_mesh_parameterization/ARAP_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Barycentric_mapping_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Discrete_authalic_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Discrete_conformal_map_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Iterative_authalic_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Two_vertices_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace wt {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SM = CGAL::Surface_mesh<Kernel::Point_3>;
using VD = SM::Vertex_index;
using HD = SM::Halfedge_index;
namespace SMP = CGAL::Surface_mesh_parameterization;

SM to_surface_mesh(const MeshData &m) {
    SM sm;
    for (std::size_t v = 0; v < m.nv(); ++v) sm.add_vertex(Kernel::Point_3(m.pos[3 * v], m.pos[3 * v + 1], m.pos[3 * v + 2]));
    for (std::size_t f = 0; f < m.nf(); ++f) {
        if (sm.add_face(VD(m.tri[3 * f]), VD(m.tri[3 * f + 1]), VD(m.tri[3 * f + 2])) == SM::null_face()) {
            throw std::runtime_error(m.name + ": CGAL::Surface_mesh refused face " + std::to_string(f));
        }
    }
    return sm;
}

/** Redirects std::cout and std::cerr to a string and the working folder to a fresh temporary
 *  one, for as long as it lives (Iterative_authalic_parameterizer_3 prints every iteration and
 *  writes last_solve.off into the working folder). */
class Quiet {
public:
    Quiet() : old_out_(std::cout.rdbuf(sink_.rdbuf())), old_err_(std::cerr.rdbuf(sink_.rdbuf())), old_dir_(std::filesystem::current_path()) {
        std::string tmpl = (std::filesystem::temp_directory_path() / "weft-cgal-XXXXXX").string();
        if (mkdtemp(tmpl.data()) == nullptr) {
            restore();
            throw std::runtime_error("mkdtemp failed");
        }
        dir_ = tmpl;
        std::filesystem::current_path(dir_);
    }
    ~Quiet() {
        restore();
        std::error_code ec;
        std::filesystem::current_path(old_dir_, ec);
        std::filesystem::remove_all(dir_, ec);
    }
    Quiet(const Quiet &) = delete;
    Quiet &operator=(const Quiet &) = delete;

private:
    void restore() {
        std::cout.rdbuf(old_out_);
        std::cerr.rdbuf(old_err_);
    }
    std::ostringstream sink_;
    std::streambuf *old_out_, *old_err_;
    std::filesystem::path old_dir_, dir_;
};

/** What SMP::parameterize() does, without copying the parameterizer (the iterative authalic
 *  one is not copyable). The timing covers the index maps and the parameterization. */
template <typename Parameterizer>
CgalResult run(SM &sm, Parameterizer &&parameterizer) {
    auto uvmap = sm.add_property_map<VD, Kernel::Point_2>("v:uv", Kernel::Point_2(0, 0)).first;
    const HD border = CGAL::Polygon_mesh_processing::longest_border(sm).first;
    CgalResult r;
    const auto t0 = std::chrono::steady_clock::now();
    auto vimap = get(CGAL::dynamic_vertex_property_t<int>(), sm);
    SMP::internal::fill_index_map_of_cc(border, sm, vimap);
    auto vpmap = get(CGAL::dynamic_vertex_property_t<bool>(), sm);
    r.status = static_cast<int>(parameterizer.parameterize(sm, border, uvmap, vimap, vpmap));
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.uv.resize(2 * sm.number_of_vertices());
    for (VD v : sm.vertices()) {
        r.uv[2 * std::size_t(v)] = uvmap[v].x();
        r.uv[2 * std::size_t(v) + 1] = uvmap[v].y();
    }
    return r;
}

} // namespace

const char *cgal_method_name(CgalMethod m) {
    switch (m) {
    case CgalMethod::LSCM: return "CGAL LSCM";
    case CgalMethod::ARAP: return "CGAL ARAP";
    case CgalMethod::DiscreteConformal: return "CGAL discrete conformal";
    case CgalMethod::DiscreteAuthalic: return "CGAL discrete authalic";
    case CgalMethod::MeanValue: return "CGAL mean value";
    case CgalMethod::Barycentric: return "CGAL Tutte (barycentric)";
    case CgalMethod::IterativeAuthalic: return "CGAL iterative authalic";
    }
    return "?";
}

bool cgal_fixed_border(CgalMethod m) { return m != CgalMethod::LSCM && m != CgalMethod::ARAP; }

CgalResult cgal_parameterize(CgalMethod method, const MeshData &m, std::uint32_t pin_a, std::uint32_t pin_b) {
    SM sm = to_surface_mesh(m);
    switch (method) {
    case CgalMethod::LSCM:
        return run(sm, SMP::LSCM_parameterizer_3<SM, SMP::Two_vertices_parameterizer_3<SM>>(
                           SMP::Two_vertices_parameterizer_3<SM>(VD(pin_a), VD(pin_b))));
    case CgalMethod::ARAP: return run(sm, SMP::ARAP_parameterizer_3<SM>());
    case CgalMethod::DiscreteConformal: return run(sm, SMP::Discrete_conformal_map_parameterizer_3<SM>());
    case CgalMethod::DiscreteAuthalic: return run(sm, SMP::Discrete_authalic_parameterizer_3<SM>());
    case CgalMethod::MeanValue: return run(sm, SMP::Mean_value_coordinates_parameterizer_3<SM>());
    case CgalMethod::Barycentric: return run(sm, SMP::Barycentric_mapping_parameterizer_3<SM>());
    case CgalMethod::IterativeAuthalic: {
        Quiet quiet;
        SMP::Iterative_authalic_parameterizer_3<SM> parameterizer;
        return run(sm, parameterizer);
    }
    }
    throw std::logic_error("unknown CGAL method");
}

} // namespace wt
