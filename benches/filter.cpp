// filter: Gaussian smoothing (sigma = 2 voxels, radius factor 3: 13 taps) and
// the central-difference gradient on a 256^3 float Marschner-Lobb volume,
// Tessera (tsr_grid_gaussian, tsr_grid_gradient into a caller buffer) against
// VTK's vtkImageGaussianSmooth and vtkImageGradient (3D, HandleBoundaries),
// with 1 and 2 threads, in one run on the same input.
//
//   filter [--size N] [--runs N] [--points N] [--seed N]   (the last two ignored)
//
// Threads: Tessera via tsr_set_num_threads; VTK via SetNumberOfThreads on the
// filter with EnableSMP off (vtkMultiThreader, VTK 9.1's default for imaging).
// Both outputs are compared (Gaussian <= 1e-5, gradient <= 1e-6 of max |g|, as
// in tests/compare/compare_vtk_filter.cpp) before any ratio is printed.
// Bandwidth: the minimum traffic (Gaussian: read 4 + write 4 bytes per sample;
// gradient: 4 + 12) over the time, against a memcpy of the volume (read +
// write), on 1 thread and on 2 threads copying one half each.
#include <tessera.h>

#include "bench_common.hpp"

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkImageGaussianSmooth.h>
#include <vtkImageGradient.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkVersion.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace {

} // namespace

int main(int argc, char** argv) {
    size_t size = 256;
    int runs = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        const size_t v = std::strtoull(argv[i + 1], nullptr, 10);
        if (a == "--size") size = v;
        else if (a == "--runs") runs = static_cast<int>(v);
        else if (a != "--points" && a != "--seed") {
            std::fprintf(stderr, "usage: %s [--size N] [--runs N]\n", argv[0]);
            return 2;
        }
    }
    std::printf("filter benchmark: %zu^3 float Marschner-Lobb, best of %d; %s, VTK %s\n", size, runs,
                cpu_model().c_str(), vtkVersion::GetVTKVersion());
    tsr_grid* grid = nullptr;
    check(tsr_grid_create_marschner_lobb(size, &grid), "marschner_lobb");
    const float* values = nullptr;
    size_t n = 0;
    check(tsr_grid_values(grid, &values, &n), "values");
    double spacing[3];
    check(tsr_grid_spacing(grid, spacing), "spacing");

    vtkNew<vtkImageData> img;
    img->SetDimensions(static_cast<int>(size), static_cast<int>(size), static_cast<int>(size));
    img->SetSpacing(spacing);
    vtkNew<vtkFloatArray> arr;
    arr->SetNumberOfValues(static_cast<vtkIdType>(n));
    std::copy(values, values + n, arr->GetPointer(0));
    img->GetPointData()->SetScalars(arr);

    const double bytes = 4.0 * static_cast<double>(n);
    std::vector<float> copy(n, 0.0f);
    const double copy1 = best_of(runs, "memcpy, 1 thread", [&] { std::memcpy(copy.data(), values, 4 * n); });
    const double copy2 = best_of(runs, "memcpy, 2 threads (halves)", [&] {
        std::thread t([&] { std::memcpy(copy.data(), values, 2 * n); });
        std::memcpy(copy.data() + n / 2, values + n / 2, 4 * n - 2 * n);
        t.join();
    });
    const double copy_bw[2] = {2 * bytes / copy1 / 1e9, 2 * bytes / copy2 / 1e9};

    std::vector<float> grad(3 * n, 0.0f);
    struct Row { int threads; double t_gauss, v_gauss, t_grad, v_grad; };
    std::vector<Row> rows;
    double gauss_err = 0, grad_err = 0, grad_max = 0;
    for (int threads : {1, 2}) {
        check(tsr_set_num_threads(static_cast<uint32_t>(threads)), "threads");
        Row r{threads, 0, 0, 0, 0};
        char label[64];
        tsr_grid* smooth = nullptr;
        std::snprintf(label, sizeof label, "Tessera Gaussian, %d thread(s)", threads);
        r.t_gauss = best_of(runs, label, [&] {
            tsr_grid_free(smooth);
            smooth = nullptr;
            check(tsr_grid_gaussian(grid, std::array<double, 3>{2, 2, 2}.data(), nullptr, nullptr,
                                    nullptr, &smooth), "gaussian");
        });
        vtkNew<vtkImageGaussianSmooth> vg;
        vg->SetInputData(img);
        vg->SetDimensionality(3);
        vg->SetStandardDeviations(2, 2, 2);
        vg->SetRadiusFactors(3, 3, 3);
        vg->SetEnableSMP(false);
        vg->SetNumberOfThreads(threads);
        std::snprintf(label, sizeof label, "VTK Gaussian, %d thread(s)", threads);
        r.v_gauss = best_of(runs, label, [&] { vg->Modified(); vg->Update(); });
        const float* ref = static_cast<const float*>(vg->GetOutput()->GetPointData()->GetScalars()->GetVoidPointer(0));
        const float* mine = nullptr;
        size_t m = 0;
        check(tsr_grid_values(smooth, &mine, &m), "values");
        for (size_t i = 0; i < n; ++i) gauss_err = std::max(gauss_err, std::fabs(double(mine[i]) - ref[i]));
        tsr_grid_free(smooth);

        std::snprintf(label, sizeof label, "Tessera gradient, %d thread(s)", threads);
        r.t_grad = best_of(runs, label, [&] {
            check(tsr_grid_gradient(grid, TSR_GRADIENT_CENTRAL_DIFFERENCE, nullptr, grad.data(),
                                    grad.size(), nullptr, nullptr), "gradient");
        });
        vtkNew<vtkImageGradient> vd;
        vd->SetInputData(img);
        vd->SetDimensionality(3);
        vd->HandleBoundariesOn();
        vd->SetEnableSMP(false);
        vd->SetNumberOfThreads(threads);
        std::snprintf(label, sizeof label, "VTK gradient, %d thread(s)", threads);
        r.v_grad = best_of(runs, label, [&] { vd->Modified(); vd->Update(); });
        const double* dref = static_cast<const double*>(vd->GetOutput()->GetPointData()->GetScalars()->GetVoidPointer(0));
        for (size_t i = 0; i < 3 * n; ++i) {
            grad_err = std::max(grad_err, std::fabs(double(grad[i]) - dref[i]));
            grad_max = std::max(grad_max, std::fabs(dref[i]));
        }
        rows.push_back(r);
    }
    std::printf("agreement: Gaussian max |diff| %.3g (bound 1e-5), gradient %.3g (bound %.3g)\n",
                gauss_err, grad_err, 1e-6 * grad_max);
    if (gauss_err > 1e-5 || grad_err > 1e-6 * grad_max) {
        std::printf("FAILED: outputs disagree\n");
        return 1;
    }
    std::printf("copy bandwidth: %.1f GB/s (1 thread), %.1f GB/s (2 threads)\n\n", copy_bw[0], copy_bw[1]);
    std::printf("| threads | filter | Tessera s | VTK s | VTK / Tessera | Tessera GB/s | of copy |\n");
    std::printf("|--------:|--------|----------:|------:|--------------:|-------------:|--------:|\n");
    for (const Row& r : rows) {
        const double bw = copy_bw[r.threads - 1];
        const double g = 2 * bytes / r.t_gauss / 1e9, d = 4 * bytes / r.t_grad / 1e9;
        std::printf("| %d | Gaussian σ=2 | %.4f | %.4f | **%.2f×** | %.1f | %.0f %% |\n", r.threads,
                    r.t_gauss, r.v_gauss, r.v_gauss / r.t_gauss, g, 100 * g / bw);
        std::printf("| %d | gradient (central) | %.4f | %.4f | **%.2f×** | %.1f | %.0f %% |\n", r.threads,
                    r.t_grad, r.v_grad, r.v_grad / r.t_grad, d, 100 * d / bw);
    }
    tsr_grid_free(grid);
    return 0;
}
