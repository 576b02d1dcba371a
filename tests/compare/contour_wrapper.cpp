// contour_wrapper: tessera::PolygonStack (C++ wrapper over tsr_polygon_stack):
// slices() and slice() agree, contours are copied out intact, save/load
// round-trips exactly, errors throw tessera::Error with the C status, and the
// handle moves.
//
//   contour_wrapper <scratch directory>
#include <tessera.hpp>

#include <cmath>

#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace {
int failures = 0;

void expect(bool ok, const char* what) {
    std::printf("[%s] %s\n", ok ? "ok" : "FAIL", what);
    if (!ok) {
        ++failures;
    }
}

bool same(const tessera::PolygonStack& a, const tessera::PolygonStack& b) {
    if (a.axis() != b.axis() || a.num_slices() != b.num_slices()) return false;
    for (size_t s = 0; s < a.num_slices(); ++s) {
        if (a.position(s) != b.position(s)) return false;
        const std::vector<tessera::Contour> ca = a.contours(s), cb = b.contours(s);
        if (ca.size() != cb.size()) return false;
        for (size_t c = 0; c < ca.size(); ++c) {
            if (ca[c].closed != cb[c].closed || ca[c].points != cb[c].points) return false;
        }
    }
    return true;
}

template <class F> tsr_status status_of(F&& f) {
    try {
        f();
    } catch (const tessera::Error& e) {
        return e.status();
    }
    return TSR_OK;
}
} // namespace

int main(int argc, char** argv) {
    const std::string dir = argc > 1 ? argv[1] : ".";
    const tessera::Grid g = tessera::Grid::marschner_lobb(25);
    const tessera::PolygonStack all = tessera::PolygonStack::slices(g, 0, 0.5);
    expect(all.axis() == 0 && all.num_slices() == 25, "slices(): axis 0, 25 slices");
    const std::array<size_t, 3> counts = all.counts();
    expect(counts[0] + counts[1] > 0 && counts[2] > 0, "slices(): contours and points");
    bool agree = true;
    size_t total = 0;
    for (size_t s = 0; s < all.num_slices(); ++s) {
        const tessera::PolygonStack one = tessera::PolygonStack::slice(g, 0, s, 0.5);
        agree = agree && one.num_slices() == 1 && one.position(0) == all.position(s) &&
                one.num_contours(0) == all.num_contours(s);
        for (const tessera::Contour& c : one.contours(0)) {
            total += c.points.size();
        }
    }
    expect(agree && total == counts[2], "slice(i) equals slice i of slices()");

    const std::string path = dir + "/wrapper_stack.txt";
    all.save(path);
    const tessera::PolygonStack back = tessera::PolygonStack::load(path);
    expect(same(all, back), "save/load round trip is exact");

    expect(status_of([&] { tessera::PolygonStack::slices(g, 3, 0.5); }) == TSR_ERROR_INVALID_ARGUMENT,
           "axis 3 throws TSR_ERROR_INVALID_ARGUMENT");
    expect(status_of([&] { tessera::PolygonStack::slice(g, 2, 25, 0.5); }) == TSR_ERROR_INVALID_ARGUMENT,
           "index 25 throws TSR_ERROR_INVALID_ARGUMENT");
    expect(status_of([&] { all.contour(99, 0); }) == TSR_ERROR_INVALID_ARGUMENT,
           "slice 99 throws TSR_ERROR_INVALID_ARGUMENT");
    expect(status_of([&] { tessera::PolygonStack::load(dir + "/missing.txt"); }) == TSR_ERROR_IO,
           "missing file throws TSR_ERROR_IO");

    tessera::PolygonStack moved = tessera::PolygonStack::slices(g, 2, 0.5);
    tessera::PolygonStack target(std::move(moved));
    expect(!moved && target && target.num_slices() == 25, "move construction transfers the handle");
    expect(status_of([&] { moved.axis(); }) == TSR_ERROR_NULL_ARGUMENT,
           "a moved-from stack throws TSR_ERROR_NULL_ARGUMENT");

    // Tiling a label volume: a u8 ball of label 3 (radius 6 about the centre
    // of a 16³ volume) gives one disc per slice it crosses, tiled into a
    // closed, outward surface whose volume is near the ball's.
    std::vector<uint8_t> labels(16 * 16 * 16, 0);
    for (size_t k = 0; k < 16; ++k)
        for (size_t j = 0; j < 16; ++j)
            for (size_t i = 0; i < 16; ++i) {
                const double x = static_cast<double>(i) - 7.5, y = static_cast<double>(j) - 7.5,
                             z = static_cast<double>(k) - 7.5;
                if (x * x + y * y + z * z <= 36.0) labels[i + 16 * (j + 16 * k)] = 3;
            }
    const tessera::Grid lg = tessera::Grid::create({16, 16, 16}, {0, 0, 0}, {1, 1, 1}, labels);
    const tessera::PolygonStack discs = tessera::PolygonStack::from_label(lg, 3.0, 2);
    const tessera::Surface ball = tessera::tile(discs);
    const tessera::SurfaceTopology t = ball.topology();
    expect(t.closed && t.oriented && t.euler_characteristic == 2, "tile: closed, oriented sphere");
    const double v = ball.volume(), exact = 4.0 / 3.0 * 3.141592653589793 * 216.0;
    expect(v > 0.7 * exact && v < 1.1 * exact, "tile: volume near the ball's");
    const tsr_tile_checks c = tessera::check_tiling(ball, discs);
    expect(c.passed && c.self_intersections == 0 && c.missing_contour_edges == 0 &&
               c.triangles == ball.num_faces(),
           "check_tiling: the tiled ball passes every check");
    const tessera::TetMesh ball_tets = tessera::tile_tets(discs, ball);
    const tsr_tile_tet_checks tc = tessera::check_tile_tets(ball, ball_tets);
    expect(tc.passed == 1 && tc.boundary_is_surface == 1 && tc.inverted == 0 &&
               ball_tets.num_points() == ball.num_vertices() + tc.steiner_points &&
               std::fabs(tc.volume - v) <= 1e-9 * v,
           "tile_tets: the ball's tets are bounded by its surface and have its volume");
    expect(status_of([&] { tessera::PolygonStack::from_label(lg, 4.0, 2); }) == TSR_ERROR_INVALID_ARGUMENT,
           "an absent label throws TSR_ERROR_INVALID_ARGUMENT");
    // The Marschner–Lobb slices have open contours: refused with a status.
    expect(status_of([&] { tessera::tile(all); }) == TSR_ERROR_INVALID_ARGUMENT,
           "open contours throw TSR_ERROR_INVALID_ARGUMENT");
    tessera::TileOptions bad;
    bad.orientation = 7;
    expect(status_of([&] { tessera::tile(discs, bad); }) == TSR_ERROR_INVALID_ARGUMENT,
           "orientation 7 throws TSR_ERROR_INVALID_ARGUMENT");
    // A stack from arrays: a unit square on z = 0 and z = 1, a box.
    const tessera::PolygonStack squares = tessera::PolygonStack::create(
        2, {0.0, 1.0}, {0, 1, 2}, {0, 4, 8}, {0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 0, 1, 1, 0, 1});
    expect(tessera::tile(squares).volume() == 1.0, "PolygonStack::create: two squares tile into a unit box");
    expect(status_of([&] { tessera::PolygonStack::create(2, {0.0}, {0, 1}, {0, 4}, {0, 0, 1, 0}); }) ==
               TSR_ERROR_INVALID_ARGUMENT,
           "PolygonStack::create: too few points throw TSR_ERROR_INVALID_ARGUMENT");
    expect(status_of([&] { tessera::PolygonStack::from_rtstruct("/nonexistent/rs.dcm", "patient"); }) ==
               TSR_ERROR_IO,
           "PolygonStack::from_rtstruct: a missing file throws TSR_ERROR_IO");
    return failures == 0 ? 0 : 1;
}
