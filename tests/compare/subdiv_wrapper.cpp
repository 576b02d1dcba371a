// subdiv_wrapper: exercises the subdivision part of bindings/cpp/tessera.hpp
// (tessera::SubdivRefiner, subdivide_catmark, SubdivTags, SubdivOptions,
// tag_features): the creased cube of the demo (creases 1, 2.5, inf and a
// corner) refined to level 2 (level counts 8/6, 26/24, 98/96; the corner
// stays at (1, 1, 1) and the sharp edge's level-1 point is its midpoint,
// exactly; subdivide_catmark equals the refiner's interpolation bit for bit),
// feature tagging of the cube at 30 degrees (12 creases, 8 corners; the
// tagged cube subdivides to the quarter grid on its faces, exactly), RAII and
// moves, and exceptions carrying the C status and message. Loop: a
// tetrahedron centred on the origin refines to level 1 with its vertices at a
// quarter of their distance (v' = 7/16 v + 3/16 * sum of the others) and edge
// points at (a + b)/4; subdivide_loop equals SubdivRefiner::loop's
// interpolation bit for bit; Warren's weights; quads refused.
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

using P = std::array<double, 3>;

// The unit cube [0, 1]^3 as 6 outward quads; vertex x + 2y + 4z is at (x, y, z).
tessera::Surface cube() {
    std::vector<P> p;
    for (uint32_t i = 0; i < 8; i++) {
        p.push_back({double(i & 1u), double(i >> 1 & 1u), double(i >> 2 & 1u)});
    }
    return tessera::Surface::create(p, {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                        {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}});
}

tessera::SubdivTags creased() {
    tessera::SubdivTags t;
    t.crease(0, 1, 1.0f).crease(2, 3, 2.5f).crease(4, 5, TSR_SHARPNESS_INFINITE).corner(7, TSR_SHARPNESS_INFINITE);
    return t;
}

bool same(const P& a, const P& b) { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }

void creased_cube() {
    const tessera::Surface base = cube();
    tessera::SubdivRefiner r = tessera::SubdivRefiner::catmark(base, 2, creased());
    CHECK(r && r.max_level() == 2);
    CHECK(r.num_vertices(0) == 8 && r.num_faces(0) == 6);
    CHECK(r.num_vertices(1) == 26 && r.num_faces(1) == 24);
    CHECK(r.num_vertices(2) == 98 && r.num_faces(2) == 96);
    std::vector<double> flat;
    for (size_t v = 0; v < 8; v++) {
        flat.insert(flat.end(), base.positions()[v].begin(), base.positions()[v].end());
    }
    const std::vector<double> refined = r.interpolate(flat, 3);
    CHECK(refined.size() == 3 * 98);
    const tessera::Surface s = tessera::subdivide_catmark(base, 2, creased());
    CHECK(s.num_vertices() == 98 && s.num_faces() == 96);
    bool equal = true;
    for (size_t v = 0; v < 98; v++) {
        equal = equal && same(s.positions()[v], {refined[3 * v], refined[3 * v + 1], refined[3 * v + 2]});
    }
    CHECK(equal);
    CHECK(same(s.positions()[7], {1.0, 1.0, 1.0}));
    const tessera::Surface l1 = tessera::subdivide_catmark(base, 1, creased());
    // Base edge 4 is (4, 5), infinitely sharp: its point is the midpoint.
    CHECK(same(l1.positions()[8 + 6 + 4], {0.5, 0.0, 1.0}));
    CHECK(same(l1.positions()[8], {0.5, 0.5, 0.0}));
    // Edge-and-corner boundaries and the smooth triangle rule pass through.
    const tessera::Surface closed = tessera::subdivide_catmark(
        base, 1, creased(),
        tessera::SubdivOptions().with_boundary(TSR_BOUNDARY_EDGE_AND_CORNER).with_triangles(TSR_TRIANGLES_SMOOTH));
    CHECK(same(closed.positions()[20], l1.positions()[20]));
    // Chaikin creasing passes through: where semi-sharp creases of
    // sharpness 0.5 and 2 meet at a vertex, level 2 differs from uniform.
    const tessera::SubdivTags chain = tessera::SubdivTags().crease(0, 1, 2.0f).crease(1, 3, 0.5f);
    const tessera::Surface uniform2 = tessera::subdivide_catmark(base, 2, chain);
    const tessera::Surface chaikin2 =
        tessera::subdivide_catmark(base, 2, chain, tessera::SubdivOptions().with_creasing(TSR_CREASING_CHAIKIN));
    bool differ = false;
    for (size_t v = 0; v < uniform2.num_vertices(); ++v)
        differ = differ || !same(uniform2.positions()[v], chaikin2.positions()[v]);
    CHECK(chaikin2.num_vertices() == uniform2.num_vertices() && differ);

    tessera::SubdivRefiner moved = std::move(r);
    CHECK(!r && moved && moved.num_vertices(2) == 98);
    r = std::move(moved);
    CHECK(r && !moved);
    tsr_subdiv_refiner* raw = r.release();
    CHECK(!r && raw != nullptr);
    tsr_subdiv_refiner_free(raw);
}

void features() {
    const tessera::Surface base = cube();
    const tessera::SubdivTags tags = tessera::tag_features(base, 30.0);
    CHECK(tags.crease_sharpness.size() == 12 && tags.crease_vertices.size() == 24);
    CHECK(tags.corner_vertices.size() == 8 && tags.corner_vertices[7] == 7);
    CHECK(tags.crease_sharpness[0] == TSR_SHARPNESS_INFINITE);
    const tessera::Surface s = tessera::subdivide_catmark(base, 2, tags);
    bool grid = true;
    for (size_t v = 0; v < s.num_vertices(); v++) {
        const P& p = s.positions()[v];
        bool on_face = false;
        for (double x : p) {
            grid = grid && std::floor(4.0 * x) == 4.0 * x;
            on_face = on_face || x == 0.0 || x == 1.0;
        }
        grid = grid && on_face;
    }
    CHECK(grid);
    const tessera::SubdivTags none = tessera::tag_features(base, 90.0);
    CHECK(none.crease_vertices.empty() && none.corner_vertices.empty());
}

void errors() {
    const tessera::Surface base = cube();
    tessera::SubdivRefiner r = tessera::SubdivRefiner::catmark(base, 1);
    EXPECT_THROW(r.num_vertices(2), TSR_ERROR_INVALID_ARGUMENT, "level 2: refined to 1 levels");
    tessera::SubdivTags not_edge;
    not_edge.crease(0, 7, 1.0f);
    EXPECT_THROW(tessera::subdivide_catmark(base, 1, not_edge), TSR_ERROR_INVALID_ARGUMENT,
                 "crease (0, 7) is not an edge");
    tessera::SubdivTags hole;
    hole.hole(6);
    EXPECT_THROW(tessera::SubdivRefiner::catmark(base, 1, hole), TSR_ERROR_INVALID_ARGUMENT, "hole 6");
    EXPECT_THROW(tessera::subdivide_catmark(base, 1, {}, tessera::SubdivOptions().with_boundary(5)),
                 TSR_ERROR_INVALID_ARGUMENT, "options.boundary is 5");
    EXPECT_THROW(tessera::subdivide_catmark(base, 20), TSR_ERROR_INVALID_ARGUMENT, "more than 2^32 - 1");
    EXPECT_THROW(tessera::tag_features(base, 200.0), TSR_ERROR_INVALID_ARGUMENT, "expected a number in [0, 180]");
    EXPECT_THROW(tessera::tag_features(base, std::nan("")), TSR_ERROR_INVALID_ARGUMENT, "[0, 180]");
    // Checked in the wrapper before the C call.
    try {
        (void)r.interpolate({1.0, 2.0}, 3);
        CHECK(false);
    } catch (const tessera::Error& e) {
        CHECK(e.status() == TSR_ERROR_INVALID_ARGUMENT);
    }
    tessera::SubdivTags lopsided;
    lopsided.crease_vertices = {0, 1};
    try {
        (void)tessera::subdivide_catmark(base, 1, lopsided);
        CHECK(false);
    } catch (const tessera::Error& e) {
        CHECK(e.status() == TSR_ERROR_INVALID_ARGUMENT);
    }
}

// A regular tetrahedron centred on the origin.
tessera::Surface tetrahedron() {
    return tessera::Surface::create({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}},
                                    {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}});
}

void loop() {
    const tessera::Surface base = tetrahedron();
    tessera::SubdivRefiner r = tessera::SubdivRefiner::loop(base, 2);
    CHECK(r && r.max_level() == 2);
    CHECK(r.num_vertices(1) == 10 && r.num_faces(1) == 16);
    CHECK(r.num_vertices(2) == 34 && r.num_faces(2) == 64);
    std::vector<double> flat;
    for (size_t v = 0; v < 4; v++) {
        flat.insert(flat.end(), base.positions()[v].begin(), base.positions()[v].end());
    }
    const std::vector<double> refined = r.interpolate(flat, 3);
    const tessera::Surface s = tessera::subdivide_loop(base, 2);
    bool equal = s.num_vertices() == 34 && s.num_faces() == 64;
    for (size_t v = 0; equal && v < 34; v++) {
        equal = same(s.positions()[v], {refined[3 * v], refined[3 * v + 1], refined[3 * v + 2]});
    }
    CHECK(equal);
    const tessera::Surface l1 = tessera::subdivide_loop(base, 1);
    auto near = [](const P& a, const P& b) {
        return std::fabs(a[0] - b[0]) + std::fabs(a[1] - b[1]) + std::fabs(a[2] - b[2]) < 1e-15;
    };
    CHECK(near(l1.positions()[0], {0.25, 0.25, 0.25}));
    // Edge 0 is (0, 1): (a + b)/4.
    CHECK(near(l1.positions()[4], {0.5, 0.0, 0.0}));
    // Warren and Loop agree at valence 3.
    const tessera::Surface w =
        tessera::subdivide_loop(base, 1, {}, tessera::SubdivOptions().with_loop_weights(TSR_LOOP_WEIGHTS_WARREN));
    CHECK(near(w.positions()[0], l1.positions()[0]));
    EXPECT_THROW(tessera::subdivide_loop(cube(), 1), TSR_ERROR_INVALID_ARGUMENT, "needs triangles");
    EXPECT_THROW(tessera::SubdivRefiner::loop(base, 1, {}, tessera::SubdivOptions().with_loop_weights(9)),
                 TSR_ERROR_INVALID_ARGUMENT, "options.loop_weights is 9");
}

} // namespace

int main() {
    std::printf("subdiv_wrapper: Tessera %s\n", tessera::version().c_str());
    creased_cube();
    features();
    errors();
    loop();
    std::printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
