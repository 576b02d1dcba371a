// isosurface: marching cubes on a float Marschner-Lobb volume (default 256^3)
// at iso 0.5: Tessera's tsr_isosurface against VTK 9.1's vtkFlyingEdges3D,
// vtkSynchronizedTemplates3D and vtkMarchingCubes, on 1 and 2 threads, in one
// run on the same samples. Tessera runs twice: with its default face rule
// (the asymptotic decider) and in VTK's mode (TSR_AMBIGUOUS_VTK: VTK's case
// table, the same triangles as vtkFlyingEdges3D).
//
//   isosurface [--size N] [--runs N]
//
// What is timed: from the samples to the finished triangle mesh with unit
// normals (one vertex per crossed edge, normals from central differences),
// including every allocation and the release of the result. VTK reads a
// vtkImageData wrapping a copy of the same floats (made once, not timed);
// scalars are not interpolated to the output (ComputeScalarsOff). Tessera
// writes double positions and normals (VTK float). vtkSMPTools::Initialize
// sets VTK's thread count for vtkFlyingEdges3D (backend printed);
// vtkMarchingCubes and (in VTK 9.1, as a vtkPolyDataAlgorithm without a
// piece request) vtkSynchronizedTemplates3D run serially.
#include <tessera.h>

#include "bench_common.hpp"
#include "bench_vtk.hpp"

#include <vtkFlyingEdges3D.h>
#include <vtkMarchingCubes.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSynchronizedTemplates3D.h>
#include <vtkVersion.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>

namespace {

// best_of for a filter run returning its triangle count, printing the rate.
double timed(int runs, const char* label, const std::function<size_t()>& body) {
    size_t triangles = 0;
    const double best = best_of(runs, label, [&] { triangles = body(); });
    std::printf("  %34s %zu triangles, %.1f Mtri/s\n", "", triangles,
                static_cast<double>(triangles) / best * 1e-6);
    return best;
}

template <class Filter>
size_t run_vtk(Filter* f) {
    f->Modified();
    f->Update();
    return static_cast<size_t>(f->GetOutput()->GetNumberOfPolys());
}

} // namespace

int main(int argc, char** argv) {
    size_t n = 256;
    int runs = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--size")) n = parse_size(argv[i + 1], "--size");
        else if (!std::strcmp(argv[i], "--runs")) runs = static_cast<int>(parse_size(argv[i + 1], "--runs"));
        else {
            std::fprintf(stderr, "usage: isosurface [--size N] [--runs N]\n");
            return 2;
        }
    }
    std::printf("isosurface: Marschner-Lobb %zu^3 float, iso 0.5, normals on; best of %d\n", n, runs);
    std::printf("CPU: %s; Tessera %s; VTK %s; vtkSMPTools backend %s\n", cpu_model().c_str(),
                tsr_version_string(), vtkVersion::GetVTKVersion(), vtkSMPTools::GetBackend());

    tsr_grid* grid = nullptr;
    check(tsr_grid_create_marschner_lobb(n, &grid), "tsr_grid_create_marschner_lobb");
    const vtkSmartPointer<vtkImageData> image = vtk_image(grid_view(grid));

    vtkNew<vtkFlyingEdges3D> fe;
    fe->SetInputData(image);
    fe->SetValue(0, 0.5);
    fe->ComputeNormalsOn();
    fe->ComputeScalarsOff();
    vtkNew<vtkSynchronizedTemplates3D> st;
    st->SetInputData(image);
    st->SetValue(0, 0.5);
    st->ComputeNormalsOn();
    st->ComputeScalarsOff();
    vtkNew<vtkMarchingCubes> mc;
    mc->SetInputData(image);
    mc->SetValue(0, 0.5);
    mc->ComputeNormalsOn();
    mc->ComputeScalarsOff();

    auto tessera = [&](uint32_t rule) {
        tsr_isosurface_options options = tsr_isosurface_options_default();
        options.ambiguous_faces = rule;
        tsr_surface* s = nullptr;
        check(tsr_isosurface(grid, 0.5, &options, &s), "tsr_isosurface");
        size_t nf = 0;
        check(tsr_surface_counts(s, nullptr, &nf, nullptr), "counts");
        tsr_surface_free(s);
        return nf;
    };

    double serial_mc = 0.0;
    for (uint32_t threads : {1u, 2u}) {
        std::printf("%u thread(s)\n", threads);
        check(tsr_set_num_threads(threads), "tsr_set_num_threads");
        vtkSMPTools::Initialize(static_cast<int>(threads));
        const double t = timed(runs, "Tessera tsr_isosurface", [&] { return tessera(TSR_AMBIGUOUS_DECIDER); });
        const double v = timed(runs, "Tessera, VTK mode", [&] { return tessera(TSR_AMBIGUOUS_VTK); });
        const double f = timed(runs, "vtkFlyingEdges3D", [&] { return run_vtk(fe.Get()); });
        const double s = timed(runs, "vtkSynchronizedTemplates3D", [&] { return run_vtk(st.Get()); });
        if (threads == 1) serial_mc = timed(runs, "vtkMarchingCubes (serial)", [&] { return run_vtk(mc.Get()); });
        std::printf("  ratios (VTK time / Tessera time): FlyingEdges3D %.2fx, SynchronizedTemplates3D "
                    "%.2fx, MarchingCubes %.2fx; FlyingEdges3D / Tessera VTK mode %.2fx\n",
                    f / t, s / t, serial_mc / t, f / v);
    }
    tsr_grid_free(grid);
    return 0;
}
