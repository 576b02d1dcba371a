// tiling: surfaces from planar contours. Tessera's tsr_tile (on 1 and 2
// threads) against VTK 9.1's vtkVoxelContoursToSurfaceFilter (which
// rasterises the contours into a distance volume, slice by slice, and
// contours that) on the same stack, in one run, alternating.
//
//   tiling [--slices N] [--runs N] [--tets]
//
// The input: four tubes of radius 32 voxels whose centres (128 ± a, 128 ± a)
// move with a(z) = 42 + 34 cos(2π z / 100) over N slices (default 200, one
// voxel apart): where a < 32 the four sections merge into one (with a hole
// in the middle while a > 32/√2), where a > 32 they are four. So every
// period holds 4 → 1 and 1 → 4 branching and a hole that appears and
// disappears. The contours are marching squares of the swept discs' signed
// distance on a 256 × 256 grid per slice (tsr_grid_slices): about 256
// points per separate section. Both tilers get those same contours, in
// voxel units, which is the sampling vtkVoxelContoursToSurfaceFilter is made
// for (its documentation: integer coordinates, 1 × 1 × 1 sampling).
//
// What is timed: tsr_tile from the stack handle to the finished surface
// (checking the contours, correspondence, branching, bands, roofs, caps);
// VTK from the vtkPolyData of polygons to its output surface. Reported
// beside the times: triangles, whether the surface is closed and
// self-intersection free (tsr_tile_check), the largest and mean distance of
// its vertices and triangle centroids to the analytic surface (the swept
// discs cut off at the first and last slice), and the peak memory each needs
// (measured in a child process: this program run again with --measure).
//
// With --tets, also the tets between slices: tsr_tile_tets on Tessera's
// surface (1 and 2 threads) against TetGen 1.5's tetrahedralize("pYQ") on
// the same surface (a PLC of its triangles, boundary kept), alternating;
// tet counts, Steiner points, smallest dihedral angle and validity
// (tsr_tile_tet_check) beside the times.
#include <tessera.h>
#ifdef TESSERA_HAVE_TETGEN
#define TETLIBRARY
#include <tetgen.h>
#endif

#include "bench_common.hpp"

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkVersion.h>
#include <vtkVoxelContoursToSurfaceFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace {

constexpr size_t kSide = 256;
constexpr double kRadius = 32.0;

double offset(double z) { return 42.0 + 34.0 * std::cos(2.0 * M_PI * z / 100.0); }

// The swept discs' signed distance in the slice plane (positive inside).
double swept(double x, double y, double z) {
    const double a = offset(z), c = 128.0;
    double best = -1e300;
    for (double sx : {-1.0, 1.0})
        for (double sy : {-1.0, 1.0}) best = std::max(best, kRadius - std::hypot(x - c - sx * a, y - c - sy * a));
    return best;
}

tsr_grid* swept_grid(size_t slices) {
    std::vector<float> v(kSide * kSide * slices);
    for (size_t k = 0; k < slices; ++k)
        for (size_t j = 0; j < kSide; ++j)
            for (size_t i = 0; i < kSide; ++i)
                v[i + kSide * (j + kSide * k)] =
                    static_cast<float>(swept(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)));
    const size_t dims[3] = {kSide, kSide, slices};
    const double origin[3] = {0, 0, 0}, spacing[3] = {1, 1, 1};
    tsr_grid* g = nullptr;
    check(tsr_grid_create(dims, origin, spacing, TSR_SCALAR_F32, v.data(), v.size(), &g), "grid");
    return g;
}

// The stack's contours as VTK polygons, slice after slice (z increasing).
vtkSmartPointer<vtkPolyData> vtk_contours(const tsr_polygon_stack* stack) {
    size_t n_slices = 0;
    check(tsr_polygon_stack_counts(stack, &n_slices, nullptr, nullptr, nullptr), "counts");
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> polys;
    for (size_t s = 0; s < n_slices; ++s) {
        double z = 0;
        size_t n_contours = 0;
        check(tsr_polygon_stack_slice(stack, s, &z, &n_contours), "slice");
        for (size_t c = 0; c < n_contours; ++c) {
            uint32_t closed = 0;
            size_t n = 0;
            const double* p = nullptr;
            check(tsr_polygon_stack_contour(stack, s, c, &closed, &n, &p), "contour");
            polys->InsertNextCell(static_cast<vtkIdType>(n));
            for (size_t k = 0; k < n; ++k) polys->InsertCellPoint(points->InsertNextPoint(p[2 * k], p[2 * k + 1], z));
        }
    }
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    pd->SetPoints(points);
    pd->SetPolys(polys);
    return pd;
}

struct Distance {
    double max = 0, mean = 0;
};

// Distance of the vertices and triangle centroids to the swept discs cut
// off at z0 and z1 (in-plane distance: an upper bound of the 3D distance).
Distance distance(const std::vector<double>& xyz, const std::vector<size_t>& tris, double z0, double z1) {
    Distance d;
    size_t n = 0;
    auto add = [&](double x, double y, double z) {
        const double e = std::fabs(std::min({swept(x, y, z), z - z0, z1 - z}));
        d.max = std::max(d.max, e);
        d.mean += e;
        ++n;
    };
    for (size_t v = 0; v < xyz.size() / 3; ++v) add(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
    for (size_t t = 0; t < tris.size() / 3; ++t) {
        double c[3] = {0, 0, 0};
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) c[a] += xyz[3 * tris[3 * t + static_cast<size_t>(k)] + static_cast<size_t>(a)] / 3.0;
        add(c[0], c[1], c[2]);
    }
    d.mean /= static_cast<double>(std::max<size_t>(n, 1));
    return d;
}

Distance tessera_distance(const tsr_surface* s, double z0, double z1) {
    size_t nv = 0, nf = 0;
    check(tsr_surface_counts(s, &nv, &nf, nullptr), "surface counts");
    const double* p = nullptr;
    const size_t* offsets = nullptr;
    const uint32_t* idx = nullptr;
    check(tsr_surface_arrays(s, &p, &offsets, &idx, nullptr), "arrays");
    std::vector<double> xyz(p, p + 3 * nv);
    std::vector<size_t> tris(idx, idx + offsets[nf]);
    return distance(xyz, tris, z0, z1);
}

// vtkVoxelContoursToSurfaceFilter's output: triangles (its contour filter
// writes triangles), also its closedness by edge counts.
Distance vtk_distance(vtkPolyData* pd, double z0, double z1, bool* closed) {
    std::vector<double> xyz(3 * static_cast<size_t>(pd->GetNumberOfPoints()));
    for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) pd->GetPoint(i, &xyz[3 * static_cast<size_t>(i)]);
    std::vector<size_t> tris;
    vtkIdType npts = 0;
    const vtkIdType* ids = nullptr;
    vtkCellArray* polys = pd->GetPolys();
    for (polys->InitTraversal(); polys->GetNextCell(npts, ids);)
        for (vtkIdType k = 1; k + 1 < npts; ++k)
            for (vtkIdType v : {ids[0], ids[k], ids[k + 1]}) tris.push_back(static_cast<size_t>(v));
    // Closed: every undirected edge used by exactly two triangles.
    std::vector<std::pair<size_t, size_t>> edges;
    for (size_t t = 0; t < tris.size(); t += 3)
        for (int e = 0; e < 3; ++e) {
            const size_t a = tris[t + static_cast<size_t>(e)], b = tris[t + static_cast<size_t>((e + 1) % 3)];
            edges.emplace_back(std::min(a, b), std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    *closed = !edges.empty();
    for (size_t i = 0; i < edges.size();) {
        size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        if (j - i != 2) *closed = false;
        i = j;
    }
    return distance(xyz, tris, z0, z1);
}

// VmRSS or VmHWM of this process in MiB.
double status_mib(const char* field) {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(field, 0) == 0) return std::strtod(line.c_str() + std::strlen(field) + 1, nullptr) / 1024.0;
    return 0;
}

// Peak memory of one run of `what` ("tessera" or "vtk") on `threads`
// threads, MiB above what the input holds: this program run again.
double peak_mib(const char* self, const char* what, int threads, size_t slices) {
    char cmd[512];
    std::snprintf(cmd, sizeof cmd, "%s --slices %zu --measure %s --threads %d", self, slices, what, threads);
    FILE* p = popen(cmd, "r");
    if (!p) return -1;
    double mib = -1;
    if (std::fscanf(p, "%lf", &mib) != 1) mib = -1;
    pclose(p);
    return mib;
}

#ifdef TESSERA_HAVE_TETGEN
// TetGen's tetrahedralize("pYQ") of surface `s` (one facet per triangle);
// returns the mesh as a tsr_tetmesh (orientation fixed to Tessera's).
tsr_tetmesh* tetgen_of(const tsr_surface* s) {
    size_t nv = 0, nf = 0;
    check(tsr_surface_counts(s, &nv, &nf, nullptr), "surface counts");
    const double* p = nullptr;
    const size_t* offsets = nullptr;
    const uint32_t* idx = nullptr;
    check(tsr_surface_arrays(s, &p, &offsets, &idx, nullptr), "arrays");
    tetgenio in, out;
    in.firstnumber = 0;
    in.numberofpoints = static_cast<int>(nv);
    in.pointlist = new REAL[3 * nv];
    std::copy(p, p + 3 * nv, in.pointlist);
    in.numberoffacets = static_cast<int>(nf);
    in.facetlist = new tetgenio::facet[nf];
    for (size_t f = 0; f < nf; ++f) {
        tetgenio::facet& fa = in.facetlist[f];
        tetgenio::init(&fa);
        fa.numberofpolygons = 1;
        fa.polygonlist = new tetgenio::polygon[1];
        tetgenio::init(&fa.polygonlist[0]);
        fa.polygonlist[0].numberofvertices = 3;
        fa.polygonlist[0].vertexlist = new int[3];
        for (size_t k = 0; k < 3; ++k) fa.polygonlist[0].vertexlist[k] = static_cast<int>(idx[offsets[f] + k]);
    }
    tetrahedralize(const_cast<char*>("pYQ"), &in, &out);
    std::vector<uint32_t> t(4 * static_cast<size_t>(out.numberoftetrahedra));
    for (size_t i = 0; i < t.size(); ++i) t[i] = static_cast<uint32_t>(out.tetrahedronlist[i] - out.firstnumber);
    tsr_tetmesh_options o = tsr_tetmesh_options_default();
    o.fix_orientation = 1;
    tsr_tetmesh* m = nullptr;
    check(tsr_tetmesh_create(out.pointlist, static_cast<size_t>(out.numberofpoints), t.data(),
                             static_cast<size_t>(out.numberoftetrahedra), &o, &m),
          "TetGen's mesh");
    return m;
}
#endif

void tet_row(const char* what, double seconds, const tsr_tile_tet_checks& c) {
    std::printf("  %-40s %10.4f %10zu %8zu %10.3f %8s\n", what, seconds, c.tets, c.steiner_points, c.min_dihedral,
                c.passed ? "yes" : "NO");
}

// Times the tets between slices of `surface` (the tiling of `stack`).
void bench_tets(const tsr_polygon_stack* stack, const tsr_surface* surface, int runs) {
    double t_tessera[2] = {1e300, 1e300}, t_tetgen = 1e300;
    tsr_tetmesh* ours = nullptr;
    tsr_tetmesh* theirs = nullptr;
    for (int r = 0; r < runs; ++r) {
        for (int threads_now : {1, 2}) {
            check(tsr_set_num_threads(static_cast<uint32_t>(threads_now)), "threads");
            char label[64];
            std::snprintf(label, sizeof label, "Tessera tsr_tile_tets, %d thread(s)", threads_now);
            t_tessera[threads_now - 1] = std::min(t_tessera[threads_now - 1], best_of(1, label, [&] {
                                                      tsr_tetmesh_free(ours);
                                                      ours = nullptr;
                                                      check(tsr_tile_tets(stack, surface, nullptr, &ours),
                                                            "tsr_tile_tets");
                                                  }));
            std::printf("\n");
        }
#ifdef TESSERA_HAVE_TETGEN
        t_tetgen = std::min(t_tetgen, best_of(1, "TetGen tetrahedralize(\"pYQ\")", [&] {
                                tsr_tetmesh_free(theirs);
                                theirs = tetgen_of(surface);
                            }));
        std::printf("\n");
#endif
    }
    tsr_tile_tet_checks c{};
    check(tsr_tile_tet_check(surface, ours, &c), "tsr_tile_tet_check");
    std::printf("\n  %-40s %10s %10s %8s %10s %8s\n", "tets between slices", "time (s)", "tets", "Steiner",
                "min dihed", "valid");
    tet_row("Tessera tsr_tile_tets, 1 thread", t_tessera[0], c);
    tet_row("Tessera tsr_tile_tets, 2 threads", t_tessera[1], c);
    if (theirs) {
        tsr_tile_tet_checks g{};
        check(tsr_tile_tet_check(surface, theirs, &g), "tsr_tile_tet_check");
        tet_row("TetGen tetrahedralize(\"pYQ\")", t_tetgen, g);
        std::printf("\n  ratio TetGen / Tessera: %.2fx on 1 thread, %.2fx on 2 threads\n", t_tetgen / t_tessera[0],
                    t_tetgen / t_tessera[1]);
    }
    tsr_tetmesh_free(ours);
    tsr_tetmesh_free(theirs);
}

} // namespace

int main(int argc, char** argv) {
    size_t slices = 200;
    int runs = 3, threads = 1;
    std::string measure;
    bool tets = false;
    for (int i = 1; i < argc; ++i)
        if (std::string(argv[i]) == "--tets") {
            tets = true;
            for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
            --argc;
            break;
        }
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--slices") slices = parse_size(argv[i + 1], "--slices");
        else if (a == "--runs") runs = static_cast<int>(parse_size(argv[i + 1], "--runs"));
        else if (a == "--measure") measure = argv[i + 1];
        else if (a == "--threads") threads = static_cast<int>(parse_size(argv[i + 1], "--threads"));
        else {
            std::fprintf(stderr, "usage: %s [--slices N] [--runs N] [--tets]\n", argv[0]);
            return 2;
        }
    }
    tsr_grid* grid = swept_grid(slices);
    tsr_polygon_stack* stack = nullptr;
    check(tsr_grid_slices(grid, 2, 0.0, &stack), "tsr_grid_slices");
    tsr_grid_free(grid);
    vtkSmartPointer<vtkPolyData> contours = vtk_contours(stack);

    if (!measure.empty()) {
        check(tsr_set_num_threads(static_cast<uint32_t>(threads)), "threads");
        // Reset the peak (VmHWM) to the present RSS: the input's own peak
        // (the sampled volume, freed) is not the method's.
        { std::ofstream("/proc/self/clear_refs") << "5"; }
        const double before = status_mib("VmRSS:");
        if (measure == "tessera") {
            tsr_surface* s = nullptr;
            check(tsr_tile(stack, nullptr, &s), "tsr_tile");
            tsr_surface_free(s);
        } else {
            vtkNew<vtkVoxelContoursToSurfaceFilter> f;
            f->SetInputData(contours);
            f->Update();
        }
        std::printf("%.1f\n", status_mib("VmHWM:") - before);
        return 0;
    }

    size_t n_slices = 0, n_closed = 0, n_points = 0;
    check(tsr_polygon_stack_counts(stack, &n_slices, &n_closed, nullptr, &n_points), "counts");
    std::printf("tiling benchmark: %zu slices, %zu contours, %zu points (swept discs, 4 -> 1 -> 4 branching), "
                "best of %d; %s, VTK %s\n",
                n_slices, n_closed, n_points, runs, cpu_model().c_str(), vtkVersion::GetVTKVersion());

    double t_tessera[2] = {0, 0}, t_vtk = 1e300;
    tsr_surface* surface = nullptr;
    vtkSmartPointer<vtkPolyData> vtk_out;
    for (int r = 0; r < runs; ++r) {
        for (int threads_now : {1, 2}) {
            check(tsr_set_num_threads(static_cast<uint32_t>(threads_now)), "threads");
            char label[64];
            std::snprintf(label, sizeof label, "Tessera tsr_tile, %d thread(s)", threads_now);
            const double t = best_of(1, label, [&] {
                tsr_surface_free(surface);
                surface = nullptr;
                check(tsr_tile(stack, nullptr, &surface), "tsr_tile");
            });
            std::printf("\n");
            double& best = t_tessera[threads_now - 1];
            best = best == 0 ? t : std::min(best, t);
        }
        t_vtk = std::min(t_vtk, best_of(1, "VTK vtkVoxelContoursToSurfaceFilter", [&] {
                             vtkNew<vtkVoxelContoursToSurfaceFilter> f;
                             f->SetInputData(contours);
                             f->Update();
                             vtk_out = f->GetOutput();
                         }));
        std::printf("\n");
    }

    tsr_tile_checks c{};
    check(tsr_tile_check(surface, stack, TSR_TILE_ORIENTATION_CHECKED, &c), "tsr_tile_check");
    double z0 = 0, z1 = 0;
    check(tsr_polygon_stack_slice(stack, 0, &z0, nullptr), "slice");
    check(tsr_polygon_stack_slice(stack, n_slices - 1, &z1, nullptr), "slice");
    const Distance dt = tessera_distance(surface, z0, z1);
    bool vtk_closed = false;
    const Distance dv = vtk_distance(vtk_out, z0, z1, &vtk_closed);
    const double m_t1 = peak_mib(argv[0], "tessera", 1, slices), m_t2 = peak_mib(argv[0], "tessera", 2, slices);
    const double m_v = peak_mib(argv[0], "vtk", 1, slices);

    std::printf("\n  %-40s %10s %10s %8s %8s %12s %12s %10s\n", "", "time (s)", "triangles", "closed",
                "self-int", "max dist", "mean dist", "peak MiB");
    std::printf("  %-40s %10.4f %10zu %8s %8zu %12.4f %12.4f %10.1f\n", "Tessera tsr_tile, 1 thread", t_tessera[0],
                c.triangles, c.closed ? "yes" : "no", c.self_intersections, dt.max, dt.mean, m_t1);
    std::printf("  %-40s %10.4f %10zu %8s %8zu %12.4f %12.4f %10.1f\n", "Tessera tsr_tile, 2 threads", t_tessera[1],
                c.triangles, c.closed ? "yes" : "no", c.self_intersections, dt.max, dt.mean, m_t2);
    std::printf("  %-40s %10.4f %10lld %8s %8s %12.4f %12.4f %10.1f\n", "VTK vtkVoxelContoursToSurfaceFilter", t_vtk,
                static_cast<long long>(vtk_out->GetNumberOfPolys()), vtk_closed ? "yes" : "no", "-", dv.max, dv.mean,
                m_v);
    std::printf("\n  ratio VTK / Tessera: %.2fx on 1 thread, %.2fx on 2 threads; Tessera checks %s (Euler "
                "characteristic %lld, volume %.1f)\n",
                t_vtk / t_tessera[0], t_vtk / t_tessera[1], c.passed ? "passed" : "FAILED",
                static_cast<long long>(c.euler_characteristic), c.volume);
    if (tets) bench_tets(stack, surface, runs);
    tsr_surface_free(surface);
    tsr_polygon_stack_free(stack);
    return c.passed ? 0 : 1;
}
