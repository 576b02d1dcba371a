// recon_sampling: tricubic reconstruction of a Marschner-Lobb volume at random
// points, Tessera against VTK, with 1 and 2 threads, in one run on the same
// input:
//  * Catmull-Rom: Tessera tsr_sampler (TSR_PRESET_CATMULL_ROM, clamp) with
//    tsr_sampler_sample_batch, against vtkImageInterpolator in cubic mode with
//    the clamp border (Interpolate(point, &value) per point).
//  * Interpolating cubic B-spline: Tessera tsr_sampler
//    (TSR_PRESET_INTERPOLATING_BSPLINE; direct and TSR_EVAL_LINEAR_FETCH
//    evaluation), against vtkImageBSplineInterpolator (degree 3, mirror
//    border) over coefficients precomputed by vtkImageBSplineCoefficients
//    (degree 3, mirror border, float output). The prefilters (Tessera's
//    sampler creation, VTK's coefficient filter) are timed separately and
//    excluded from the per-point figures.
//
//   recon_sampling [--points N] [--size N] [--runs N] [--seed N]
//
// Defaults: 256^3 float volume, 10,000,000 points uniform in the domain (the
// generator of grid_sampling), best of 3 runs. Each round times every
// configuration once (Tessera and VTK, 1 and 2 threads, interleaved), so that
// load from other processes on a shared machine hits both sides alike. Tessera's thread count is set
// with tsr_set_num_threads; VTK runs a plain loop for 1 thread and
// vtkSMPTools::For after vtkSMPTools::Initialize(2) for 2 (its coefficient
// filter runs with EnableSMP off on vtkMultiThreader, SetNumberOfThreads(1|2)). The outputs are
// compared within the a priori bounds derived in tests/compare/
// compare_vtk_cubic.cpp and compare_vtk_bspline.cpp (VTK quantises positions
// to 2^-16 voxel; Tessera computes in double and rounds to float; the
// B-spline's coefficients are float on both sides), so a fast wrong answer
// fails the run.
#include <tessera.h>

#include "bench_common.hpp"

#include <vtkImageBSplineCoefficients.h>
#include <vtkImageBSplineInterpolator.h>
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

// One timed configuration: `setup` (untimed, e.g. the thread count) then `body`.
struct Config {
    std::string label;
    std::function<void()> setup, body;
    std::vector<double> times;
    double best = 1e300;
};

// Runs every configuration once per round, `runs` rounds, so that all of them
// see the same conditions on a shared machine; keeps the best time of each.
void run_interleaved(int runs, std::vector<Config>& configs) {
    for (int r = 0; r < runs; ++r) {
        for (Config& c : configs) {
            if (c.setup) c.setup();
            const auto t0 = std::chrono::steady_clock::now();
            c.body();
            const auto t1 = std::chrono::steady_clock::now();
            const double t = std::chrono::duration<double>(t1 - t0).count();
            c.times.push_back(t);
            c.best = std::min(c.best, t);
        }
    }
    for (const Config& c : configs) {
        std::printf("  %-40s", c.label.c_str());
        for (double t : c.times) std::printf(" %8.4f s", t);
        std::printf("   best %.4f s\n", c.best);
    }
    std::fflush(stdout);
}

double max_diff(const std::vector<float>& t, const std::vector<double>& v) {
    double m = 0.0;
    for (size_t i = 0; i < t.size(); ++i) m = std::max(m, std::fabs(static_cast<double>(t[i]) - v[i]));
    return m;
}

// Constants of a cubic kernel from tsr_kernel_weights (see compare_vtk_cubic):
// W = max sum|w|, E = max sum|e| (first derivative on differences),
// F = max sum|d1|, G = max sum|g| (second derivative on differences).
struct KernelConstants {
    double W = 0.0, E = 0.0, F = 0.0, G = 0.0;
};

KernelConstants kernel_constants(const tsr_kernel& k) {
    KernelConstants c;
    for (int s = 0; s <= 20000; ++s) {
        double w[4], d1[4], d2[4];
        check(tsr_kernel_weights(&k, s / 20000.0, w, d1, d2), "tsr_kernel_weights");
        double sw = 0.0, sd = 0.0, se = 0.0, sg = 0.0, c1 = 0.0, c2 = 0.0;
        for (int i = 0; i < 4; ++i) {
            sw += std::fabs(w[i]);
            sd += std::fabs(d1[i]);
            if (i < 3) {
                c1 += d1[i];
                c2 += d2[i];
                se += std::fabs(c1);
                sg += std::fabs(c2);
            }
        }
        c.W = std::max(c.W, sw);
        c.E = std::max(c.E, se);
        c.F = std::max(c.F, sd);
        c.G = std::max(c.G, sg);
    }
    c.W *= 1.0 + 1e-6;
    c.E *= 1.0 + 1e-6;
    c.F *= 1.0 + 1e-6;
    c.G *= 1.0 + 1e-6;
    return c;
}

// Largest |value| and largest adjacent difference per axis of a volume.
struct Extremes {
    double max_abs = 0.0;
    std::array<double, 3> d{};
};

template <class T> Extremes extremes(const T* v, const std::array<size_t, 3>& dims) {
    Extremes e;
    const size_t nx = dims[0], nxy = dims[0] * dims[1];
    for (size_t k = 0; k < dims[2]; ++k) {
        for (size_t j = 0; j < dims[1]; ++j) {
            for (size_t i = 0; i < dims[0]; ++i) {
                const size_t idx = i + nx * j + nxy * k;
                const double x = static_cast<double>(v[idx]);
                e.max_abs = std::max(e.max_abs, std::fabs(x));
                if (i + 1 < dims[0]) e.d[0] = std::max(e.d[0], std::fabs(static_cast<double>(v[idx + 1]) - x));
                if (j + 1 < dims[1]) e.d[1] = std::max(e.d[1], std::fabs(static_cast<double>(v[idx + nx]) - x));
                if (k + 1 < dims[2]) e.d[2] = std::max(e.d[2], std::fabs(static_cast<double>(v[idx + nxy]) - x));
            }
        }
    }
    return e;
}

// The a priori bound of compare_vtk_cubic / compare_vtk_bspline for data with
// extremes `e` (samples or coefficients) and kernel constants `k`: quantisation
// to 2^-16 (first and second order) plus `extra`.
double quantisation_bound(const Extremes& e, const KernelConstants& k) {
    const double h = std::ldexp(1.0, -17);
    const double dmax = std::max({e.d[0], e.d[1], e.d[2]});
    return h * k.W * k.W * k.E * (e.d[0] + e.d[1] + e.d[2]) +
           0.5 * h * h * (3.0 * k.G * k.W * k.W + 6.0 * k.E * k.F * k.W) * dmax;
}

struct Row {
    std::string what;
    int threads;
    double tessera_s, vtk_s;
};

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
    std::printf("Tessera %s; VTK %s, vtkSMPTools backend: %s\n", tsr_version_string(), vtkVersion::GetVTKVersion(),
                vtkSMPTools::GetBackend());
    std::printf("input: Marschner-Lobb %zu^3 float, %zu points uniform in [-1,1]^3 (seed %zu); "
                "Catmull-Rom (clamp) and interpolating cubic B-spline (mirror); best of %d runs\n\n",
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

    tsr_kernel catmull = tsr_kernel_default(), ibs = tsr_kernel_default();
    check(tsr_kernel_preset(TSR_PRESET_CATMULL_ROM, &catmull), "tsr_kernel_preset(CATMULL_ROM)");
    check(tsr_kernel_preset(TSR_PRESET_INTERPOLATING_BSPLINE, &ibs), "tsr_kernel_preset(INTERPOLATING_BSPLINE)");
    tsr_sampler_options direct = tsr_sampler_options_default();
    direct.outside = TSR_OUTSIDE_CLAMP;
    tsr_sampler_options fetch = direct;
    fetch.evaluation = TSR_EVAL_LINEAR_FETCH;

    std::vector<Row> rows;
    // The 1-thread VTK figures are plain loops; vtkSMPTools runs the 2-thread ones.
    vtkSMPTools::Initialize(2);
    std::printf("vtkSMPTools::Initialize(2): GetEstimatedNumberOfThreads() = %d\n", vtkSMPTools::GetEstimatedNumberOfThreads());
    std::printf("each round runs every configuration once (interleaved); best of %d rounds\n\n", runs);
    bool ok = true;
    const double u = std::ldexp(1.0, -24);
    std::vector<float> t1(n_points), t2(n_points), f1(n_points), f2(n_points);
    std::vector<double> v1(n_points), v2(n_points);
    size_t t_out1 = 1, t_out2 = 1, f_out1 = 1, f_out2 = 1, v_out = 1;

    auto threads = [](uint32_t n) { return [n] { check(tsr_set_num_threads(n), "tsr_set_num_threads"); }; };
    auto vtk_configs = [&](vtkAbstractImageInterpolator* ip, const std::string& name) {
        return std::vector<Config>{
            {name + ", 1 thread (loop)", nullptr,
             [&, ip] {
                 size_t out = 0;
                 for (size_t i = 0; i < n_points; ++i) {
                     out += ip->Interpolate(&pts[3 * i], &v1[i]) ? 0u : 1u;
                 }
                 v_out = out;
             }, {}, 1e300},
            {name + ", 2 threads (SMP For)", nullptr,
             [&, ip] {
                 vtkSMPTools::For(0, static_cast<vtkIdType>(n_points), [&](vtkIdType begin, vtkIdType end) {
                     for (vtkIdType i = begin; i < end; ++i) {
                         const size_t k = static_cast<size_t>(i);
                         ip->Interpolate(&pts[3 * k], &v2[k]);
                     }
                 });
             }, {}, 1e300}};
    };
    auto tessera_configs = [&](const tsr_sampler* smp, const tsr_sampler_options* o, const std::string& name,
                               std::vector<float>& out1, std::vector<float>& out2, size_t& n1, size_t& n2) {
        return std::vector<Config>{
            {name + ", 1 thread", threads(1),
             [&, smp, o] {
                 check(tsr_sampler_sample_batch(smp, o, pts.data(), n_points, out1.data(), nullptr, nullptr, nullptr, &n1),
                       "tsr_sampler_sample_batch");
             }, {}, 1e300},
            {name + ", 2 threads", threads(2),
             [&, smp, o] {
                 check(tsr_sampler_sample_batch(smp, o, pts.data(), n_points, out2.data(), nullptr, nullptr, nullptr, &n2),
                       "tsr_sampler_sample_batch");
             }, {}, 1e300}};
    };
    auto agreement = [&](const char* what, double bound, const std::vector<float>& a1, const std::vector<float>& a2,
                         size_t t_outside) {
        const double d1 = max_diff(a1, v1), d2 = max_diff(a2, v2);
        const bool det = std::memcmp(a1.data(), a2.data(), n_points * sizeof(float)) == 0;
        const bool vdet = std::memcmp(v1.data(), v2.data(), n_points * sizeof(double)) == 0;
        std::printf("  agreement (%s): max |tessera - vtk| = %.3g (1 thread), %.3g (2 threads); bound %.3g; "
                    "tessera 1T == 2T bitwise: %s; vtk 1T == 2T: %s; outside: tessera %zu, vtk %zu\n",
                    what, d1, d2, bound, det ? "yes" : "NO", vdet ? "yes" : "NO", t_outside, v_out);
        ok = ok && d1 <= bound && d2 <= bound && det && vdet && t_outside == 0 && v_out == 0;
    };
    auto append = [](std::vector<Config>& to, std::vector<Config> from) {
        for (Config& c : from) to.push_back(std::move(c));
    };

    // --- Catmull-Rom.
    {
        const Extremes e = extremes(values, dims);
        const KernelConstants k = kernel_constants(catmull);
        const double w3m = k.W * k.W * k.W * e.max_abs;
        const double bound = quantisation_bound(e, k) + u * w3m + 256.0 * std::ldexp(1.0, -53) * w3m;
        std::printf("tricubic Catmull-Rom (bound %.3g: 2^-17 W^2 E (Dx+Dy+Dz) + ..., D = %.4g %.4g %.4g):\n", bound,
                    e.d[0], e.d[1], e.d[2]);
        tsr_sampler* s = nullptr;
        check(tsr_sampler_create(grid, &catmull, &s), "tsr_sampler_create(catmull-rom)");
        vtkNew<vtkImageInterpolator> interp;
        interp->SetInterpolationModeToCubic();
        interp->SetBorderModeToClamp();
        interp->Initialize(image);
        interp->Update();
        std::vector<Config> cs = tessera_configs(s, &direct, "Tessera", t1, t2, t_out1, t_out2);
        append(cs, vtk_configs(interp, "VTK cubic"));
        run_interleaved(runs, cs);
        agreement("Catmull-Rom", bound, t1, t2, t_out1 + t_out2);
        rows.push_back({"Catmull-Rom", 1, cs[0].best, cs[2].best});
        rows.push_back({"Catmull-Rom", 2, cs[1].best, cs[3].best});
        tsr_sampler_free(s);
        std::printf("\n");
    }

    // --- Interpolating B-spline.
    {
        std::printf("interpolating cubic B-spline, prefilters (excluded from the per-point figures):\n");
        tsr_sampler* s = nullptr;
        auto create = [&] {
            tsr_sampler_free(s);
            s = nullptr;
            check(tsr_sampler_create(grid, &ibs, &s), "tsr_sampler_create(interpolating b-spline)");
        };
        vtkNew<vtkImageBSplineCoefficients> coef;
        coef->SetInputData(image);
        coef->SetSplineDegree(3);
        coef->SetBorderModeToMirror();
        coef->SetOutputScalarTypeToFloat();
        // This VTK build enables vtkSMPTools in image filters by default
        // (GetEnableSMP() is true with the TBB backend); for a clean 1- and
        // 2-thread comparison run it on vtkMultiThreader with 1 and 2 threads.
        std::printf("  (vtkImageBSplineCoefficients: EnableSMP is %s by default; timed with EnableSMP off and "
                    "SetNumberOfThreads(1|2))\n",
                    coef->GetEnableSMP() ? "on" : "off");
        coef->SetEnableSMP(false);
        vtkImageBSplineCoefficients* cf = coef;
        auto vtk_threads = [cf](int n) {
            return [cf, n] {
                cf->SetNumberOfThreads(n);
                cf->Modified();
            };
        };
        std::vector<Config> pre{{"Tessera sampler creation, 1 thread", threads(1), create, {}, 1e300},
                                {"Tessera sampler creation, 2 threads", threads(2), create, {}, 1e300},
                                {"VTK vtkImageBSplineCoefficients, 1 thr.", vtk_threads(1), [cf] { cf->Update(); }, {}, 1e300},
                                {"VTK vtkImageBSplineCoefficients, 2 thr.", vtk_threads(2), [cf] { cf->Update(); }, {}, 1e300}};
        run_interleaved(runs, pre);
        vtkImageData* coefficients = coef->GetOutput();

        // Bound (compare_vtk_bspline): quantisation with VTK's float
        // coefficients' differences, + 2uC (Tessera's float coefficients and
        // value) + u(54M + C) (VTK's float passes) + noise; linear fetches blend
        // in float: + 3u(C + 3D) (convex combination of trilinear fetches).
        const Extremes ec = extremes(static_cast<const float*>(coefficients->GetScalarPointer()), dims);
        const double M = extremes(values, dims).max_abs, C = ec.max_abs;
        const KernelConstants k = kernel_constants(ibs);
        const double dmax = std::max({ec.d[0], ec.d[1], ec.d[2]});
        const double bound = quantisation_bound(ec, k) + 2.0 * u * C + u * (54.0 * M + C) +
                             256.0 * std::ldexp(1.0, -53) * 27.0 * M;
        const double bound_fetch = bound + 3.0 * u * (C + 3.0 * dmax);
        std::printf("  (bound %.3g, linear fetch %.3g; C = max |coefficient| = %.4g, D = %.4g %.4g %.4g)\n\n", bound,
                    bound_fetch, C, ec.d[0], ec.d[1], ec.d[2]);

        vtkNew<vtkImageBSplineInterpolator> interp;
        interp->SetSplineDegree(3);
        interp->SetBorderModeToMirror();
        interp->Initialize(coefficients);
        interp->Update();

        std::printf("interpolating cubic B-spline, per point:\n");
        std::vector<Config> cs = tessera_configs(s, &direct, "Tessera direct", t1, t2, t_out1, t_out2);
        append(cs, tessera_configs(s, &fetch, "Tessera linear fetch", f1, f2, f_out1, f_out2));
        append(cs, vtk_configs(interp, "VTK B-spline"));
        run_interleaved(runs, cs);
        agreement("B-spline, direct", bound, t1, t2, t_out1 + t_out2);
        agreement("B-spline, linear fetch", bound_fetch, f1, f2, f_out1 + f_out2);
        std::printf("\n");
        rows.push_back({"B-spline prefilter", 1, pre[0].best, pre[2].best});
        rows.push_back({"B-spline prefilter", 2, pre[1].best, pre[3].best});
        rows.push_back({"B-spline, direct", 1, cs[0].best, cs[4].best});
        rows.push_back({"B-spline, direct", 2, cs[1].best, cs[5].best});
        rows.push_back({"B-spline, linear fetch", 1, cs[2].best, cs[4].best});
        rows.push_back({"B-spline, linear fetch", 2, cs[3].best, cs[5].best});
        tsr_sampler_free(s);
    }

    const double mp = static_cast<double>(n_points) / 1e6;
    const double mv = static_cast<double>(count) / 1e6;
    std::printf("| kernel (Tessera evaluation) | threads | Tessera s | VTK s   | Tessera Mpts/s | VTK Mpts/s "
                "| VTK/Tessera | Tessera Mpts/s/core | VTK Mpts/s/core |\n");
    std::printf("|:----------------------------|--------:|----------:|--------:|---------------:|-----------:"
                "|------------:|--------------------:|----------------:|\n");
    for (const Row& r : rows) {
        // Prefilters: millions of voxels per second.
        const double m = r.what == "B-spline prefilter" ? mv : mp;
        std::printf("| %-27s | %7d | %9.4f | %7.4f | %14.2f | %10.2f | %10.2fx | %19.2f | %15.2f |\n",
                    r.what.c_str(), r.threads, r.tessera_s, r.vtk_s, m / r.tessera_s, m / r.vtk_s,
                    r.vtk_s / r.tessera_s, m / r.tessera_s / r.threads, m / r.vtk_s / r.threads);
    }
    std::printf("(prefilter rows: M voxels/s of the %zu^3 volume; VTK/Tessera > 1: Tessera is faster)\n", size);

    tsr_grid_free(grid);
    if (!ok) {
        std::fprintf(stderr, "\nrecon_sampling: the outputs do not agree; the timings are not comparable\n");
        return 1;
    }
    return 0;
}
