// tet_mesh: the C++ wrapper over Tessera's tetrahedral meshes. Splits the
// Marschner-Lobb volume (or loads argv[1]) into tets, saves and reloads it as
// a VTK unstructured grid, locates points along a line with hints, and checks
// that the barycentric interpolant equals the samples at the vertices and
// reproduces a linear field (value and gradients) to 1e-12.
#include <tessera.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
    try {
        tessera::TetMesh mesh;
        if (argc > 1) {
            mesh = tessera::TetMesh::load(argv[1], true);
        } else {
            tessera::Grid grid = tessera::Grid::marschner_lobb(13);
            mesh = tessera::TetMesh::from_grid(grid, tessera::CellSplit::Six);
            const std::string path = "tet_mesh_cpp.vtk";
            mesh.save(path);
            tessera::TetMesh back = tessera::TetMesh::load(path);
            if (back.num_tets() != mesh.num_tets() || back.attribute_name(0) != "scalars") {
                std::cerr << "tet_mesh: save/load round trip changed the mesh\n";
                return 1;
            }
            std::remove(path.c_str());
        }
        const size_t n = mesh.num_points();
        const auto* points = mesh.points();
        std::cout << n << " vertices, " << mesh.num_tets() << " tets, "
                  << mesh.boundary_triangles().size() << " boundary triangles, volume "
                  << mesh.quality_stats().total_volume << "\n";

        // Walk along a line, each query hinted with the previous answer.
        const auto lo = points[0];
        const auto hi = points[n - 1];
        uint32_t hint = TSR_NO_TET;
        size_t inside = 0;
        for (int i = 0; i <= 100; i++) {
            const double s = i / 100.0;
            auto l = mesh.locate({lo[0] + s * (hi[0] - lo[0]), lo[1] + s * (hi[1] - lo[1]),
                                  lo[2] + s * (hi[2] - lo[2])},
                                 hint);
            inside += l.inside();
            hint = l.tet;
        }
        std::cout << inside << " of 101 points on the diagonal are inside\n";
        if (argc > 1) {
            return 0;
        }
        // At the vertices the interpolant is the sample itself.
        std::vector<std::array<double, 3>> at(points, points + n);
        auto s = mesh.interpolate(0, at);
        double worst = 0;
        for (size_t i = 0; i < n; i++) {
            worst = std::max(worst, std::fabs(s.values[i] - mesh.attribute(0)[i]));
        }
        std::vector<double> f(n);
        for (size_t i = 0; i < n; i++) {
            f[i] = 1.0 - points[i][0] + 0.5 * points[i][1] + 2.0 * points[i][2];
        }
        const uint32_t a = mesh.add_attribute("linear", f);
        for (const auto& g : mesh.gradients(a, false)) {
            worst = std::max(worst, std::fabs(g[0] + 1.0) + std::fabs(g[1] - 0.5) +
                                        std::fabs(g[2] - 2.0));
        }
        for (const auto& g : mesh.interpolate_gradient(a, {{0.1, 0.2, 0.3}, {-0.7, 0.4, 0.9}})) {
            worst = std::max(worst, std::fabs(g[0] + 1.0) + std::fabs(g[1] - 0.5) +
                                        std::fabs(g[2] - 2.0));
        }
        std::cout << "worst error " << worst << "\n";
        if (!(worst < 1e-12) || inside != 101) {
            std::cerr << "tet_mesh: interpolation check failed\n";
            return 1;
        }
        try {
            mesh.attribute_index("no-such-attribute");
            std::cerr << "tet_mesh: expected an error\n";
            return 1;
        } catch (const tessera::Error& e) {
            std::cout << "expected error: " << e.status_name() << ": " << e.what() << "\n";
        }
        return 0;
    } catch (const tessera::Error& e) {
        std::cerr << "tet_mesh: " << e.status_name() << ": " << e.what() << "\n";
        return 1;
    }
}
