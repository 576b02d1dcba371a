// The C++ wrapper's curve and butterfly functions: tessera::subdivide_curve
// (count query + fill), tessera::bspline_limit, tessera::subdivide_butterfly
// returning a tessera::Surface, and tessera::Error on bad input.
#include <tessera.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace {

int failures = 0;

void expect(bool ok, const char* what) {
    std::printf("  [%s] %s\n", ok ? "ok" : "FAIL", what);
    failures += ok ? 0 : 1;
}

}  // namespace

int main() {
    // Samples of a cubic on a uniform parameter stay on it under the 4-point scheme.
    auto f = [](double t) { return 0.5 * t * t * t - t * t + 2.0; };
    std::vector<double> pts;
    for (int i = 0; i < 6; ++i) {
        pts.push_back(static_cast<double>(i));
        pts.push_back(f(static_cast<double>(i)));
    }
    const auto r = tessera::subdivide_curve(pts, 2, false, tessera::CurveScheme::four_point, 3);
    bool on_cubic = r.size() == size_t{82};
    for (size_t i = 0; on_cubic && i < r.size() / 2; ++i) {
        on_cubic = std::fabs(r[2 * i] - static_cast<double>(i) / 8.0) < 1e-14 && std::fabs(r[2 * i + 1] - f(r[2 * i])) < 1e-13;
    }
    expect(on_cubic, "4-point: 41 points on the cubic");

    const std::vector<double> square = {0, 0, 6, 0, 6, 6, 0, 6};
    const auto b = tessera::subdivide_curve(square, 2, true, tessera::CurveScheme::bspline, 1);
    expect(b.size() == 16 && b[0] == 0.75 && b[1] == 0.75 && b[2] == 3.0 && b[3] == 0.0,
           "B-spline: (1, 6, 1)/8 corners, midpoints");
    const auto l = tessera::bspline_limit(square, 2, true);
    expect(l.size() == 8 && l[0] == 1.0 && l[1] == 1.0, "B-spline limit (1, 4, 1)/6");

    try {
        tessera::subdivide_curve(square, 2, true, tessera::CurveScheme::four_point, 1, 0.5);
        expect(false, "tension 0.5 throws");
    } catch (const tessera::Error& e) {
        expect(e.status() == TSR_ERROR_INVALID_ARGUMENT && std::string(e.what()).find("tension") != std::string::npos,
               "tension 0.5 throws tessera::Error naming the tension");
    }

    // The octahedron: 6 + 12 vertices, 32 triangles; old vertices unchanged.
    const std::vector<std::array<double, 3>> p = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const std::vector<std::array<uint32_t, 3>> t = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                                    {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    const tessera::Surface s = tessera::subdivide_butterfly(p, t, 1);
    const std::array<double, 3>* q = s.positions();
    expect(s.num_vertices() == 18 && s.num_faces() == 32, "butterfly octahedron: 18 vertices, 32 triangles");
    expect(q[0][0] == 1.0 && q[0][1] == 0.0 && q[0][2] == 0.0, "butterfly keeps the old vertices");
    try {
        tessera::subdivide_butterfly(p, {{0, 2, 4}, {0, 2, 5}}, 1);
        expect(false, "inconsistent orientation throws");
    } catch (const tessera::Error& e) {
        expect(e.status() == TSR_ERROR_INVALID_ARGUMENT, "inconsistent orientation throws tessera::Error");
    }
    std::printf("%d failures\n", failures);
    return failures ? 1 : 0;
}
