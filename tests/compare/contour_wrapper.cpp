// contour_wrapper: tessera::PolygonStack (C++ wrapper over tsr_polygon_stack):
// slices() and slice() agree, contours are copied out intact, save/load
// round-trips exactly, errors throw tessera::Error with the C status, and the
// handle moves.
//
//   contour_wrapper <scratch directory>
#include <tessera.hpp>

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
    return failures == 0 ? 0 : 1;
}
