// compare_vtk_tiling: surfaces from planar contours. Tessera's tessera::tile
// beside VTK 9.1's vtkVoxelContoursToSurfaceFilter (rasterises the contours
// into a distance volume and contours it) and vtkRuledSurfaceFilter (rules a
// surface between consecutive polylines, two at a time) on the same stacks:
//
//  * a cylinder (one contour per slice: the control),
//  * a torus sliced across its axis (1 -> 2 -> 1),
//  * two spheres that merge and part (2 -> 1 -> 2),
//  * a hollow sphere (a hole that appears and disappears),
//  * a Y-shaped tube (1 -> 2).
//
// Each stack is marching squares (tessera::PolygonStack::slices) of the
// shape's signed distance on an 81 x 81 grid over [-2, 2]^2 per slice,
// slices 0.1 apart. For every method the test prints the triangle count,
// whether the surface is closed (every edge in exactly two triangles), the
// largest and mean distance of its vertices and triangle centroids to the
// analytic surface (cut off at the first and last slice), and whether the
// case "worked": closed, and no point farther than one slice spacing.
// Required to pass: Tessera's surface on every stack passes
// tessera::check_tiling (closed, manifold, oriented, no self-intersection,
// every contour edge kept, no triangle across a slice plane) and stays
// within 0.6 spacings (measured at most 0.46, on the hollow sphere's
// cavity roofs). VTK's figures are recorded, not required.
//
// Tets between slices: Tessera's tessera::tile_tets on its own surface
// beside TetGen 1.5's tetrahedralize("pYQ") (the surface as a PLC, its
// boundary kept: Y) when TetGen is found (TESSERA_HAVE_TETGEN). Both meshes
// are judged by tessera::check_tile_tets (no inverted tet, boundary = the
// surface triangle for triangle, volume = the surface's); the Steiner
// points, tet counts, dihedral angles and times are printed side by side.
// Required: Tessera's mesh passes. TetGen's figures are recorded.
#include <tessera.hpp>
#ifdef TESSERA_HAVE_TETGEN
#define TETLIBRARY
#include <tetgen.h>
#endif

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRuledSurfaceFilter.h>
#include <vtkSmartPointer.h>
#include <vtkVoxelContoursToSurfaceFilter.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace {

int checks = 0;
int failures = 0;

void report(bool ok, const std::string& what) {
    ++checks;
    if (!ok) ++failures;
    std::printf("[%s] %s\n", ok ? "ok" : "FAIL", what.c_str());
}

using P3 = std::array<double, 3>;
using Sdf = std::function<double(const P3&)>;

constexpr size_t kGrid = 81;
constexpr double kLo = -2.0, kStep = 0.05, kSpacing = 0.1;

double norm(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }

// The inside distance of the capsule of radius r about segment (a, b).
double capsule(const P3& p, const P3& a, const P3& b, double r) {
    P3 ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, ap{p[0] - a[0], p[1] - a[1], p[2] - a[2]};
    const double t = std::clamp((ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) /
                                    (ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2]),
                                0.0, 1.0);
    return r - norm(ap[0] - t * ab[0], ap[1] - t * ab[1], ap[2] - t * ab[2]);
}

struct Case {
    const char* name;
    Sdf sdf;
    double z0, z1;  // first and last slice
};

tessera::PolygonStack stack_of(const Case& c, size_t* n_slices) {
    const size_t nz = static_cast<size_t>(std::lround((c.z1 - c.z0) / kSpacing)) + 1;
    std::vector<float> v(kGrid * kGrid * nz);
    for (size_t k = 0; k < nz; ++k)
        for (size_t j = 0; j < kGrid; ++j)
            for (size_t i = 0; i < kGrid; ++i)
                v[i + kGrid * (j + kGrid * k)] = static_cast<float>(
                    c.sdf({kLo + static_cast<double>(i) * kStep, kLo + static_cast<double>(j) * kStep,
                           c.z0 + static_cast<double>(k) * kSpacing}));
    const tessera::Grid g =
        tessera::Grid::create({kGrid, kGrid, nz}, {kLo, kLo, c.z0}, {kStep, kStep, kSpacing}, v);
    *n_slices = nz;
    return tessera::PolygonStack::slices(g, 2, 0.0);
}

struct Measure {
    size_t triangles = 0;
    bool closed = false;
    double max = 0, mean = 0;
};

Measure measure(const std::vector<P3>& p, const std::vector<std::array<size_t, 3>>& tris, const Case& c) {
    Measure m;
    m.triangles = tris.size();
    std::map<std::pair<size_t, size_t>, int> uses;
    for (const auto& t : tris)
        for (int e = 0; e < 3; ++e) {
            const size_t a = t[static_cast<size_t>(e)], b = t[static_cast<size_t>((e + 1) % 3)];
            ++uses[{std::min(a, b), std::max(a, b)}];
        }
    m.closed = !tris.empty() && std::all_of(uses.begin(), uses.end(), [](const auto& u) { return u.second == 2; });
    size_t n = 0;
    auto add = [&](const P3& q) {
        const double e = std::fabs(std::min({c.sdf(q), q[2] - c.z0, c.z1 - q[2]}));
        m.max = std::max(m.max, e);
        m.mean += e;
        ++n;
    };
    for (const auto& q : p) add(q);
    for (const auto& t : tris)
        add({(p[t[0]][0] + p[t[1]][0] + p[t[2]][0]) / 3, (p[t[0]][1] + p[t[1]][1] + p[t[2]][1]) / 3,
             (p[t[0]][2] + p[t[1]][2] + p[t[2]][2]) / 3});
    m.mean /= static_cast<double>(std::max<size_t>(n, 1));
    return m;
}

Measure measure_vtk(vtkPolyData* pd, const Case& c, const std::function<P3(const double*)>& to_world) {
    std::vector<P3> p(static_cast<size_t>(pd->GetNumberOfPoints()));
    for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
        double x[3];
        pd->GetPoint(i, x);
        p[static_cast<size_t>(i)] = to_world(x);
    }
    std::vector<std::array<size_t, 3>> tris;
    for (vtkCellArray* cells : {pd->GetPolys(), pd->GetStrips()}) {
        vtkIdType npts = 0;
        const vtkIdType* ids = nullptr;
        const bool strip = cells == pd->GetStrips();
        for (cells->InitTraversal(); cells->GetNextCell(npts, ids);)
            for (vtkIdType k = 0; k + 2 < npts; ++k) {
                const auto a = static_cast<size_t>(strip ? ids[k] : ids[0]);
                const auto b = static_cast<size_t>(ids[k + 1]), d = static_cast<size_t>(ids[k + 2]);
                tris.push_back({a, b, d});
            }
    }
    return measure(p, tris, c);
}

double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void tet_row(const char* method, const tsr_tile_tet_checks& t, double seconds) {
    std::printf("    %-34s %7zu tets %5zu Steiner  dihedral %6.2f..%6.2f deg  %s (boundary %s, volume %+.1e)  "
                "%.4f s\n",
                method, t.tets, t.steiner_points, t.min_dihedral, t.max_dihedral, t.passed ? "valid" : "NOT VALID",
                t.boundary_is_surface ? "= surface" : "differs", t.volume / t.surface_volume - 1.0, seconds);
}

#ifdef TESSERA_HAVE_TETGEN
// TetGen's tetrahedralize("pYQ") of the surface `s` as a piecewise linear
// complex (one facet per triangle), its boundary kept; the input points stay
// first in the output, so the mesh is numbered like the surface.
tessera::TetMesh tetgen_of(const tessera::Surface& s, double& seconds) {
    tetgenio in, out;
    in.firstnumber = 0;
    in.numberofpoints = static_cast<int>(s.num_vertices());
    in.pointlist = new REAL[3 * s.num_vertices()];
    for (size_t i = 0; i < s.num_vertices(); ++i)
        for (int k = 0; k < 3; ++k) in.pointlist[3 * i + static_cast<size_t>(k)] = s.positions()[i][static_cast<size_t>(k)];
    in.numberoffacets = static_cast<int>(s.num_faces());
    in.facetlist = new tetgenio::facet[s.num_faces()];
    for (size_t f = 0; f < s.num_faces(); ++f) {
        tetgenio::facet& fa = in.facetlist[f];
        tetgenio::init(&fa);
        fa.numberofpolygons = 1;
        fa.polygonlist = new tetgenio::polygon[1];
        tetgenio::init(&fa.polygonlist[0]);
        fa.polygonlist[0].numberofvertices = 3;
        fa.polygonlist[0].vertexlist = new int[3];
        const auto v = s.face(f);
        for (int k = 0; k < 3; ++k) fa.polygonlist[0].vertexlist[k] = static_cast<int>(v[static_cast<size_t>(k)]);
    }
    const double t0 = now_s();
    tetrahedralize(const_cast<char*>("pYQ"), &in, &out);
    seconds = now_s() - t0;
    std::vector<std::array<double, 3>> p(static_cast<size_t>(out.numberofpoints));
    for (size_t i = 0; i < p.size(); ++i)
        p[i] = {out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]};
    std::vector<std::array<uint32_t, 4>> t(static_cast<size_t>(out.numberoftetrahedra));
    for (size_t i = 0; i < t.size(); ++i)
        for (size_t k = 0; k < 4; ++k)
            t[i][k] = static_cast<uint32_t>(out.tetrahedronlist[4 * i + k] - out.firstnumber);
    return tessera::TetMesh::create(p, t, true);
}
#endif

void row(const char* method, const Measure& m) {
    const bool worked = m.closed && m.max < kSpacing;
    std::printf("    %-34s %9zu %7s %10.4f %10.4f  %s\n", method, m.triangles, m.closed ? "yes" : "no", m.max, m.mean,
                worked ? "worked" : "did not");
}

} // namespace

int main() {
    const double pi = 3.141592653589793;
    const std::vector<Case> cases = {
        {"cylinder (1 -> 1)", [](const P3& p) { return std::min(1.0 - std::hypot(p[0], p[1]), 1.0); }, -0.95, 0.95},
        {"torus across its axis (1 -> 2 -> 1)",
         [](const P3& p) { return 0.4 - std::hypot(std::hypot(p[1], p[2]) - 1.0, p[0]); }, -1.35, 1.35},
        {"two spheres (2 -> 1 -> 2)",
         [](const P3& p) { return std::max(1.0 - norm(p[0] - 0.6, p[1], p[2]), 1.0 - norm(p[0] + 0.6, p[1], p[2])); },
         -0.95, 0.95},
        {"hollow sphere (hole appears, disappears)",
         [](const P3& p) { return std::min(1.0 - norm(p[0], p[1], p[2]), norm(p[0], p[1], p[2]) - 0.5); }, -0.93,
         0.97},
        {"Y tube (1 -> 2)",
         [](const P3& p) {
             const P3 fork{0, 0, 0};
             return std::max({capsule(p, {0, 0, -1.5}, fork, 0.35), capsule(p, fork, {0.9, 0, 1.5}, 0.3),
                              capsule(p, fork, {-0.9, 0, 1.5}, 0.3)});
         },
         -1.15, 1.15},
    };
    (void)pi;
    for (const Case& c : cases) {
        size_t nz = 0;
        const tessera::PolygonStack stack = stack_of(c, &nz);
        std::printf("\n%s: %zu slices, %zu contours\n", c.name, nz, stack.counts()[0]);
        std::printf("    %-34s %9s %7s %10s %10s\n", "", "triangles", "closed", "max dist", "mean dist");

        // Tessera.
        const tessera::Surface s = tessera::tile(stack);
        const tsr_tile_checks ck = tessera::check_tiling(s, stack);
        std::vector<P3> p(s.positions(), s.positions() + s.num_vertices());
        std::vector<std::array<size_t, 3>> tris;
        for (size_t f = 0; f < s.num_faces(); ++f) {
            const auto v = s.face(f);
            tris.push_back({v[0], v[1], v[2]});
        }
        const Measure mt = measure(p, tris, c);
        row("Tessera tessera::tile", mt);

        // The contours as VTK data: in voxel units for the voxel filter (its
        // documented input: integer-spaced slices, 1 x 1 x 1 sampling), and
        // as closed polylines in world units for the ruled surface.
        vtkNew<vtkPoints> vox_points, line_points;
        vtkNew<vtkCellArray> polys, lines;
        for (size_t k = 0; k < stack.num_slices(); ++k) {
            const double z = stack.position(k);
            for (const auto& contour : stack.contours(k)) {
                polys->InsertNextCell(static_cast<vtkIdType>(contour.points.size()));
                lines->InsertNextCell(static_cast<vtkIdType>(contour.points.size() + 1));
                vtkIdType first = -1;
                for (const auto& q : contour.points) {
                    polys->InsertCellPoint(vox_points->InsertNextPoint((q[0] - kLo) / kStep, (q[1] - kLo) / kStep,
                                                                       (z - c.z0) / kSpacing));
                    const vtkIdType id = line_points->InsertNextPoint(q[0], q[1], z);
                    if (first < 0) first = id;
                    lines->InsertCellPoint(id);
                }
                lines->InsertCellPoint(first);
            }
        }
        vtkNew<vtkPolyData> vox_in, line_in;
        vox_in->SetPoints(vox_points);
        vox_in->SetPolys(polys);
        line_in->SetPoints(line_points);
        line_in->SetLines(lines);

        vtkNew<vtkVoxelContoursToSurfaceFilter> voxel;
        voxel->SetInputData(vox_in);
        voxel->Update();
        const Measure mv = measure_vtk(voxel->GetOutput(), c, [&](const double* x) {
            return P3{kLo + x[0] * kStep, kLo + x[1] * kStep, c.z0 + x[2] * kSpacing};
        });
        row("vtkVoxelContoursToSurfaceFilter", mv);

        vtkNew<vtkRuledSurfaceFilter> ruled;
        ruled->SetInputData(line_in);
        ruled->SetRuledModeToPointWalk();
        ruled->CloseSurfaceOn();
        ruled->Update();
        const Measure mr = measure_vtk(ruled->GetOutput(), c, [](const double* x) { return P3{x[0], x[1], x[2]}; });
        row("vtkRuledSurfaceFilter (point walk)", mr);

        report(ck.passed == 1 && ck.self_intersections == 0 && ck.missing_contour_edges == 0 &&
                   ck.crossing_triangles == 0,
               std::string(c.name) + ": Tessera's surface passes check_tiling");
        char what[160];
        std::snprintf(what, sizeof what, "%s: Tessera within 0.6 spacings (%.4f)", c.name, mt.max);
        report(mt.max < 0.6 * kSpacing, what);

        // Tets between slices.
        double t0 = now_s();
        try {
            const tessera::TetMesh tets = tessera::tile_tets(stack, s);
            const double tessera_s = now_s() - t0;
            const tsr_tile_tet_checks tc = tessera::check_tile_tets(s, tets);
            tet_row("Tessera tessera::tile_tets", tc, tessera_s);
            report(tc.passed == 1 && tc.inverted == 0 && tc.boundary_is_surface == 1,
                   std::string(c.name) + ": Tessera's tets are valid, bounded by the surface, of its volume");
        } catch (const std::exception& e) {
            std::printf("    %-34s failed: %s\n", "Tessera tessera::tile_tets", e.what());
            report(false, std::string(c.name) + ": tile_tets succeeds");
        }
#ifdef TESSERA_HAVE_TETGEN
        double tetgen_s = 0;
        const tessera::TetMesh tg = tetgen_of(s, tetgen_s);
        tet_row("TetGen tetrahedralize(\"pYQ\")", tessera::check_tile_tets(s, tg), tetgen_s);
#endif
    }
    std::printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
