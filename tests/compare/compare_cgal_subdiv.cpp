// Loop (tsr_subdivide_loop) and Catmull-Clark (tsr_subdivide_catmark)
// against CGAL 5.5.1's Subdivision_method_3::Loop_subdivision and
// CatmullClark_subdivision on a Surface_mesh of Simple_cartesian<double>,
// closed meshes without creases (an icosahedron and a triangulated torus for
// Loop; a perturbed cube and a quad torus for Catmull-Clark), levels 1-3:
// the same vertex and face counts, and the same point sets to 1e-12 of the
// bounding-box diagonal (the largest distance from a point of either set to
// the nearest point of the other: CGAL numbers vertices its own way).
#include <tessera.h>

#include "compare_common.hpp"
#include "loop_meshes.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/subdivision_method_3.h>
#include <CGAL/version.h>

#include <string>

using loop_meshes::Tri;

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;

// A polygon mesh: `size` vertices per face.
struct Poly {
    std::string name;
    std::vector<double> positions;
    std::vector<int> indices;
    size_t size = 3;
};

Poly from_tri(const Tri& t) { return Poly{t.name, t.positions, t.indices, 3}; }

Poly cube() {
    Poly m;
    m.name = "perturbed cube";
    m.size = 4;
    for (int i = 0; i < 8; ++i)
        for (int b = 0; b < 3; ++b) m.positions.push_back(((i >> b & 1) ? 1.0 : -1.0) + 0.05 * ((i * 7 + b) % 3));
    m.indices = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
    return m;
}

Poly quad_torus() {
    Poly m;
    m.name = "quad torus 8x6";
    m.size = 4;
    const Tri t = loop_meshes::torus();
    m.positions = t.positions;
    const int nu = 8, nv = 6;
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i)
            m.indices.insert(m.indices.end(), {i + nu * j, (i + 1) % nu + nu * j, (i + 1) % nu + nu * ((j + 1) % nv),
                                               i + nu * ((j + 1) % nv)});
    return m;
}

void compare(const Poly& m, bool loop, int levels) {
    const size_t nv = m.positions.size() / 3, nf = m.indices.size() / m.size;
    CgalMesh cm;
    std::vector<CgalMesh::Vertex_index> vi;
    for (size_t v = 0; v < nv; ++v)
        vi.push_back(cm.add_vertex(Kernel::Point_3(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2])));
    for (size_t f = 0; f < nf; ++f) {
        std::vector<CgalMesh::Vertex_index> face;
        for (size_t k = 0; k < m.size; ++k) face.push_back(vi[static_cast<size_t>(m.indices[f * m.size + k])]);
        if (cm.add_face(face) == CgalMesh::null_face()) {
            std::printf("CGAL refused face %zu of %s\n", f, m.name.c_str());
            std::exit(1);
        }
    }
    namespace params = CGAL::parameters;
    if (loop)
        CGAL::Subdivision_method_3::Loop_subdivision(cm, params::number_of_iterations(levels));
    else
        CGAL::Subdivision_method_3::CatmullClark_subdivision(cm, params::number_of_iterations(levels));
    std::vector<double> cgal;
    for (auto v : cm.vertices()) {
        const auto& p = cm.point(v);
        cgal.insert(cgal.end(), {p.x(), p.y(), p.z()});
    }

    std::vector<size_t> offsets{0};
    for (size_t f = 0; f < nf; ++f) offsets.push_back(offsets.back() + m.size);
    std::vector<uint32_t> idx(m.indices.begin(), m.indices.end());
    tsr_surface* s = nullptr;
    const tsr_status st = loop ? tsr_subdivide_loop(m.positions.data(), nv, offsets.data(), nf, idx.data(), nullptr,
                                                    nullptr, static_cast<uint32_t>(levels), &s)
                               : tsr_subdivide_catmark(m.positions.data(), nv, offsets.data(), nf, idx.data(), nullptr,
                                                       nullptr, static_cast<uint32_t>(levels), &s);
    check_status(st, loop ? "tsr_subdivide_loop" : "tsr_subdivide_catmark");
    size_t n_vertices = 0, n_faces = 0, n_indices = 0;
    check_status(tsr_surface_counts(s, &n_vertices, &n_faces, &n_indices), "counts");
    const double* pos = nullptr;
    check_status(tsr_surface_arrays(s, &pos, nullptr, nullptr, nullptr), "arrays");
    const std::vector<double> mine(pos, pos + 3 * n_vertices);
    const double diag = loop_meshes::diagonal(m.positions);
    const bool same_counts = n_vertices == cm.number_of_vertices() && n_faces == cm.number_of_faces();
    const double d = loop_meshes::match_distance(mine, cgal);
    std::printf("%s %s, level %d: %zu vertices, %zu faces (CGAL %zu, %zu); point sets %.2e of the diagonal apart\n",
                loop ? "Loop" : "Catmull-Clark", m.name.c_str(), levels, n_vertices, n_faces,
                static_cast<size_t>(cm.number_of_vertices()), static_cast<size_t>(cm.number_of_faces()), d / diag);
    expect(same_counts, "same vertex and face counts as CGAL");
    expect(d <= 1e-12 * diag, "same points to 1e-12 of the bounding-box diagonal");
    tsr_surface_free(s);
}

}  // namespace

int main() {
    std::printf("CGAL %s\n", CGAL_VERSION_STR);
    for (int levels = 1; levels <= 3; ++levels) {
        compare(from_tri(loop_meshes::icosahedron()), true, levels);
        compare(from_tri(loop_meshes::torus()), true, levels);
        compare(cube(), false, levels);
        compare(quad_torus(), false, levels);
    }
    return failures ? 1 : 0;
}
