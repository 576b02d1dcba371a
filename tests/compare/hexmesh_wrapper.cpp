// hexmesh_wrapper: exercises tessera::HexMesh, HexTags and MlcsOptions of
// bindings/cpp/tessera.hpp on a 2x2x2 block of unit cells: counts 27/8 and the
// grid-order vertex numbering; the plain split (smooth off) is exactly the
// 4x4x4 block of half cells; MLCS with a 60 degree feature angle keeps the
// 8 box corners bit for bit and every boundary vertex exactly on its box face
// (averages of equal coordinates are exact); a linear attribute stays the same
// linear function of the positions (affine invariance, to 1e-12: sums of
// values of size 10 in double); tags turn the centre into a corner; the
// boundary has 24 quads on 26 vertices; RAII and moves; exceptions carry
// the C status and message (an inverted hex, 12 levels of a 10^3 block);
// files: VTK round trip bit for bit, OBJ boundary, tags files, missing files.
#include <tessera.hpp>

#include "wrapper_checks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace {

using P = std::array<double, 3>;

bool on_box_face(const P& p, double lo, double hi) {
    return std::any_of(p.begin(), p.end(), [&](double c) { return c == lo || c == hi; });
}

void test_block() {
    const tessera::HexMesh block = tessera::HexMesh::block(2, 2, 2);
    CHECK(block.num_vertices() == 27 && block.num_hexes() == 8);
    const auto pos = block.positions();
    CHECK(pos.size() == 27 && pos[26] == (P{2, 2, 2}) && pos[5] == (P{2, 1, 0}));
    const auto hexes = block.hexes();
    CHECK(hexes.size() == 8 && hexes[0] == (std::array<uint32_t, 8>{0, 1, 4, 3, 9, 10, 13, 12}));
    CHECK(block.min_jacobian() == 1.0);

    const tessera::Surface boundary = block.boundary();
    CHECK(boundary.num_faces() == 24 && boundary.num_vertices() == 26);
    const auto bv = block.boundary_vertices();
    CHECK(bv.size() == 26 && std::find(bv.begin(), bv.end(), 13u) == bv.end());

    // Plain split: exactly the block of half cells, as a set of points.
    const tessera::HexMesh split = block.subdivide(1, tessera::HexTags(), tessera::MlcsOptions().with_smooth(false));
    CHECK(split.num_vertices() == 125 && split.num_hexes() == 64);
    std::set<P> got, want;
    for (const P& p : split.positions()) {
        got.insert(p);
    }
    for (int k = 0; k <= 4; k++) {
        for (int j = 0; j <= 4; j++) {
            for (int i = 0; i <= 4; i++) {
                want.insert({0.5 * i, 0.5 * j, 0.5 * k});
            }
        }
    }
    CHECK(got == want);
    CHECK(split.min_jacobian() == 0.125);
}

void test_mlcs() {
    tessera::HexMesh block = tessera::HexMesh::block(2, 2, 2);
    std::vector<double> f;
    for (const P& p : block.positions()) {
        f.push_back(p[0] + 2 * p[1] + 3 * p[2]);
    }
    CHECK(block.add_attribute("f", f) == 0);
    const auto options = tessera::MlcsOptions().with_feature_angle(60.0);
    const auto dims = block.vertex_dimensions(tessera::HexTags(), options);
    CHECK(dims.size() == 27 && dims[0] == 0 && dims[1] == 1 && dims[4] == 2 && dims[13] == 3);
    const auto tagged = block.vertex_dimensions(tessera::HexTags().corner(13), options);
    CHECK(tagged[13] == 0);

    const tessera::HexMesh fine = block.subdivide(2, tessera::HexTags(), options);
    CHECK(fine.num_hexes() == 512 && fine.num_vertices() == 729);
    CHECK(fine.min_jacobian() > 0.0);
    const auto pos = fine.positions();
    const auto base = block.positions();
    bool corners_kept = true;
    for (uint32_t v = 0; v < 27; v++) {
        if (dims[v] == 0) {
            corners_kept = corners_kept && pos[v] == base[v];
        }
    }
    CHECK(corners_kept);
    bool on_faces = true;
    for (uint32_t v : fine.boundary_vertices()) {
        on_faces = on_faces && on_box_face(pos[v], 0.0, 2.0);
    }
    CHECK(on_faces);

    CHECK(fine.num_attributes() == 1 && fine.attribute_name(0) == "f" && fine.attribute_index("f") == 0);
    const auto g = fine.attribute(0);
    double worst = 0.0;
    for (size_t v = 0; v < pos.size(); v++) {
        worst = std::max(worst, std::fabs(g[v] - (pos[v][0] + 2 * pos[v][1] + 3 * pos[v][2])));
    }
    std::printf("linear attribute after 2 MLCS levels: max deviation %.3g\n", worst);
    CHECK(worst <= 1e-12);
}

void test_raii_and_errors() {
    tessera::HexMesh a = tessera::HexMesh::ring(5, 2);
    CHECK(a && a.num_hexes() == 10 && a.num_vertices() == 33);
    tessera::HexMesh b = std::move(a);
    CHECK(!a && b);
    tessera::HexMesh c;
    c = std::move(b);
    CHECK(!b && c.num_hexes() == 10);
    tsr_hexmesh* raw = c.release();
    CHECK(!c && raw != nullptr);
    tsr_hexmesh_free(raw);
    CHECK(tessera::HexMesh::l_block(4, 2, 2).num_hexes() == 24);

    std::vector<P> p;
    for (uint32_t i = 0; i < 8; i++) {
        const uint32_t x = (i & 1u) ^ (i >> 1 & 1u);
        p.push_back({double(x), double(i >> 1 & 1u), double(i >> 2 & 1u)});
    }
    CHECK(tessera::HexMesh::create(p, {{0, 1, 2, 3, 4, 5, 6, 7}}).min_jacobian() == 1.0);
    EXPECT_THROW(tessera::HexMesh::create(p, {{4, 5, 6, 7, 0, 1, 2, 3}}), TSR_ERROR_DEGENERATE, "inverted");
    const tessera::HexMesh big = tessera::HexMesh::block(10, 10, 10);
    EXPECT_THROW(big.subdivide(12), TSR_ERROR_OUT_OF_MEMORY, "32-bit");
    EXPECT_THROW(big.subdivide(1, tessera::HexTags().edge(0, 12)), TSR_ERROR_INVALID_ARGUMENT,
                 "is not an edge");
    EXPECT_THROW(tessera::HexMesh::ring(2, 1), TSR_ERROR_INVALID_ARGUMENT, "sectors");
}

// Files: the VTK round trip is bit for bit (positions, hexes, attribute);
// a tags file read back gives its records; a missing file is TSR_ERROR_IO.
void test_files(const std::string& dir) {
    tessera::HexMesh ring = tessera::HexMesh::ring(5, 1);
    std::vector<double> z;
    for (const P& p : ring.positions()) {
        z.push_back(p[2] / 3.0);
    }
    ring.add_attribute("z", z);
    const tessera::HexMesh fine = ring.subdivide(1);
    fine.save_vtk(dir + "/ring.vtk");
    fine.save_boundary_obj(dir + "/ring_boundary.obj");
    const tessera::HexMesh back = tessera::HexMesh::load_vtk(dir + "/ring.vtk");
    CHECK(back.positions() == fine.positions() && back.hexes() == fine.hexes());
    CHECK(back.num_attributes() == 1 && back.attribute(0) == fine.attribute(0));
    {
        std::FILE* f = std::fopen((dir + "/tags.txt").c_str(), "w");
        std::fputs("# axis\nedge 0 11\ncorner 0\nface 0 1 2 3\n", f);
        std::fclose(f);
    }
    const tessera::HexTags tags = tessera::HexTags::load(dir + "/tags.txt");
    CHECK(tags.corners == std::vector<uint32_t>{0} && tags.edges.size() == 1 && tags.edges[0][1] == 11 &&
          tags.faces.size() == 1 && tags.faces[0][3] == 3);
    const auto dims = ring.vertex_dimensions(tags);
    CHECK(dims[0] == 0 && dims[11] == 0);
    EXPECT_THROW(tessera::HexMesh::load_vtk(dir + "/missing.vtk"), TSR_ERROR_IO, "missing.vtk");
    EXPECT_THROW(tessera::HexTags::load(dir + "/missing.txt"), TSR_ERROR_IO, "missing.txt");
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: hexmesh_wrapper <scratch directory>\n");
        return 2;
    }
    test_block();
    test_mlcs();
    test_raii_and_errors();
    test_files(argv[1]);
    std::printf("%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
