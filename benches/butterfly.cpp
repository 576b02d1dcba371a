// butterfly: modified butterfly subdivision of a 20,000-triangle torus
// (100 x 100 quads, each split in two; every vertex of valence 6) to level 3,
// Tessera (tsr_subdivide_butterfly, 1 and 2 threads) against VTK 9.1's
// vtkButterflySubdivisionFilter (serial), in one run on the same mesh. Both
// produce the same vertices and triangles in the same order (VTK's points
// are float); the benchmark checks the vertex counts match.
//
//   butterfly [--size N] [--levels L] [--runs N]
#include <tessera.h>

#include "bench_common.hpp"

#include <vtkButterflySubdivisionFilter.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <cmath>
#include <cstring>
#include <vector>

int main(int argc, char** argv) {
    size_t n = 100, levels = 3;
    int runs = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--size")) n = parse_size(argv[i + 1], "--size");
        else if (!std::strcmp(argv[i], "--levels")) levels = parse_size(argv[i + 1], "--levels");
        else if (!std::strcmp(argv[i], "--runs")) runs = static_cast<int>(parse_size(argv[i + 1], "--runs"));
        else {
            std::fprintf(stderr, "usage: butterfly [--size N] [--levels L] [--runs N]\n");
            return 2;
        }
    }
    if (n < 3) {
        std::fprintf(stderr, "--size must be at least 3\n");
        return 2;
    }
    std::vector<double> positions;
    std::vector<uint32_t> triangles;
    auto id = [n](size_t i, size_t j) { return static_cast<uint32_t>((i % n) + n * (j % n)); };
    for (size_t j = 0; j < n; ++j)
        for (size_t i = 0; i < n; ++i) {
            const double u = 2.0 * M_PI * i / n, v = 2.0 * M_PI * j / n;
            positions.insert(positions.end(), {(2.0 + 0.7 * std::cos(v)) * std::cos(u),
                                               (2.0 + 0.7 * std::cos(v)) * std::sin(u), 0.7 * std::sin(v)});
            triangles.insert(triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            triangles.insert(triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    const size_t nv = n * n, nt = 2 * n * n;
    std::printf("butterfly: %zu-triangle torus to level %zu, best of %d (%s)\n", nt, levels, runs,
                cpu_model().c_str());

    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    for (size_t v = 0; v < nv; ++v) pts->InsertNextPoint(&positions[3 * v]);
    vtkNew<vtkCellArray> polys;
    for (size_t t = 0; t < nt; ++t) {
        const vtkIdType ids[3] = {triangles[3 * t], triangles[3 * t + 1], triangles[3 * t + 2]};
        polys->InsertNextCell(3, ids);
    }
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetPolys(polys);

    vtkIdType vtk_points = 0;
    const double vtk = best_of(runs, "vtkButterflySubdivisionFilter", [&] {
        vtkNew<vtkButterflySubdivisionFilter> f;
        f->SetInputData(pd);
        f->SetNumberOfSubdivisions(static_cast<int>(levels));
        f->Update();
        vtk_points = f->GetOutput()->GetNumberOfPoints();
    });
    double tessera[2] = {0.0, 0.0};
    size_t out_vertices = 0;
    for (uint32_t threads = 1; threads <= 2; ++threads) {
        check(tsr_set_num_threads(threads), "tsr_set_num_threads");
        const std::string label = "tsr_subdivide_butterfly, " + std::to_string(threads) + " thread(s)";
        tessera[threads - 1] = best_of(runs, label.c_str(), [&] {
            tsr_surface* s = nullptr;
            check(tsr_subdivide_butterfly(positions.data(), nv, triangles.data(), nt,
                                          static_cast<uint32_t>(levels), &s),
                  "tsr_subdivide_butterfly");
            check(tsr_surface_counts(s, &out_vertices, nullptr, nullptr), "tsr_surface_counts");
            tsr_surface_free(s);
        });
    }
    if (static_cast<size_t>(vtk_points) != out_vertices) {
        std::fprintf(stderr, "vertex counts differ: VTK %lld, Tessera %zu\n", static_cast<long long>(vtk_points),
                     out_vertices);
        return 1;
    }
    std::printf("  %zu output vertices; ratios (VTK time / Tessera time): %.2fx on 1 thread, %.2fx on 2\n",
                out_vertices, vtk / tessera[0], vtk / tessera[1]);
    return 0;
}
