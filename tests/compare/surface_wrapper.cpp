// surface_wrapper: exercises the surface part of bindings/cpp/tessera.hpp
// (tessera::Surface): creation from vectors (polygons, the compact layout,
// triangles), RAII and moves, exceptions carrying the C status and message,
// the topology, area, volume and bounds of the closed unit cube (closed,
// edge-manifold, oriented, χ = 2, area 6, volume 1, exact in double), normals
// and attributes, triangulation, and a save/load round trip through every
// format (.ply .obj .off .vtk .stl) that keeps what each format holds.
// argv[1]: a scratch directory.
#include <tessera.hpp>

#include "wrapper_checks.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

using Points = std::vector<std::array<double, 3>>;
using Faces = std::vector<std::vector<uint32_t>>;

// The unit cube [0, 1]³ as 6 outward quads; vertex x + 2y + 4z is at (x, y, z).
Points cube_points() {
    Points p;
    for (uint32_t i = 0; i < 8; ++i) {
        p.push_back({static_cast<double>(i & 1u), static_cast<double>((i >> 1) & 1u),
                     static_cast<double>((i >> 2) & 1u)});
    }
    return p;
}

Faces cube_faces() {
    return {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
}

bool same_points(const tessera::Surface& s, const Points& p) {
    if (s.num_vertices() != p.size()) {
        return false;
    }
    const std::array<double, 3>* q = s.positions();
    for (size_t i = 0; i < p.size(); ++i) {
        if (q[i] != p[i]) {
            return false;
        }
    }
    return true;
}

bool closed_unit_cube(const tessera::Surface& s) {
    const tessera::SurfaceTopology t = s.topology();
    return t.closed && t.edge_manifold && t.oriented && t.euler_characteristic == 2 &&
           t.boundary_edges == 0 && t.vertices == 8 && s.area() == 6.0 && s.volume() == 1.0;
}

void cube() {
    std::printf("\n-- the unit cube\n");
    tessera::Surface s = tessera::Surface::create(cube_points(), cube_faces());
    CHECK(s && s.num_vertices() == 8 && s.num_faces() == 6 && s.num_indices() == 24);
    const tessera::SurfaceTopology t = s.topology();
    CHECK(t.closed && t.edge_manifold && t.oriented);
    CHECK(t.euler_characteristic == 2 && t.vertices == 8 && t.edges == 12 && t.faces == 6);
    CHECK(t.boundary_edges == 0 && t.non_manifold_edges == 0 && t.inconsistent_edges == 0);
    CHECK(s.area() == 6.0);   // unit squares, each split into two exact halves
    CHECK(s.volume() == 1.0); // determinants of small integers
    const tessera::Bounds b = s.bounds();
    CHECK(b.min == (std::array<double, 3>{0, 0, 0}) && b.max == (std::array<double, 3>{1, 1, 1}));
    CHECK(s.faces() == cube_faces() && s.face(5) == (std::vector<uint32_t>{1, 3, 7, 5}));
    CHECK(s.offsets()[6] == 24 && s.indices()[23] == 5 && s.normals() == nullptr);

    // The compact layout and the triangulation give the same solid.
    tessera::Surface c = tessera::Surface::create(cube_points(), {0, 4, 8, 12, 16, 20, 24},
                                                  {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4,
                                                   2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5});
    CHECK(c.faces() == s.faces());
    tessera::Surface tri = s.triangulated();
    CHECK(tri.num_faces() == 12 && tri.face(1) == (std::vector<uint32_t>{0, 3, 1}));
    CHECK(closed_unit_cube(tri) && tri.topology().edges == 18);
    std::vector<std::array<uint32_t, 3>> triangles;
    for (const auto& f : tri.faces()) {
        triangles.push_back({f[0], f[1], f[2]});
    }
    tessera::Surface t2 = tessera::Surface::create_triangles(cube_points(), triangles);
    CHECK(t2.faces() == tri.faces() && closed_unit_cube(t2));

    // An open box (the top removed) and a flipped face are detected.
    Faces open = cube_faces();
    open.erase(open.begin() + 1);
    const tessera::SurfaceTopology o = tessera::Surface::create(cube_points(), open).topology();
    CHECK(!o.closed && o.edge_manifold && o.oriented && o.boundary_edges == 4 && o.euler_characteristic == 1);
    Faces flipped = cube_faces();
    flipped[0] = {0, 1, 3, 2};
    const tessera::SurfaceTopology f = tessera::Surface::create(cube_points(), flipped).topology();
    CHECK(f.closed && !f.oriented && f.inconsistent_edges == 4);

    // Moves transfer the handle.
    tessera::Surface moved = std::move(s);
    CHECK(!s && moved && moved.num_faces() == 6); // NOLINT(bugprone-use-after-move)
    s = std::move(moved);
    CHECK(s && !moved);
    tsr_surface* h = s.release();
    CHECK(!s && h != nullptr);
    tessera::Surface again(h);
    CHECK(again.num_vertices() == 8);
}

void errors() {
    std::printf("\n-- errors\n");
    Faces bad = cube_faces();
    bad[2][1] = 8;
    EXPECT_THROW(tessera::Surface::create(cube_points(), bad), TSR_ERROR_INVALID_ARGUMENT, "face 2");
    Points nan = cube_points();
    nan[3][0] = std::nan("");
    EXPECT_THROW(tessera::Surface::create(nan, cube_faces()), TSR_ERROR_INVALID_ARGUMENT, "vertex 3");
    EXPECT_THROW(tessera::Surface::create(cube_points(), Faces{{0, 1}}), TSR_ERROR_INVALID_ARGUMENT,
                 "at least 3");
    EXPECT_THROW(tessera::Surface::load("/nonexistent/x.ply"), TSR_ERROR_IO, "x.ply");
    EXPECT_THROW(tessera::Surface::load("x.dxf"), TSR_ERROR_INVALID_ARGUMENT, "unknown surface mesh format");
    tessera::Surface empty;
    EXPECT_THROW(empty.num_faces(), TSR_ERROR_NULL_ARGUMENT, "mesh");
    tessera::Surface none = tessera::Surface::create({}, Faces{});
    CHECK(none.num_vertices() == 0 && none.num_faces() == 0 && none.area() == 0.0);
    EXPECT_THROW(none.bounds(), TSR_ERROR_DEGENERATE, "no vertices");
    tessera::Surface s = tessera::Surface::create(cube_points(), cube_faces());
    bool out_of_range = false;
    try {
        s.face(6);
    } catch (const std::out_of_range&) {
        out_of_range = true;
    }
    CHECK(out_of_range);
    EXPECT_THROW(s.set_normals(Points(7)), TSR_ERROR_INVALID_ARGUMENT, "7 values for 8 vertices");
    EXPECT_THROW(s.add_attribute("a", std::vector<double>(9)), TSR_ERROR_INVALID_ARGUMENT, "9 values");
    s.add_attribute("a", std::vector<double>(8, 1.0));
    EXPECT_THROW(s.add_attribute("a", std::vector<double>(8)), TSR_ERROR_INVALID_ARGUMENT, "already");
    EXPECT_THROW(s.attribute_index("b"), TSR_ERROR_INVALID_ARGUMENT, "no attribute `b`");
    EXPECT_THROW(s.attribute_name(1), TSR_ERROR_INVALID_ARGUMENT, "out of range");
}

void files(const std::string& dir) {
    std::printf("\n-- files\n");
    // Positions with long decimal forms (thirds shifted by 0.1), normals and
    // an attribute; the faces are the cube's, so the solid stays closed.
    Points p = cube_points();
    for (auto& q : p) {
        for (double& x : q) {
            x = x / 3.0 + 0.1;
        }
    }
    tessera::Surface s = tessera::Surface::create(p, cube_faces());
    Points n(8);
    std::vector<double> height(8);
    for (size_t i = 0; i < 8; ++i) {
        for (size_t a = 0; a < 3; ++a) {
            n[i][a] = p[i][a] - 0.5;
        }
        height[i] = p[i][2] * 7.0;
    }
    s.set_normals(n);
    CHECK(s.normals() != nullptr && s.normals()[7] == n[7]);
    CHECK(s.add_attribute("height", height) == 0 && s.num_attributes() == 1 &&
          s.attribute_name(0) == "height" && s.attribute_index("height") == 0 && s.attribute(0)[5] == height[5]);

    // (extension, keeps normals, keeps attributes); STL is checked apart.
    struct Format {
        const char* ext;
        bool normals, attributes;
    };
    for (const Format& f : {Format{"ply", true, true}, Format{"obj", true, false}, Format{"off", false, false},
                            Format{"vtk", true, true}}) {
        const std::string path = dir + "/cube." + f.ext;
        s.save(path);
        tessera::Surface r = tessera::Surface::load(path);
        const std::string what = std::string(f.ext) + " round trip";
        report(same_points(r, p) && r.faces() == cube_faces(), __LINE__, (what + ": positions, faces").c_str());
        bool normals_ok = f.normals ? (r.normals() != nullptr && r.normals()[3] == n[3] && r.normals()[6] == n[6])
                                    : r.normals() == nullptr;
        report(normals_ok, __LINE__, (what + ": normals").c_str());
        bool attr_ok = f.attributes ? (r.num_attributes() == 1 && r.attribute_name(0) == "height" &&
                                       r.attribute(0)[7] == height[7])
                                    : r.num_attributes() == 0;
        report(attr_ok, __LINE__, (what + ": attributes").c_str());
        const tessera::SurfaceTopology t = r.topology();
        report(t.closed && t.edge_manifold && t.oriented && t.euler_characteristic == 2, __LINE__,
               (what + ": closed, manifold, oriented, chi 2").c_str());
    }
    // STL: triangles of float corners, merged by equal coordinates.
    tessera::Surface unit = tessera::Surface::create(cube_points(), cube_faces());
    unit.save(dir + "/cube.stl");
    tessera::Surface r = tessera::Surface::load(dir + "/cube.stl");
    CHECK(r.num_vertices() == 8 && r.num_faces() == 12 && closed_unit_cube(r));
    s.save(dir + "/thirds.stl");
    tessera::Surface thirds = tessera::Surface::load(dir + "/thirds.stl");
    bool float_ok = thirds.num_vertices() == 8;
    for (size_t i = 0; float_ok && i < 8; ++i) {
        const std::array<double, 3> q = thirds.positions()[i];
        bool found = false;
        for (const auto& e : p) {
            found = found || (q[0] == static_cast<double>(static_cast<float>(e[0])) &&
                              q[1] == static_cast<double>(static_cast<float>(e[1])) &&
                              q[2] == static_cast<double>(static_cast<float>(e[2])));
        }
        float_ok = found;
    }
    CHECK(float_ok);
    const tessera::Bounds b = s.bounds();
    CHECK(b.min[0] == 0.1 && b.max[2] == 1.0 / 3.0 + 0.1);
    CHECK(std::fabs(s.area() - 6.0 / 9.0) < 1e-15 && std::fabs(s.volume() - 1.0 / 27.0) < 1e-15);
}

} // namespace

int main(int argc, char** argv) {
    const std::string dir = argc > 1 ? argv[1] : ".";
    std::printf("surface_wrapper: Tessera %s\n", tessera::version().c_str());
    cube();
    errors();
    files(dir);
    std::printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
