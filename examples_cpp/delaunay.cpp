// delaunay: Delaunay tetrahedralization through the C++ wrapper. Tetrahedralizes
// N pseudo-random points in the unit cube (argv[1], default 400) plus a copy
// of point 17 and checks that
//   * the duplicate is reported as (N, 17) and no tet uses it;
//   * every tet is positively oriented (det[x1-x0, x2-x0, x3-x0] > 0);
//   * the hull is a closed surface (V - E + F = 2) and the tets fill it: the
//     sum of tet volumes equals the volume enclosed by the boundary triangles
//     (divergence theorem, V = 1/6 sum a.(b x c)) to 1e-12 relative;
//   * coplanar points throw tessera::Error with TSR_ERROR_DEGENERATE.
// With fewer than 4 points (argv[1] < 4) the library's error propagates and the
// program exits 1 (a ctest checks the message).
#include <tessera.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <set>
#include <string>

namespace {

// xorshift64: the same points on every platform.
struct Rng {
    uint64_t s = 0x2545F4914F6CDD1Dull;
    double next() {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        return static_cast<double>(s >> 11) / 9007199254740992.0; // 2^53
    }
};

using P = std::array<double, 3>;

double det(const P& a, const P& b, const P& c, const P& d) {
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0]);
}

int fail(const std::string& what) {
    std::cerr << "delaunay: " << what << "\n";
    return 1;
}

} // namespace

int main(int argc, char** argv) {
    try {
        const size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 400;
        Rng rng;
        std::vector<P> points(n);
        for (auto& p : points) {
            p = {rng.next(), rng.next(), rng.next()};
        }
        if (n < 4) { // error path: the exception reaches the handler below
            tessera::TetMesh::delaunay(points);
            return fail("expected an error for fewer than 4 points");
        }
        points.push_back(points[17]);
        const tessera::TetMesh mesh = tessera::TetMesh::delaunay(points);
        const size_t nt = mesh.num_tets();
        const auto hull = mesh.boundary_triangles();
        std::cout << points.size() << " points, " << nt << " tets, " << hull.size()
                  << " hull triangles\n";
        if (mesh.num_points() != points.size()) {
            return fail("the mesh must keep every input point");
        }

        const auto dups = mesh.duplicates();
        if (dups.size() != 1 || dups[0][0] != n || dups[0][1] != 17) {
            return fail("expected exactly the duplicate (" + std::to_string(n) + ", 17)");
        }
        std::cout << "duplicate " << dups[0][0] << " = " << dups[0][1] << "\n";

        // Orientation and total volume; every distinct point is a vertex.
        const auto* p = mesh.points();
        const auto* tets = mesh.tets();
        double volume = 0;
        std::set<uint32_t> used;
        for (size_t t = 0; t < nt; t++) {
            const auto& v = tets[t];
            const double d = det(p[v[0]], p[v[1]], p[v[2]], p[v[3]]);
            if (!(d > 0)) {
                return fail("tet " + std::to_string(t) + " is not positively oriented");
            }
            volume += d / 6;
            used.insert(v.begin(), v.end());
        }
        if (used.size() != n || used.count(static_cast<uint32_t>(n)) != 0) {
            return fail("every distinct point must be a vertex, the duplicate none");
        }

        // The hull: a closed genus-0 surface (V - E + F = 2 with E = 3F/2)
        // enclosing the same volume. Both sums add thousands of double terms
        // of size <= 1 in different orders: they differ by ~1e-14, far below
        // the 1e-12 tolerance, while a missing or doubled tet would change
        // the volume by ~1e-4.
        std::set<uint32_t> hull_vertices;
        double enclosed = 0;
        const P c = {0.5, 0.5, 0.5}; // origin near the centre: smaller terms
        for (const auto& f : hull) {
            hull_vertices.insert(f.begin(), f.end());
            enclosed += det(c, p[f[0]], p[f[1]], p[f[2]]) / 6;
        }
        const long euler = static_cast<long>(hull_vertices.size()) -
                           static_cast<long>(3 * hull.size() / 2) +
                           static_cast<long>(hull.size());
        const double rel = std::fabs(volume - enclosed) / enclosed;
        std::cout << "volume " << volume << ", enclosed by the hull " << enclosed
                  << ", relative difference " << rel << ", hull Euler characteristic " << euler
                  << "\n";
        if (hull.size() % 2 != 0 || euler != 2) {
            return fail("the hull is not a closed surface of genus 0");
        }
        if (!(rel <= 1e-12) || !(volume > 0.5 && volume < 1)) {
            return fail("the tets do not fill the convex hull");
        }
        const double reported = mesh.quality_stats().total_volume;
        if (!(std::fabs(reported - volume) <= 1e-12 * volume)) {
            return fail("quality_stats().total_volume disagrees");
        }

        // Coplanar points: no tetrahedralization.
        std::vector<P> flat;
        for (int i = 0; i < 50; i++) {
            const double x = rng.next(), y = rng.next();
            flat.push_back({x, y, 0.25});
        }
        try {
            tessera::TetMesh::delaunay(flat);
            return fail("expected TSR_ERROR_DEGENERATE for coplanar points");
        } catch (const tessera::Error& e) {
            std::cout << "expected error: " << e.status_name() << ": " << e.what() << "\n";
            if (e.status() != TSR_ERROR_DEGENERATE ||
                std::string(e.what()).find("coplanar") == std::string::npos) {
                return fail("wrong error for coplanar points");
            }
        }
        // A mesh not made by delaunay() has no duplicates.
        if (!tessera::TetMesh::create({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 2, 3}})
                 .duplicates()
                 .empty()) {
            return fail("a created mesh reports duplicates");
        }
        return 0;
    } catch (const tessera::Error& e) {
        std::cerr << "delaunay: " << e.status_name() << ": " << e.what() << "\n";
        return 1;
    }
}
