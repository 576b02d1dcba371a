// Triangle meshes shared by the Loop comparison tests: an icosahedron, an
// open fan, a tetrahedron, a triangulated torus, a mesh with tags and
// options, and a helper matching two point sets order-independently.
#ifndef TESSERA_LOOP_MESHES_HPP
#define TESSERA_LOOP_MESHES_HPP

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace loop_meshes {

struct Tri {
    std::string name;
    std::vector<double> positions;  // 3 per vertex
    std::vector<int> indices;       // 3 per triangle
    void add(std::initializer_list<int> f) { indices.insert(indices.end(), f); }
    int num_vertices() const { return static_cast<int>(positions.size() / 3); }
    int num_faces() const { return static_cast<int>(indices.size() / 3); }
};

// A triangle mesh with OpenSubdiv tags and options, as the Loop
// comparisons give it to both libraries.
struct Mesh {
    Tri tri;
    std::vector<int> crease_pairs;
    std::vector<float> crease_sharpness;
    std::vector<int> corners;
    std::vector<float> corner_sharpness;
    std::vector<int> holes;
    bool edge_and_corner = false;
    bool chaikin = false;
    std::string label;
};

// `t` untagged, labelled with its name unless `label` is given.
inline Mesh plain(Tri t, std::string label = "") {
    Mesh m;
    m.label = label.empty() ? t.name : label;
    m.tri = std::move(t);
    return m;
}

// The regular icosahedron on the golden-ratio rectangles.
inline Tri icosahedron() {
    Tri m;
    m.name = "icosahedron";
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    const double v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                             {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (const auto& p : v) m.positions.insert(m.positions.end(), {p[0], p[1], p[2]});
    const int f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                          {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                          {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (const auto& t3 : f) m.add({t3[0], t3[1], t3[2]});
    return m;
}

// An open fan of five triangles around vertex 0 (a sixth gap), not flat.
inline Tri fan() {
    Tri m;
    m.name = "open fan";
    m.positions.insert(m.positions.end(), {0.0, 0.0, 0.3});
    for (int k = 0; k < 6; ++k) {
        const double a = 2.0 * M_PI * k / 6.0;
        m.positions.insert(m.positions.end(), {std::cos(a), std::sin(a), 0.1 * (k % 3)});
    }
    for (int k = 0; k < 5; ++k) m.add({0, 1 + k, 2 + k});
    return m;
}

inline Tri tetrahedron() {
    Tri m;
    m.name = "tetrahedron";
    m.positions = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
    m.add({0, 1, 2});
    m.add({0, 2, 3});
    m.add({0, 3, 1});
    m.add({1, 3, 2});
    return m;
}

// An nu x nv quad torus, each quad split along a diagonal.
inline Tri torus(int nu = 8, int nv = 6) {
    Tri m;
    m.name = "triangulated torus " + std::to_string(nu) + "x" + std::to_string(nv);
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const double u = 2.0 * M_PI * i / nu, v = 2.0 * M_PI * j / nv;
            m.positions.insert(m.positions.end(), {(2.0 + 0.7 * std::cos(v)) * std::cos(u),
                                                   (2.0 + 0.7 * std::cos(v)) * std::sin(u), 0.7 * std::sin(v)});
        }
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const int a = i + nu * j, b = (i + 1) % nu + nu * j, c = (i + 1) % nu + nu * ((j + 1) % nv),
                      d = i + nu * ((j + 1) % nv);
            m.add({a, b, c});
            m.add({a, c, d});
        }
    return m;
}

inline double diagonal(const std::vector<double>& p) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (size_t v = 0; v < p.size() / 3; ++v)
        for (int d = 0; d < 3; ++d) {
            lo[d] = std::min(lo[d], p[3 * v + d]);
            hi[d] = std::max(hi[d], p[3 * v + d]);
        }
    return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                     (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

// The largest distance from a point of `a` to its nearest point of `b` and
// back (a symmetric Hausdorff distance): both sets sorted by x, each search
// limited to the window of x within the current best distance.
inline double match_distance(const std::vector<double>& a, const std::vector<double>& b) {
    auto one_way = [](const std::vector<double>& p, const std::vector<double>& q) {
        std::vector<size_t> order(q.size() / 3);
        for (size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return q[3 * x] < q[3 * y]; });
        std::vector<double> xs(order.size());
        for (size_t i = 0; i < order.size(); ++i) xs[i] = q[3 * order[i]];
        double worst = 0.0;
        for (size_t i = 0; i < p.size() / 3; ++i) {
            const double* x = &p[3 * i];
            const size_t start = static_cast<size_t>(std::lower_bound(xs.begin(), xs.end(), x[0]) - xs.begin());
            double best = 1e300;
            auto visit = [&](size_t k) {
                const double* y = &q[3 * order[k]];
                const double d = std::sqrt((x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) +
                                           (x[2] - y[2]) * (x[2] - y[2]));
                best = std::min(best, d);
            };
            for (size_t k = start; k < xs.size() && xs[k] - x[0] <= best; ++k) visit(k);
            for (size_t k = start; k-- > 0 && x[0] - xs[k] <= best;) visit(k);
            worst = std::max(worst, best);
        }
        return worst;
    };
    return std::max(one_way(a, b), one_way(b, a));
}

}  // namespace loop_meshes

#endif  // TESSERA_LOOP_MESHES_HPP
