// slices: marching squares on every z-slice of a float Marschner-Lobb volume
// (default 256^3) at iso 0.5: Tessera's tsr_grid_slices (all slices in one
// call, on 1 and 2 threads) against VTK 9.1's vtkMarchingSquares and
// vtkFlyingEdges2D run slice by slice, in one run on the same input.
//
//   slices [--size N] [--runs N]
//
// What is timed:
//  * Tessera: one tsr_grid_slices call on the 3D grid, from the samples to the
//    finished polygon stack (slice extraction, vertices, linking into ordered
//    polylines, all allocations) plus tsr_polygon_stack_free.
//  * VTK: the z-slices are first copied into 2D vtkImageData objects (not
//    timed; Tessera reads the 3D grid in place, which VTK's 2D filters
//    cannot); then, timed, Modified() + Update() of one filter per slice,
//    whose output is a vtkPolyData of points and 2-point line cells (no
//    polylines are linked). vtkMarchingSquares is serial and merges points
//    with a locator; vtkFlyingEdges2D threads with vtkSMPTools (the backend
//    is printed; vtkSMPTools::Initialize sets its thread count).
// Before any ratio is printed, all three must give the same total vertex and
// segment counts.
#include <tessera.h>

#include "bench_common.hpp"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges2D.h>
#include <vtkImageData.h>
#include <vtkMarchingSquares.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>
#include <vtkVersion.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace {

struct Totals {
    size_t points = 0, segments = 0;
};

Totals tessera_totals(const tsr_polygon_stack* s) {
    size_t n_closed = 0, n_open = 0, n_points = 0;
    check(tsr_polygon_stack_counts(s, nullptr, &n_closed, &n_open, &n_points), "counts");
    // Edges: n per closed contour, n - 1 per open one.
    return {n_points, n_points - n_open};
}

template <class Filter> Totals vtk_totals(std::vector<vtkSmartPointer<Filter>>& filters) {
    Totals t;
    for (auto& f : filters) {
        vtkPolyData* pd = f->GetOutput();
        t.points += static_cast<size_t>(pd->GetNumberOfPoints());
        vtkCellArray* lines = pd->GetLines();
        vtkIdType npts = 0;
        const vtkIdType* ids = nullptr;
        for (lines->InitTraversal(); lines->GetNextCell(npts, ids);) t.segments += static_cast<size_t>(npts - 1);
    }
    return t;
}

} // namespace

int main(int argc, char** argv) {
    size_t size = 256;
    int runs = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--size") size = parse_size(argv[i + 1], "--size");
        else if (a == "--runs") runs = static_cast<int>(parse_size(argv[i + 1], "--runs"));
        else {
            std::fprintf(stderr, "usage: %s [--size N] [--runs N]\n", argv[0]);
            return 2;
        }
    }
    const double iso = 0.5;
    std::printf("slices benchmark: every z-slice of %zu^3 float Marschner-Lobb at iso %.1f, best of %d; %s, "
                "VTK %s, vtkSMPTools backend %s\n",
                size, iso, runs, cpu_model().c_str(), vtkVersion::GetVTKVersion(), vtkSMPTools::GetBackend());
    tsr_grid* grid = nullptr;
    check(tsr_grid_create_marschner_lobb(size, &grid), "marschner_lobb");
    const float* values = nullptr;
    size_t n = 0;
    check(tsr_grid_values(grid, &values, &n), "values");
    double origin[3], spacing[3];
    check(tsr_grid_origin(grid, origin), "origin");
    check(tsr_grid_spacing(grid, spacing), "spacing");

    // The z-slices as 2D images (not timed).
    const size_t plane = size * size;
    std::vector<vtkSmartPointer<vtkImageData>> images;
    for (size_t k = 0; k < size; ++k) {
        auto img = vtkSmartPointer<vtkImageData>::New();
        img->SetDimensions(static_cast<int>(size), static_cast<int>(size), 1);
        img->SetOrigin(origin[0], origin[1], origin[2] + static_cast<double>(k) * spacing[2]);
        img->SetSpacing(spacing);
        vtkNew<vtkFloatArray> arr;
        arr->SetNumberOfValues(static_cast<vtkIdType>(plane));
        std::copy(values + k * plane, values + (k + 1) * plane, arr->GetPointer(0));
        img->GetPointData()->SetScalars(arr);
        images.push_back(img);
    }
    std::vector<vtkSmartPointer<vtkMarchingSquares>> ms;
    std::vector<vtkSmartPointer<vtkFlyingEdges2D>> fe;
    for (auto& img : images) {
        auto m = vtkSmartPointer<vtkMarchingSquares>::New();
        m->SetInputData(img);
        m->SetValue(0, iso);
        ms.push_back(m);
        auto f = vtkSmartPointer<vtkFlyingEdges2D>::New();
        f->SetInputData(img);
        f->SetValue(0, iso);
        f->ComputeScalarsOff();
        fe.push_back(f);
    }

    struct Row {
        int threads;
        double tessera, fe;
    };
    std::vector<Row> rows;
    Totals t_tot;
    for (int threads : {1, 2}) {
        check(tsr_set_num_threads(static_cast<uint32_t>(threads)), "threads");
        vtkSMPTools::Initialize(threads);
        char label[80];
        Row r{threads, 0, 0};
        std::snprintf(label, sizeof label, "Tessera tsr_grid_slices, %d thread(s)", threads);
        r.tessera = best_of(runs, label, [&] {
            tsr_polygon_stack* s = nullptr;
            check(tsr_grid_slices(grid, 2, iso, &s), "tsr_grid_slices");
            t_tot = tessera_totals(s);
            tsr_polygon_stack_free(s);
        });
        std::snprintf(label, sizeof label, "VTK vtkFlyingEdges2D, %d thread(s)", threads);
        r.fe = best_of(runs, label, [&] {
            for (auto& f : fe) {
                f->Modified();
                f->Update();
            }
        });
        rows.push_back(r);
    }
    const double t_ms = best_of(runs, "VTK vtkMarchingSquares (serial)", [&] {
        for (auto& m : ms) {
            m->Modified();
            m->Update();
        }
    });
    const Totals m_tot = vtk_totals(ms), f_tot = vtk_totals(fe);
    std::printf("totals: Tessera %zu vertices / %zu segments, vtkMarchingSquares %zu / %zu, "
                "vtkFlyingEdges2D %zu / %zu\n",
                t_tot.points, t_tot.segments, m_tot.points, m_tot.segments, f_tot.points, f_tot.segments);
    if (t_tot.points != m_tot.points || t_tot.points != f_tot.points || t_tot.segments != m_tot.segments ||
        t_tot.segments != f_tot.segments) {
        std::printf("FAILED: the outputs disagree\n");
        return 1;
    }
    std::printf("\n| threads | Tessera s | vtkFlyingEdges2D s | FE2D / Tessera | vtkMarchingSquares s (serial) | "
                "MS / Tessera |\n");
    std::printf("|--------:|----------:|-------------------:|---------------:|------------------------------:|"
                "-------------:|\n");
    for (const Row& r : rows) {
        std::printf("| %d | %.4f | %.4f | **%.2f×** | %.4f | **%.2f×** |\n", r.threads, r.tessera, r.fe,
                    r.fe / r.tessera, t_ms, t_ms / r.tessera);
    }
    tsr_grid_free(grid);
    return 0;
}
