// The C++ wrapper of the isosurface functions: tessera::isosurface on a Grid
// (a closed sphere with outward unit normals; without normals on request;
// VTK's triangles), on raw floats with a carried field and a NaN hole, and
// failures as tessera::Error.
#include <tessera.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace {

int failures = 0;

void expect(bool ok, const char* what) {
    std::printf("  [%s] %s\n", ok ? "ok" : "FAIL", what);
    if (!ok) ++failures;
}

} // namespace

int main() {
    const size_t n = 20;
    const double h = 2.0 / static_cast<double>(n - 1);
    std::vector<float> values, x_field;
    for (size_t k = 0; k < n; ++k)
        for (size_t j = 0; j < n; ++j)
            for (size_t i = 0; i < n; ++i) {
                const double x = -1 + h * static_cast<double>(i), y = -1 + h * static_cast<double>(j),
                             z = -1 + h * static_cast<double>(k);
                values.push_back(static_cast<float>(-std::sqrt(x * x + y * y + z * z)));
                x_field.push_back(static_cast<float>(x));
            }
    const std::array<size_t, 3> dims{n, n, n};
    const std::array<double, 3> origin{-1, -1, -1}, spacing{h, h, h};
    const tessera::Grid grid = tessera::Grid::create(dims, origin, spacing, values);

    const tessera::Surface sphere = tessera::isosurface(grid, -0.6);
    const tessera::SurfaceTopology t = sphere.topology();
    expect(t.closed && t.edge_manifold && t.oriented && t.euler_characteristic == 2,
           "the sphere is closed, manifold, oriented, Euler characteristic 2");
    const double pi = 3.14159265358979323846;
    expect(std::fabs(sphere.area() / (4 * pi * 0.36) - 1) < 0.01, "area within 1 % of 4 pi r^2");
    expect(sphere.volume() > 0, "faces point out of the region above iso");
    bool outward = sphere.normals() != nullptr;
    for (size_t v = 0; outward && v < sphere.num_vertices(); ++v) {
        const auto& p = sphere.positions()[v];
        const auto& nv = sphere.normals()[v];
        outward = (p[0] * nv[0] + p[1] * nv[1] + p[2] * nv[2]) / 0.6 > 0.95;
    }
    expect(outward, "unit normals point outward");

    const tessera::Surface bare =
        tessera::isosurface(grid, -0.6, tessera::IsosurfaceOptions().with_normals(false));
    expect(bare.normals() == nullptr && bare.num_faces() == sphere.num_faces(), "normals off");
    const tessera::Surface vtk_rule = tessera::isosurface(
        grid, -0.6, tessera::IsosurfaceOptions().with_ambiguous_faces(TSR_AMBIGUOUS_VTK));
    expect(vtk_rule.topology().closed && vtk_rule.num_faces() == sphere.num_faces(),
           "VTK's triangles close the sphere too, as many as Tessera's");

    std::vector<float> holed = values;
    holed[3 + n * (10 + n * 10)] = std::numeric_limits<float>::quiet_NaN();
    const tessera::Surface open = tessera::isosurface(dims, origin, spacing, holed.data(), -0.6,
                                                      {{"x", x_field.data()}});
    expect(open.num_attributes() == 1 && open.attribute_name(0) == "x", "the field is carried");
    bool exact = true;
    for (size_t v = 0; v < open.num_vertices(); ++v) {
        exact = exact && std::fabs(open.attribute(0)[v] - open.positions()[v][0]) < 1e-6;
    }
    expect(exact, "the carried x field equals the vertices' x");
    expect(open.topology().boundary_edges > 0 && open.topology().edge_manifold,
           "the NaN sample leaves a hole, still manifold");

    const tessera::TetMesh tets = tessera::TetMesh::from_grid(grid);
    const tessera::Surface by_tets = tessera::isosurface(tets, 0, -0.6);
    expect(by_tets.topology().closed && by_tets.topology().euler_characteristic == 2 &&
               std::fabs(by_tets.area() / sphere.area() - 1) < 0.02,
           "marching tetrahedra on the tetrahedralized grid: a closed sphere of the same area");

    bool threw = false;
    try {
        tessera::isosurface(grid, std::numeric_limits<double>::quiet_NaN());
    } catch (const tessera::Error& e) {
        threw = e.status() == TSR_ERROR_INVALID_ARGUMENT;
    }
    expect(threw, "a NaN iso-value throws tessera::Error (invalid argument)");

    std::printf("%s: %d failure(s)\n", failures ? "FAILED" : "passed", failures);
    return failures ? 1 : 0;
}
