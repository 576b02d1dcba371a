// tsr_subdivide_butterfly against vtkButterflySubdivisionFilter (VTK 9.1).
//
// Both number the new vertices the same way (old vertices, then one per edge
// in the order edges are first met, triangle by triangle through edges
// (c, a), (a, b), (b, c)) and make the same four children per triangle, so
// vertices and triangles are compared index by index.
//
// 1. Closed meshes -- a triangulated torus (every vertex of valence 6), the
//    icosahedron (valence 5), the octahedron (4), the tetrahedron (3):
//    VTK implements the same rules for interior edges (the 8-point stencil
//    between regular vertices, Zorin's K = 3, 4, >= 5 stencils at
//    extraordinary ones, the average when both ends are extraordinary), so
//    levels 1-3 agree to VTK's float output: within 1e-6 of the bounding-box
//    diagonal, identical triangles.
// 2. An open regular grid: boundary edges (the 4-point rule in both) and
//    edges whose 8-point stencil has all its wings agree to float precision;
//    where a wing is missing at the boundary, Tessera reflects it
//    (a + c - b) and VTK substitutes the opposite vertex of the other
//    triangle. The test recomputes both rules from the mesh and checks each
//    library against its own rule (docs/butterfly.md).
#include "compare_common.hpp"

#include <vtkButterflySubdivisionFilter.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <map>
#include <string>
#include <utility>

namespace {

using Vec3 = std::array<double, 3>;
using Tri = std::array<uint32_t, 3>;

struct Mesh {
    std::vector<Vec3> p;
    std::vector<Tri> t;
};

Mesh torus(uint32_t n, uint32_t m) {
    Mesh out;
    const double pi = 3.14159265358979323846;
    for (uint32_t i = 0; i < n; ++i) {
        for (uint32_t j = 0; j < m; ++j) {
            const double u = 2 * pi * i / n, v = 2 * pi * j / m;
            out.p.push_back({(2.0 + 0.7 * std::cos(v)) * std::cos(u), (2.0 + 0.7 * std::cos(v)) * std::sin(u),
                             0.7 * std::sin(v)});
        }
    }
    auto id = [&](uint32_t i, uint32_t j) { return (i % n) * m + j % m; };
    for (uint32_t i = 0; i < n; ++i) {
        for (uint32_t j = 0; j < m; ++j) {
            out.t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            out.t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    }
    return out;
}

Mesh icosahedron() {
    const double g = (1.0 + std::sqrt(5.0)) / 2.0;
    return {{{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
             {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}},
            {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
             {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}}};
}

Mesh octahedron() {
    return {{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
            {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}}};
}

Mesh tetrahedron() {
    return {{{0, 0, 0}, {1, 0.1, 0}, {0.2, 1, 0}, {0.1, 0.3, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
}

// (n+1)^2 vertices at (i, j, z(i, j)), quads split along (i, j)-(i+1, j+1).
Mesh grid(uint32_t n) {
    Mesh out;
    for (uint32_t j = 0; j <= n; ++j) {
        for (uint32_t i = 0; i <= n; ++i) {
            out.p.push_back({double(i), double(j), std::sin(0.7 * i) * std::cos(0.4 * j)});
        }
    }
    auto id = [&](uint32_t i, uint32_t j) { return j * (n + 1) + i; };
    for (uint32_t j = 0; j < n; ++j) {
        for (uint32_t i = 0; i < n; ++i) {
            out.t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            out.t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    }
    return out;
}

Mesh run_vtk(const Mesh& in, int levels) {
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    for (const auto& q : in.p) {
        pts->InsertNextPoint(q.data());
    }
    vtkNew<vtkCellArray> polys;
    for (const auto& t : in.t) {
        const vtkIdType ids[3] = {t[0], t[1], t[2]};
        polys->InsertNextCell(3, ids);
    }
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetPolys(polys);
    vtkNew<vtkButterflySubdivisionFilter> f;
    f->SetInputData(pd);
    f->SetNumberOfSubdivisions(levels);
    f->Update();
    vtkPolyData* o = f->GetOutput();
    Mesh out;
    for (vtkIdType i = 0; i < o->GetNumberOfPoints(); ++i) {
        Vec3 q;
        o->GetPoint(i, q.data());
        out.p.push_back(q);
    }
    vtkIdType n;
    const vtkIdType* ids;
    vtkCellArray* cells = o->GetPolys();
    for (cells->InitTraversal(); cells->GetNextCell(n, ids);) {
        out.t.push_back({uint32_t(ids[0]), uint32_t(ids[1]), uint32_t(ids[2])});
    }
    return out;
}

Mesh run_tessera(const Mesh& in, uint32_t levels) {
    tsr_surface* s = nullptr;
    check_status(tsr_subdivide_butterfly(in.p.front().data(), in.p.size(), in.t.front().data(), in.t.size(),
                                         levels, &s),
                 "tsr_subdivide_butterfly");
    size_t nv = 0, nf = 0;
    const double* p = nullptr;
    const uint32_t* idx = nullptr;
    check_status(tsr_surface_counts(s, &nv, &nf, nullptr), "tsr_surface_counts");
    check_status(tsr_surface_arrays(s, &p, nullptr, &idx, nullptr), "tsr_surface_arrays");
    Mesh out;
    for (size_t i = 0; i < nv; ++i) {
        out.p.push_back({p[3 * i], p[3 * i + 1], p[3 * i + 2]});
    }
    for (size_t f = 0; f < nf; ++f) {
        out.t.push_back({idx[3 * f], idx[3 * f + 1], idx[3 * f + 2]});
    }
    tsr_surface_free(s);
    return out;
}

double diagonal(const Mesh& m) {
    Vec3 lo = m.p[0], hi = m.p[0];
    for (const auto& q : m.p) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], q[k]);
            hi[k] = std::max(hi[k], q[k]);
        }
    }
    return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                     (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

double dist(const Vec3& a, const Vec3& b) {
    return std::max({std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1]), std::fabs(a[2] - b[2])});
}

void compare_closed(const char* name, const Mesh& m) {
    const double diag = diagonal(m);
    for (uint32_t levels = 1; levels <= 3; ++levels) {
        const Mesh v = run_vtk(m, int(levels)), t = run_tessera(m, levels);
        double worst = 0.0;
        bool same_size = v.p.size() == t.p.size();
        for (size_t i = 0; same_size && i < v.p.size(); ++i) {
            worst = std::max(worst, dist(v.p[i], t.p[i]));
        }
        std::printf("%s level %u: %zu vertices, %zu triangles, max |VTK - Tessera| = %.3g of the diagonal\n",
                    name, levels, t.p.size(), t.t.size(), worst / diag);
        const std::string what = std::string(name) + " level " + std::to_string(levels);
        expect(same_size, (what + ": same vertex count").c_str());
        expect(v.t == t.t, (what + ": identical triangles").c_str());
        expect(worst <= 1e-6 * diag, (what + ": positions within 1e-6 of the diagonal").c_str());
    }
}

// The level-1 comparison on an open mesh: each new vertex is checked
// against the rule its library applies (see the file comment).
void compare_open(const Mesh& m) {
    const double diag = diagonal(m);
    const Mesh v = run_vtk(m, 1), t = run_tessera(m, 1);
    expect(v.p.size() == t.p.size() && v.t == t.t, "grid: same vertices and triangles");
    if (v.p.size() != t.p.size() || v.t != t.t) {
        return;
    }
    // Edge -> triangles using it, in triangle order.
    std::map<std::pair<uint32_t, uint32_t>, std::vector<size_t>> faces;
    auto key = [](uint32_t a, uint32_t b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
    for (size_t f = 0; f < m.t.size(); ++f) {
        for (int k = 0; k < 3; ++k) {
            faces[key(m.t[f][k], m.t[f][(k + 1) % 3])].push_back(f);
        }
    }
    auto third = [&](size_t f, uint32_t a, uint32_t b) {
        for (uint32_t x : m.t[f]) {
            if (x != a && x != b) {
                return x;
            }
        }
        return a;
    };
    // The wing across (a, c) away from face f, or -1.
    auto wing = [&](size_t f, uint32_t a, uint32_t c) -> long {
        for (size_t g : faces[key(a, c)]) {
            if (g != f) {
                return long(third(g, a, c));
            }
        }
        return -1;
    };
    size_t agree = 0, own_rule = 0, differ = 0, n_wingless = 0;
    double worst_same = 0.0, worst_rule = 0.0, worst_diff = 0.0;
    const size_t nv = m.p.size();
    for (size_t f = 0; f < m.t.size(); ++f) {
        const Tri& tri = m.t[f];
        // Child 4f is (a, m_ab, m_ca): the new vertices of edges (a, b) and (c, a).
        const uint32_t mids[3] = {t.t[4 * f][2], t.t[4 * f][1], t.t[4 * f + 1][2]};
        const uint32_t ends[3][2] = {{tri[2], tri[0]}, {tri[0], tri[1]}, {tri[1], tri[2]}};
        for (int k = 0; k < 3; ++k) {
            const uint32_t mid = mids[k], p1 = ends[k][0], p2 = ends[k][1];
            const auto& fs = faces[key(p1, p2)];
            if (fs[0] != f) {
                continue;  // handled from the edge's first triangle
            }
            const double d = dist(v.p[mid], t.p[mid]);
            if (fs.size() == 1) {
                worst_same = std::max(worst_same, d);
                agree += d <= 1e-6 * diag;
                continue;
            }
            const uint32_t p3 = third(fs[0], p1, p2), p4 = third(fs[1], p1, p2);
            const long w[4] = {wing(fs[0], p1, p3), wing(fs[0], p2, p3), wing(fs[1], p1, p4), wing(fs[1], p2, p4)};
            // (wing ends a, c; the face's third vertex b; VTK's substitute)
            const uint32_t ac[4][4] = {{p1, p3, p2, p4}, {p2, p3, p1, p4}, {p1, p4, p2, p3}, {p2, p4, p1, p3}};
            Vec3 mine{}, vtk{};
            bool wingless = false;
            for (int c = 0; c < 3; ++c) {
                mine[c] = vtk[c] = 0.5 * (m.p[p1][c] + m.p[p2][c]) + 0.125 * (m.p[p3][c] + m.p[p4][c]);
            }
            for (int j = 0; j < 4; ++j) {
                for (int c = 0; c < 3; ++c) {
                    if (w[j] >= 0) {
                        mine[c] -= m.p[size_t(w[j])][c] / 16.0;
                        vtk[c] -= m.p[size_t(w[j])][c] / 16.0;
                    } else {
                        mine[c] -= (m.p[ac[j][0]][c] + m.p[ac[j][1]][c] - m.p[ac[j][2]][c]) / 16.0;
                        vtk[c] -= m.p[ac[j][3]][c] / 16.0;
                    }
                }
                wingless = wingless || w[j] < 0;
            }
            if (!wingless) {
                worst_same = std::max(worst_same, d);
                agree += d <= 1e-6 * diag;
                continue;
            }
            ++n_wingless;
            const double dm = dist(mine, t.p[mid]), dv = dist(vtk, v.p[mid]);
            worst_rule = std::max({worst_rule, dm, dv});
            own_rule += dm <= 1e-12 * diag && dv <= 1e-6 * diag;
            worst_diff = std::max(worst_diff, d);
            differ += d > 1e-6 * diag;
        }
        (void)nv;
    }
    const size_t n_edges = t.p.size() - nv;
    std::printf("grid level 1: %zu new vertices; %zu with every wing agree (max %.3g of the diagonal); %zu "
                "with a missing wing: each library matches its own rule (max %.3g), they differ by up to %.3g of "
                "the diagonal (%zu beyond 1e-6)\n",
                n_edges, agree, worst_same / diag, n_wingless, worst_rule / diag, worst_diff / diag, differ);
    expect(agree + n_wingless == n_edges, "grid: boundary and full-stencil edges agree within 1e-6");
    expect(n_wingless > 0 && own_rule == n_wingless, "grid: wingless edges follow each library's own rule");
    expect(differ == n_wingless, "grid: every wingless edge differs (the documented rule difference)");
}

}  // namespace

int main() {
    compare_closed("torus 12x8", torus(12, 8));
    compare_closed("icosahedron", icosahedron());
    compare_closed("octahedron", octahedron());
    compare_closed("tetrahedron", tetrahedron());
    compare_open(grid(6));
    std::printf("%d failures\n", failures);
    return failures ? 1 : 0;
}
