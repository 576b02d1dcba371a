// Marching cubes (tsr_isosurface) against vtkFlyingEdges3D and
// vtkMarchingCubes on the same volumes:
//  - Marschner–Lobb 64³ at 0.5 and a sampled sphere: the same crossed edges
//    (vertex counts equal, positions matched by grid edge equal up to 1e-6 of
//    the bounding box, VTK writes float points), triangle counts within 1 %,
//    total area within 0.1 % (Marschner–Lobb in Tessera's VTK mode, which
//    gives VTK's triangles; the decider's difference is reported); Tessera's
//    mesh is edge-manifold, consistently oriented and open only on the grid
//    boundary, VTK's topology is reported (its table separates the above
//    corners of every ambiguous face, so it is crack-free too);
//  - the sphere's area and volume converge to 4πr² and 4πr³/3 at O(h²)
//    (fitted log-log slope 2 ± 0.3 over four resolutions);
//  - the orientation convention: Tessera's faces point out of the region
//    above iso; VTK's signed volume is reported against it;
//  - `compare_vtk_isosurface heart`: a real CT scan (heart.vtk, 32x32x12 u8,
//    from Debian's mayavi2; exit 77 when absent, ./scripts/test fetches it
//    and sets TSR_REAL_DATA_ROOT) at two levels, in VTK's mode and with the
//    decider.
#include "compare_common.hpp"

#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMarchingCubes.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>

#include <functional>
#include <string>

namespace {

vtkNew<vtkImageData> to_vtk(const Volume& v) {
    vtkNew<vtkImageData> img;
    img->SetDimensions(static_cast<int>(v.dims[0]), static_cast<int>(v.dims[1]),
                       static_cast<int>(v.dims[2]));
    img->SetOrigin(v.origin.data());
    img->SetSpacing(v.spacing.data());
    vtkNew<vtkFloatArray> a;
    a->SetNumberOfValues(static_cast<vtkIdType>(v.count));
    std::copy(v.values, v.values + v.count, a->GetPointer(0));
    img->GetPointData()->SetScalars(a);
    return img;
}

// A triangle mesh as plain arrays.
struct Mesh {
    std::vector<double> points;  // x y z per vertex
    std::vector<uint32_t> triangles;
    size_t vertices() const { return points.size() / 3; }
    size_t faces() const { return triangles.size() / 3; }
};

Mesh from_vtk(vtkPolyData* pd) {
    Mesh m;
    for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
        double p[3];
        pd->GetPoint(i, p);
        m.points.insert(m.points.end(), p, p + 3);
    }
    vtkCellArray* polys = pd->GetPolys();
    polys->InitTraversal();
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    while (polys->GetNextCell(n, ids)) {
        if (n != 3) {
            std::fprintf(stderr, "VTK produced a %lld-gon\n", static_cast<long long>(n));
            std::exit(1);
        }
        for (int k = 0; k < 3; ++k) m.triangles.push_back(static_cast<uint32_t>(ids[k]));
    }
    return m;
}

Mesh from_tessera(const tsr_surface* s) {
    size_t nv = 0, nf = 0, ni = 0;
    check_status(tsr_surface_counts(s, &nv, &nf, &ni), "tsr_surface_counts");
    const double* pos = nullptr;
    const size_t* off = nullptr;
    const uint32_t* idx = nullptr;
    check_status(tsr_surface_arrays(s, &pos, &off, &idx, nullptr), "tsr_surface_arrays");
    Mesh m;
    m.points.assign(pos, pos + 3 * nv);
    m.triangles.assign(idx, idx + ni);
    if (ni != 3 * nf) {
        std::fprintf(stderr, "Tessera isosurface is not a triangle mesh\n");
        std::exit(1);
    }
    return m;
}

// Topology, area and signed volume of any triangle mesh, by Tessera.
struct Measures {
    tsr_topology topology{};
    double area = 0.0, volume = 0.0;
};

Measures measure(const Mesh& m) {
    tsr_surface* s = nullptr;
    check_status(tsr_surface_create_triangles(m.points.data(), m.vertices(), m.triangles.data(),
                                              m.faces(), &s),
                 "tsr_surface_create_triangles");
    Measures r;
    check_status(tsr_surface_topology(s, &r.topology), "tsr_surface_topology");
    check_status(tsr_surface_area(s, &r.area), "tsr_surface_area");
    check_status(tsr_surface_volume(s, &r.volume), "tsr_surface_volume");
    tsr_surface_free(s);
    return r;
}

// Whether every edge used by one triangle only lies on a face of the box
// [lo, hi] (both its ends on the same bounding plane).
bool open_only_on_boundary(const Mesh& m, const std::array<double, 3>& lo,
                           const std::array<double, 3>& hi, double tol) {
    std::vector<std::pair<uint64_t, int>> edges;
    for (size_t t = 0; t < m.faces(); ++t) {
        for (int k = 0; k < 3; ++k) {
            uint64_t a = m.triangles[3 * t + k], b = m.triangles[3 * t + (k + 1) % 3];
            if (a > b) std::swap(a, b);
            edges.push_back({a << 32 | b, 1});
        }
    }
    std::sort(edges.begin(), edges.end());
    for (size_t i = 0; i < edges.size();) {
        size_t j = i;
        while (j < edges.size() && edges[j].first == edges[i].first) ++j;
        if (j - i == 1) {
            const uint64_t a = edges[i].first >> 32, b = edges[i].first & 0xffffffffu;
            bool on_plane = false;
            for (int d = 0; d < 3; ++d) {
                for (double plane : {lo[d], hi[d]}) {
                    on_plane |= std::fabs(m.points[3 * a + d] - plane) < tol &&
                                std::fabs(m.points[3 * b + d] - plane) < tol;
                }
            }
            if (!on_plane) return false;
        }
        i = j;
    }
    return true;
}

// Max distance between the vertices of `a` and `b` matched by the grid
// edge each lies on (found from the two coordinates on grid lines), or
// infinity when the edge sets differ. Matching by edge rather than sorting
// positions: VTK's float points differ from Tessera's by a few ulps, which
// reorders a lexicographic sort. Vertices at a sample (crossings meeting
// there) are keyed by the sample.
double matched_point_difference(const Volume& v, const Mesh& a, const Mesh& b) {
    auto keyed = [&](const Mesh& m) {
        std::vector<std::pair<std::array<long long, 4>, std::array<double, 3>>> out;
        for (size_t i = 0; i < m.vertices(); ++i) {
            std::array<long long, 4> key{};
            int axis = 3;
            for (int d = 0; d < 3; ++d) {
                const double g = (m.points[3 * i + d] - v.origin[d]) / v.spacing[d];
                if (std::fabs(g - std::round(g)) < 1e-4) {
                    key[d] = std::llround(g);
                } else {
                    key[d] = static_cast<long long>(std::floor(g));
                    axis = d;
                }
            }
            key[3] = axis;
            out.push_back({key, {m.points[3 * i], m.points[3 * i + 1], m.points[3 * i + 2]}});
        }
        std::sort(out.begin(), out.end());
        out.erase(std::unique(out.begin(), out.end(),
                              [](const auto& x, const auto& y) { return x.first == y.first; }),
                  out.end());
        return out;
    };
    const auto ka = keyed(a), kb = keyed(b);
    if (ka.size() != kb.size()) return INFINITY;
    double worst = 0.0;
    for (size_t i = 0; i < ka.size(); ++i) {
        if (ka[i].first != kb[i].first) return INFINITY;
        for (int d = 0; d < 3; ++d) {
            worst = std::max(worst, std::fabs(ka[i].second[d] - kb[i].second[d]));
        }
    }
    return worst;
}

void report(const char* who, const Mesh& m, const Measures& r) {
    std::printf("  %-22s %8zu vertices %8zu triangles area %.6f volume %+.6f  manifold %s, "
                "oriented %s, boundary edges %zu, non-manifold %zu, inconsistent %zu\n",
                who, m.vertices(), m.faces(), r.area, r.volume,
                r.topology.edge_manifold ? "yes" : "no", r.topology.oriented ? "yes" : "no",
                r.topology.boundary_edges, r.topology.non_manifold_edges,
                r.topology.inconsistent_edges);
}

struct Result {
    Mesh tessera, flying, marching;
    Measures t, f, m;
};

Result contour(const Volume& v, double iso, const char* label, uint32_t faces) {
    std::printf("%s, iso %g, ambiguous faces: %s\n", label, iso,
                faces == TSR_AMBIGUOUS_DECIDER ? "asymptotic decider"
                : faces == TSR_AMBIGUOUS_VTK ? "VTK's (its case table, samples >= iso inside)"
                                              : "other");
    size_t at_iso = 0;
    for (size_t i = 0; i < v.count; ++i) at_iso += v.values[i] == iso;
    std::printf("  %zu samples equal iso\n", at_iso);
    Result r;
    tsr_surface* s = nullptr;
    const size_t dims[3] = {v.dims[0], v.dims[1], v.dims[2]};
    tsr_isosurface_options options = tsr_isosurface_options_default();
    options.ambiguous_faces = faces;
    options.normals = 0;
    check_status(tsr_isosurface_samples(dims, v.origin.data(), v.spacing.data(), v.values, iso, 0,
                                        nullptr, nullptr, &options, &s),
                 "tsr_isosurface_samples");
    r.tessera = from_tessera(s);
    tsr_surface_free(s);

    auto image = to_vtk(v);
    vtkNew<vtkFlyingEdges3D> fe;
    fe->SetInputData(image);
    fe->SetValue(0, iso);
    fe->ComputeNormalsOff();
    fe->ComputeScalarsOff();
    fe->Update();
    r.flying = from_vtk(fe->GetOutput());
    vtkNew<vtkMarchingCubes> mc;
    mc->SetInputData(image);
    mc->SetValue(0, iso);
    mc->ComputeNormalsOff();
    mc->ComputeScalarsOff();
    mc->Update();
    r.marching = from_vtk(mc->GetOutput());

    r.t = measure(r.tessera);
    r.f = measure(r.flying);
    r.m = measure(r.marching);
    report("Tessera", r.tessera, r.t);
    report("vtkFlyingEdges3D", r.flying, r.f);
    report("vtkMarchingCubes", r.marching, r.m);
    return r;
}

// The grid's bounding box and its largest side.
struct Box {
    std::array<double, 3> lo{}, hi{};
    double extent = 0.0;
};

Box box_of(const Volume& v) {
    Box b;
    for (int d = 0; d < 3; ++d) {
        b.lo[d] = v.origin[d];
        b.hi[d] = v.origin[d] + v.spacing[d] * static_cast<double>(v.dims[d] - 1);
        b.extent = std::max(b.extent, b.hi[d] - b.lo[d]);
    }
    return b;
}

// Tessera's own guarantees: manifold, oriented, watertight inside the grid.
void check_sound(const Volume& v, const Result& r) {
    const Box box = box_of(v);
    const double extent = box.extent;
    expect(r.t.topology.edge_manifold && r.t.topology.oriented,
           "Tessera's surface is edge-manifold and consistently oriented");
    expect(open_only_on_boundary(r.tessera, box.lo, box.hi, 1e-9 * extent),
           "Tessera's surface is open only on the grid boundary (watertight inside)");
    // Faces point out of the region above iso: VTK's convention is reported.
    std::printf("  orientation: Tessera volume %+.6f, VTK %+.6f (%s)\n", r.t.volume, r.f.volume,
                (r.t.volume > 0) == (r.f.volume > 0) ? "same facing" : "opposite facing");
}

// Agreement with VTK under the same face rule: the same vertices, triangle
// counts within 1 %, areas within `area_tol` (relative).
void compare_with_vtk(const Volume& v, const Result& r, double area_tol = 1e-3) {
    const double rel_tris = std::fabs(static_cast<double>(r.tessera.faces()) -
                                      static_cast<double>(r.flying.faces())) /
                            static_cast<double>(r.flying.faces());
    std::printf("  triangles: Tessera %zu vs FlyingEdges %zu (%.3f %%), area %.4f %%\n",
                r.tessera.faces(), r.flying.faces(), 100.0 * rel_tris,
                100.0 * std::fabs(r.t.area / r.f.area - 1.0));
    expect(r.tessera.vertices() == r.flying.vertices(),
           "one vertex per crossed edge, the same edges as vtkFlyingEdges3D");
    const Box box = box_of(v);
    const double extent = box.extent;
    if (r.tessera.vertices() == r.flying.vertices()) {
        const double d = matched_point_difference(v, r.tessera, r.flying);
        std::printf("  max vertex difference, matched by grid edge: %.3g (bound %.3g)\n", d,
                    1e-6 * extent);
        expect(d <= 1e-6 * extent, "vertex positions match vtkFlyingEdges3D to 1e-6 of the box");
    }
    expect(rel_tris <= 0.01, "triangle count within 1 % of vtkFlyingEdges3D");
    std::printf("  area tolerance %.2g %%\n", 100.0 * area_tol);
    expect(std::fabs(r.t.area / r.f.area - 1.0) <= area_tol, "area matches vtkFlyingEdges3D");
    expect(std::fabs(r.t.area / r.m.area - 1.0) <= area_tol, "area matches vtkMarchingCubes");
    check_sound(v, r);
}

struct Sampled {
    std::array<size_t, 3> dims;
    std::array<double, 3> origin, spacing;
    std::vector<float> values;
    Volume view() const {
        Volume v;
        v.dims = dims;
        v.origin = origin;
        v.spacing = spacing;
        v.values = values.data();
        v.count = values.size();
        return v;
    }
};

Sampled sample(size_t n, const std::function<double(double, double, double)>& f) {
    Sampled s;
    s.dims = {n, n, n};
    const double h = 2.0 / static_cast<double>(n - 1);
    s.origin = {-1.0, -1.0, -1.0};
    s.spacing = {h, h, h};
    for (size_t k = 0; k < n; ++k)
        for (size_t j = 0; j < n; ++j)
            for (size_t i = 0; i < n; ++i)
                s.values.push_back(static_cast<float>(f(-1.0 + h * static_cast<double>(i),
                                                        -1.0 + h * static_cast<double>(j),
                                                        -1.0 + h * static_cast<double>(k))));
    return s;
}

double slope(const std::vector<double>& h, const std::vector<double>& e) {
    double mx = 0, my = 0;
    for (size_t i = 0; i < h.size(); ++i) {
        mx += std::log(h[i]);
        my += std::log(e[i]);
    }
    mx /= static_cast<double>(h.size());
    my /= static_cast<double>(h.size());
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < h.size(); ++i) {
        sxy += (std::log(h[i]) - mx) * (std::log(e[i]) - my);
        sxx += (std::log(h[i]) - mx) * (std::log(h[i]) - mx);
    }
    return sxy / sxx;
}

} // namespace

int heart() {
    const char* rel = "/usr/share/doc/mayavi2/examples/mayavi/data/heart.vtk";
    std::string path = rel;
    if (const char* root = std::getenv("TSR_REAL_DATA_ROOT")) path = std::string(root) + rel;
    tsr_grid* g = nullptr;
    if (tsr_grid_load(path.c_str(), &g) != TSR_OK) {
        std::printf("skipped: %s not readable (%s)\n", path.c_str(), tsr_last_error_message());
        return 77;
    }
    Volume v;
    check_status(tsr_grid_dims(g, v.dims.data()), "dims");
    check_status(tsr_grid_origin(g, v.origin.data()), "origin");
    check_status(tsr_grid_spacing(g, v.spacing.data()), "spacing");
    check_status(tsr_grid_values(g, &v.values, &v.count), "values");
    // Half-integer levels (no u8 sample equals iso). TSR_AMBIGUOUS_VTK gives
    // VTK's triangles (compare_vtk_isosurface_triangles checks the sets), so
    // the areas agree to float rounding; the 0.1 % bound is the one the
    // other volumes use.
    for (double iso : {60.5, 127.5}) {
        compare_with_vtk(v, contour(v, iso, "CT heart 32x32x12", TSR_AMBIGUOUS_VTK));
        const Result d = contour(v, iso, "CT heart 32x32x12", TSR_AMBIGUOUS_DECIDER);
        check_sound(v, d);
        std::printf("  decider vs VTK: triangles %zu vs %zu, area %+.3f %%\n", d.tessera.faces(),
                    d.flying.faces(), 100.0 * (d.t.area / d.f.area - 1.0));
    }
    tsr_grid_free(g);
    std::printf("%s: %d failure(s)\n", failures ? "FAILED" : "passed", failures);
    return failures ? 1 : 0;
}

int main(int argc, char** argv) {
    vtkSMPTools::Initialize(2);
    if (argc > 1 && std::string(argv[1]) == "heart") return heart();
    // Marschner–Lobb 64³ (Tessera's built-in sampling on [-1, 1]³).
    tsr_grid* ml = nullptr;
    check_status(tsr_grid_create_marschner_lobb(64, &ml), "tsr_grid_create_marschner_lobb");
    Volume v;
    check_status(tsr_grid_dims(ml, v.dims.data()), "dims");
    check_status(tsr_grid_origin(ml, v.origin.data()), "origin");
    check_status(tsr_grid_spacing(ml, v.spacing.data()), "spacing");
    check_status(tsr_grid_values(ml, &v.values, &v.count), "values");
    // With VTK's triangles (TSR_AMBIGUOUS_VTK) the surfaces agree; with the asymptotic decider
    // the connectivity differs on ambiguous faces (ML at 64³ is coarse for
    // its ripples, so there are many), which changes the area: reported.
    compare_with_vtk(v, contour(v, 0.5, "Marschner-Lobb 64^3", TSR_AMBIGUOUS_VTK));
    {
        const Result d = contour(v, 0.5, "Marschner-Lobb 64^3", TSR_AMBIGUOUS_DECIDER);
        check_sound(v, d);
        const double rel = std::fabs(static_cast<double>(d.tessera.faces()) -
                                     static_cast<double>(d.flying.faces())) /
                           static_cast<double>(d.flying.faces());
        std::printf("  decider vs VTK: triangles %zu vs %zu (%.3f %%), area %.4f vs %.4f (%+.3f %%)\n",
                    d.tessera.faces(), d.flying.faces(), 100.0 * rel, d.t.area, d.f.area,
                    100.0 * (d.t.area / d.f.area - 1.0));
        expect(rel <= 0.01, "decider: triangle count within 1 % of vtkFlyingEdges3D");
    }
    // The grid handle and raw samples give the same surface.
    tsr_surface* from_grid = nullptr;
    check_status(tsr_isosurface(ml, 0.5, nullptr, &from_grid), "tsr_isosurface");
    size_t nv = 0, nf = 0;
    check_status(tsr_surface_counts(from_grid, &nv, &nf, nullptr), "counts");
    const Mesh raw = [&] {
        tsr_surface* s = nullptr;
        const size_t d[3] = {v.dims[0], v.dims[1], v.dims[2]};
        check_status(tsr_isosurface_samples(d, v.origin.data(), v.spacing.data(), v.values, 0.5, 0,
                                            nullptr, nullptr, nullptr, &s),
                     "samples");
        Mesh m = from_tessera(s);
        tsr_surface_free(s);
        return m;
    }();
    expect(nv == raw.vertices() && nf == raw.faces(), "tsr_isosurface equals tsr_isosurface_samples");
    tsr_surface_free(from_grid);
    tsr_grid_free(ml);

    // A sphere of radius r (inside above: f = -|x|), four resolutions.
    const double r = 0.7, pi = 3.14159265358979323846;
    std::vector<double> hs, area_err, volume_err;
    for (size_t n : {17, 33, 65, 129}) {
        const Sampled s = sample(n, [](double x, double y, double z) {
            return -std::sqrt(x * x + y * y + z * z);
        });
        const std::string label = "sphere r = 0.7, " + std::to_string(n) + "^3";
        const Result res = contour(s.view(), -r, label.c_str(), TSR_AMBIGUOUS_DECIDER);
        compare_with_vtk(s.view(), res);
        expect(res.t.topology.closed && res.t.topology.euler_characteristic == 2,
               "Tessera's sphere is closed with Euler characteristic 2");
        hs.push_back(s.spacing[0]);
        area_err.push_back(std::fabs(res.t.area - 4 * pi * r * r));
        volume_err.push_back(std::fabs(res.t.volume - 4.0 / 3.0 * pi * r * r * r));
    }
    const double sa = slope(hs, area_err), sv = slope(hs, volume_err);
    std::printf("sphere convergence: area slope %.3f, volume slope %.3f\n", sa, sv);
    expect(std::fabs(sa - 2.0) <= 0.3, "sphere area converges at O(h^2)");
    expect(std::fabs(sv - 2.0) <= 0.3, "sphere volume converges at O(h^2)");

    std::printf("%s: %d failure(s)\n", failures ? "FAILED" : "passed", failures);
    return failures ? 1 : 0;
}
