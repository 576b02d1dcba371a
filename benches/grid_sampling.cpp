// grid_sampling: trilinear sampling of a Marschner-Lobb volume at random
// points, Tessera (tsr_grid_sample_batch) against VTK's vtkImageInterpolator
// (Interpolate(point, &value) per point), with 1 and 2 threads, in one run on
// the same input.
//
//   grid_sampling [--points N] [--size N] [--runs N] [--seed N]
//
// Defaults: 256^3 float volume, 10,000,000 points uniform in the domain, best
// of 3 runs. Tessera's thread count is set with tsr_set_num_threads; VTK runs a
// plain loop for 1 thread and vtkSMPTools::For after vtkSMPTools::Initialize(2)
// for 2. The outputs are compared (max |tessera - vtk| must stay within the
// bound derived in tests/compare/compare_vtk_interpolator.cpp: VTK quantises
// positions to 2^-16 voxel, Tessera computes in float) and checksummed, so no
// side can be optimised away and a fast wrong answer fails the run.
#include <tessera.h>

#include "bench_common.hpp"

#include <vtkImageData.h>
#include <vtkImageInterpolator.h>
#include <vtkNew.h>
#include <vtkSMPTools.h>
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
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace {

struct Agreement {
    double max_diff = 0.0;
    double checksum_tessera = 0.0;
    double checksum_vtk = 0.0;
};

Agreement compare(const std::vector<float>& t, const std::vector<double>& v) {
    Agreement a;
    for (size_t i = 0; i < t.size(); ++i) {
        a.max_diff = std::max(a.max_diff, std::fabs(static_cast<double>(t[i]) - v[i]));
        a.checksum_tessera += static_cast<double>(t[i]);
        a.checksum_vtk += v[i];
    }
    return a;
}

} // namespace

int main(int argc, char** argv) {
    size_t n_points = 10000000, size = 256, seed = 20240611;
    int runs = 3;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if ((a == "--points" || a == "--size" || a == "--runs" || a == "--seed") && i + 1 < argc) {
            const size_t v = parse_size(argv[++i], a.c_str());
            if (a == "--points") n_points = v;
            if (a == "--size") size = v;
            if (a == "--runs") runs = static_cast<int>(v);
            if (a == "--seed") seed = v;
        } else {
            std::fprintf(stderr, "usage: %s [--points N] [--size N] [--runs N] [--seed N]\n", argv[0]);
            return 2;
        }
    }

    std::printf("machine: %ld online CPUs (nproc), hardware_concurrency %u, CPU: %s\n",
                sysconf(_SC_NPROCESSORS_ONLN), std::thread::hardware_concurrency(), cpu_model().c_str());
    std::printf("Tessera %s; VTK %s, vtkSMPTools backend: %s\n", tsr_version_string(),
                vtkVersion::GetVTKVersion(), vtkSMPTools::GetBackend());
    std::printf("input: Marschner-Lobb %zu^3 float, %zu points uniform in [-1,1]^3 (seed %zu), "
                "trilinear, clamp; best of %d runs\n\n",
                size, n_points, seed, runs);

    tsr_grid* grid = nullptr;
    check(tsr_grid_create_marschner_lobb(size, &grid), "tsr_grid_create_marschner_lobb");
    std::array<size_t, 3> dims{};
    std::array<double, 3> origin{}, spacing{};
    const float* values = nullptr;
    size_t count = 0;
    check(tsr_grid_dims(grid, dims.data()), "tsr_grid_dims");
    check(tsr_grid_origin(grid, origin.data()), "tsr_grid_origin");
    check(tsr_grid_spacing(grid, spacing.data()), "tsr_grid_spacing");
    check(tsr_grid_values(grid, &values, &count), "tsr_grid_values");

    // The agreement bound of tests/compare (a): 3*D*2^-17 + 3u(M + 3D) + 16*2^-53*M.
    double D = 0.0, M = 0.0;
    const size_t nx = dims[0], nxy = dims[0] * dims[1];
    for (size_t k = 0; k < dims[2]; ++k) {
        for (size_t j = 0; j < dims[1]; ++j) {
            for (size_t i = 0; i < dims[0]; ++i) {
                const size_t idx = i + nx * j + nxy * k;
                const double x = values[idx];
                M = std::max(M, std::fabs(x));
                if (i + 1 < dims[0]) D = std::max(D, std::fabs(values[idx + 1] - x));
                if (j + 1 < dims[1]) D = std::max(D, std::fabs(values[idx + nx] - x));
                if (k + 1 < dims[2]) D = std::max(D, std::fabs(values[idx + nxy] - x));
            }
        }
    }
    const double bound = 3.0 * D * std::ldexp(1.0, -17) + 3.0 * std::ldexp(1.0, -24) * (M + 3.0 * D) +
                         16.0 * std::ldexp(1.0, -53) * M;

    std::vector<double> pts(3 * n_points);
    {
        std::mt19937_64 rng(seed);
        std::array<std::uniform_real_distribution<double>, 3> coord;
        for (size_t a = 0; a < 3; ++a) {
            coord[a] = std::uniform_real_distribution<double>(
                origin[a], origin[a] + spacing[a] * static_cast<double>(dims[a] - 1));
        }
        for (size_t i = 0; i < n_points; ++i) {
            for (size_t a = 0; a < 3; ++a) pts[3 * i + a] = coord[a](rng);
        }
    }

    vtkNew<vtkImageData> image;
    image->SetDimensions(static_cast<int>(dims[0]), static_cast<int>(dims[1]), static_cast<int>(dims[2]));
    image->SetOrigin(origin.data());
    image->SetSpacing(spacing.data());
    image->AllocateScalars(VTK_FLOAT, 1);
    std::copy(values, values + count, static_cast<float*>(image->GetScalarPointer()));
    vtkNew<vtkImageInterpolator> interp;
    interp->SetInterpolationModeToLinear();
    interp->SetBorderModeToClamp();
    interp->Initialize(image);
    interp->Update();

    tsr_sample_options linear = tsr_sample_options_default();
    linear.reconstruction = TSR_RECON_LINEAR;

    std::vector<float> t1(n_points), t2(n_points);
    std::vector<double> v1(n_points), v2(n_points);
    size_t outside1 = 1, outside2 = 1, vtk_outside = 0;

    std::printf("timings:\n");
    check(tsr_set_num_threads(1), "tsr_set_num_threads(1)");
    const double ts1 = best_of(runs, "Tessera, 1 thread", [&] {
        check(tsr_grid_sample_batch(grid, &linear, pts.data(), n_points, t1.data(), nullptr, nullptr, &outside1),
              "tsr_grid_sample_batch");
    });
    check(tsr_set_num_threads(2), "tsr_set_num_threads(2)");
    const double ts2 = best_of(runs, "Tessera, 2 threads", [&] {
        check(tsr_grid_sample_batch(grid, &linear, pts.data(), n_points, t2.data(), nullptr, nullptr, &outside2),
              "tsr_grid_sample_batch");
    });

    vtkImageInterpolator* ip = interp;
    const double vs1 = best_of(runs, "VTK, 1 thread (loop)", [&] {
        size_t out = 0;
        for (size_t i = 0; i < n_points; ++i) {
            out += ip->Interpolate(&pts[3 * i], &v1[i]) ? 0u : 1u;
        }
        vtk_outside = out;
    });
    vtkSMPTools::Initialize(2);
    std::printf("  (vtkSMPTools::Initialize(2): GetEstimatedNumberOfThreads() = %d)\n",
                vtkSMPTools::GetEstimatedNumberOfThreads());
    const double vs2 = best_of(runs, "VTK, 2 threads (SMP For)", [&] {
        auto body = [&](vtkIdType begin, vtkIdType end) {
            for (vtkIdType i = begin; i < end; ++i) {
                const size_t k = static_cast<size_t>(i);
                ip->Interpolate(&pts[3 * k], &v2[k]);
            }
        };
        vtkSMPTools::For(0, static_cast<vtkIdType>(n_points), body);
    });

    const Agreement a1 = compare(t1, v1);
    const Agreement a2 = compare(t2, v2);
    const bool deterministic = std::memcmp(t1.data(), t2.data(), n_points * sizeof(float)) == 0;
    const bool vtk_same = std::memcmp(v1.data(), v2.data(), n_points * sizeof(double)) == 0;
    std::printf("\nagreement: max |tessera - vtk| = %.3g (1 thread), %.3g (2 threads); bound %.3g "
                "(D = %.4g, M = %.4g)\n",
                a1.max_diff, a2.max_diff, bound, D, M);
    std::printf("checksums: tessera %.9f / %.9f, vtk %.9f / %.9f; tessera 1T == 2T bitwise: %s; "
                "vtk 1T == 2T: %s; outside: tessera %zu/%zu, vtk %zu\n\n",
                a1.checksum_tessera, a2.checksum_tessera, a1.checksum_vtk, a2.checksum_vtk,
                deterministic ? "yes" : "NO", vtk_same ? "yes" : "NO", outside1, outside2, vtk_outside);

    const double mp = static_cast<double>(n_points) / 1e6;
    std::printf("| threads | Tessera s | VTK s   | Tessera Mpts/s | VTK Mpts/s | VTK/Tessera |\n");
    std::printf("|--------:|----------:|--------:|---------------:|-----------:|------------:|\n");
    std::printf("| %7d | %9.4f | %7.4f | %14.1f | %10.1f | %10.2fx |\n", 1, ts1, vs1, mp / ts1, mp / vs1, vs1 / ts1);
    std::printf("| %7d | %9.4f | %7.4f | %14.1f | %10.1f | %10.2fx |\n", 2, ts2, vs2, mp / ts2, mp / vs2, vs2 / ts2);

    tsr_grid_free(grid);
    const bool ok = a1.max_diff <= bound && a2.max_diff <= bound && deterministic && vtk_same &&
                    outside1 == 0 && outside2 == 0 && vtk_outside == 0;
    if (!ok) {
        std::fprintf(stderr, "\ngrid_sampling: the outputs do not agree; the timings are not comparable\n");
        return 1;
    }
    return 0;
}
