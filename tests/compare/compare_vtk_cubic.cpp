// compare_vtk_cubic: Tessera's tricubic Catmull-Rom sampler (tsr_sampler with
// TSR_PRESET_CATMULL_ROM, TSR_OUTSIDE_CLAMP) against VTK 9's
// vtkImageInterpolator in cubic mode with the clamp border, on the
// Marschner-Lobb signal sampled on 41^3 vertices, at 100,000 random points.
//
// What VTK computes (VTK 9.1, Imaging/Core/vtkImageInterpolator.cxx,
// vtkImageInterpolatorInternals.h and vtkAbstractImageInterpolator.cxx, read in
// the source):
//  * Kernel: vtkTricubicInterpWeights(F, f) sets, for the taps at offsets
//    -1, 0, 1, 2,  F[0] = -f/2 (f-1)^2,  F[1] = ((3f-2) f/2 - 1)(f-1),
//    F[2] = -((3f-4) f - 1) f/2,  F[3] = f^2/2 (f-1).  Expanded these are
//    (-f^3 + 2f^2 - f)/2, (3f^3 - 5f^2 + 2)/2, (-3f^3 + 4f^2 + f)/2 and
//    (f^3 - f^2)/2: exactly Catmull-Rom, i.e. Keys' cubic with v = -0.5
//    (BC-spline B = 0, C = 0.5). The test checks this against
//    tsr_kernel_weights(TSR_PRESET_CATMULL_ROM) at 1001 fractions (to 8 ulps).
//    The weights and the sum are in double (Interpolate(point, &value) uses
//    the F = double instantiation); x is summed first, then y, then z. Along
//    an axis with one sample, or whose quantised fraction is exactly 0, only
//    the central tap is used (weight 1).
//  * Position: t = (x - origin) / spacing in double, as Tessera, then
//    vtkInterpolationMath::Floor(t, f) adds the bias 1.5*2^36 (+2^-17, which is
//    half an ulp of the bias and rounds away, ties to even), so t is rounded to
//    the nearest multiple of 2^-16 voxel: |q - t| <= 2^-17 on each axis.
//  * Border (clamp mode, SetBorderModeToClamp): every tap index is clamped into
//    [0, n-1] (vtkInterpolationMath::Clamp), i.e. the edge sample is repeated,
//    which is what Tessera's sampler does for non-B-spline kernels. (VTK's
//    mirror mode reflects about the edge sample, period 2(n-1), and its repeat
//    mode wraps, period n; they are not used here.) Points are accepted when
//    they lie inside the bounds (with a small tolerance).
//
// Tolerance, derived from the data and the kernel (all printed):
//  * Quantisation. On each axis, d/dalpha sum_i delta_i s_i = sum_i e_i (s_{i+1} - s_i)
//    with e_i = -sum_{m<=i} delta_m (the derivative weights delta sum to 0), so
//    |df/dalpha_a| <= W^2 * E * D_a, where W = max_alpha sum|omega_i| (1.25 for
//    Catmull-Rom: its negative lobes) bounds the other two axes' weights,
//    E = max_alpha sum|e_i| (1.5) and D_a is the largest difference of adjacent
//    samples along axis a (the clamp border repeats the edge: 0 difference).
//    Moving each axis by <= h = 2^-17 voxel changes the value by at most
//    h W^2 E (D_x + D_y + D_z), plus a second-order term
//    h^2/2 (3 G W^2 + 6 E F W) max(D) with G = max sum|g_i| for the second
//    derivative weights written on differences and F = max sum|delta_i|
//    (W, E, F, G are computed from tsr_kernel_weights on a fine grid).
//  * Rounding: Tessera sums in double and rounds to float once:
//    <= u |f| <= u W^3 M (u = 2^-24, M = max |sample|); both double sums add
//    <= 128 * 2^-53 * W^3 * M.
//  * A tighter per-point bound is asserted as well: with the double model's
//    gradient g at t (per voxel) and VTK's q,
//    sum_a |g_a||q_a - t_a| + |q - t|_1^2 / 2 * max(G W^2, E F W) max(D) + rounding.
//  * The model is checked on its own, too: VTK must equal a double-precision
//    Catmull-Rom evaluation at q = round(t, 2^-16) to <= 128 * 2^-53 W^3 M, and
//    Tessera one at t to <= u W^3 M + 128 * 2^-53 W^3 M.
//  * Sample positions: at the 8 corners and 1,000 grid vertices both must
//    reproduce the float sample exactly.
//  * The test can fail: the measured maximum must be nonzero (VTK's
//    quantisation is visible), and Tessera with Keys v = -0.75 and with the
//    approximating cubic B-spline must each exceed the bound by more than 10x.
#include <tessera.h>

#include "compare_common.hpp"

#include <vtkImageData.h>
#include <vtkImageInterpolator.h>
#include <vtkNew.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {

// Catmull-Rom h(x) (Keys v = -0.5) and h'(x), written independently of both libraries.
double catmull_rom(double x) {
    const double t = std::fabs(x);
    if (t < 1.0) return (1.5 * t - 2.5) * t * t + 1.0;
    if (t < 2.0) return ((-0.5 * t + 2.5) * t - 4.0) * t + 2.0;
    return 0.0;
}

double catmull_rom_derivative(double x) {
    const double t = std::fabs(x), sign = x < 0.0 ? -1.0 : 1.0;
    if (t < 1.0) return sign * (4.5 * t - 5.0) * t;
    if (t < 2.0) return sign * ((-1.5 * t + 5.0) * t - 4.0);
    return 0.0;
}

struct ModelSample {
    double value = 0.0;
    std::array<double, 3> gradient{}; // per voxel
};

// Tricubic Catmull-Rom and its gradient in double at structured position t,
// clamp border, with Tessera's cell convention (the last cell with alpha = 1
// at the far face); VTK's convention (cell n-1, alpha = 0 there) gives the
// same value.
ModelSample tricubic_double(const Volume& v, const std::array<double, 3>& t) {
    std::array<long, 3> c{};
    std::array<std::array<double, 4>, 3> w{}, d{};
    for (size_t a = 0; a < 3; ++a) {
        const double cells = static_cast<double>(v.dims[a] - 1);
        const double ta = std::min(std::max(t[a], 0.0), cells);
        double fl = std::floor(ta);
        if (fl >= cells) fl = cells - 1;
        c[a] = static_cast<long>(fl);
        const double alpha = ta - fl;
        for (int o = 0; o < 4; ++o) {
            w[a][static_cast<size_t>(o)] = catmull_rom(alpha - (o - 1));
            d[a][static_cast<size_t>(o)] = catmull_rom_derivative(alpha - (o - 1));
        }
    }
    auto idx = [&](size_t a, size_t o) {
        const long i = std::min(std::max(c[a] + static_cast<long>(o) - 1, 0L), static_cast<long>(v.dims[a]) - 1);
        return static_cast<size_t>(i);
    };
    ModelSample m;
    for (size_t z = 0; z < 4; ++z) {
        for (size_t y = 0; y < 4; ++y) {
            for (size_t x = 0; x < 4; ++x) {
                const double s = v.at(idx(0, x), idx(1, y), idx(2, z));
                m.value += w[0][x] * w[1][y] * w[2][z] * s;
                m.gradient[0] += d[0][x] * w[1][y] * w[2][z] * s;
                m.gradient[1] += w[0][x] * d[1][y] * w[2][z] * s;
                m.gradient[2] += w[0][x] * w[1][y] * d[2][z] * s;
            }
        }
    }
    return m;
}

std::vector<float> tessera_sample(const tsr_grid* grid, const tsr_kernel& kernel, const std::vector<double>& pts,
                                  size_t* n_outside) {
    tsr_sampler* sampler = nullptr;
    check_status(tsr_sampler_create(grid, &kernel, &sampler), "tsr_sampler_create");
    tsr_sampler_options opts = tsr_sampler_options_default();
    opts.outside = TSR_OUTSIDE_CLAMP;
    const size_t n = pts.size() / 3;
    std::vector<float> out(n);
    check_status(tsr_sampler_sample_batch(sampler, &opts, pts.data(), n, out.data(), nullptr, nullptr, nullptr,
                                          n_outside),
                 "tsr_sampler_sample_batch");
    tsr_sampler_free(sampler);
    return out;
}

} // namespace

int main() {
    std::printf("Tessera %s tricubic Catmull-Rom vs VTK vtkImageInterpolator (cubic, clamp)\n",
                tsr_version_string());
    tsr_grid* grid = nullptr;
    check_status(tsr_grid_create_marschner_lobb(41, &grid), "tsr_grid_create_marschner_lobb");
    Volume v;
    check_status(tsr_grid_dims(grid, v.dims.data()), "tsr_grid_dims");
    check_status(tsr_grid_origin(grid, v.origin.data()), "tsr_grid_origin");
    check_status(tsr_grid_spacing(grid, v.spacing.data()), "tsr_grid_spacing");
    check_status(tsr_grid_values(grid, &v.values, &v.count), "tsr_grid_values");

    tsr_kernel catmull = tsr_kernel_default();
    check_status(tsr_kernel_preset(TSR_PRESET_CATMULL_ROM, &catmull), "tsr_kernel_preset(CATMULL_ROM)");

    // --- The kernel VTK uses is Catmull-Rom.
    {
        double worst = 0.0;
        for (int s = 0; s <= 1000; ++s) {
            const double f = s / 1000.0;
            double w[4];
            check_status(tsr_kernel_weights(&catmull, f, w, nullptr, nullptr), "tsr_kernel_weights");
            const double fm1 = f - 1, fd2 = f * 0.5, ft3 = f * 3; // vtkTricubicInterpWeights, verbatim
            const double vtk_w[4] = {-fd2 * fm1 * fm1, ((ft3 - 2) * fd2 - 1) * fm1, -((ft3 - 4) * f - 1) * fd2,
                                     f * fd2 * fm1};
            for (int i = 0; i < 4; ++i) worst = std::max(worst, std::fabs(w[i] - vtk_w[i]));
        }
        std::printf("\nmax |tsr_kernel_weights(Catmull-Rom) - vtkTricubicInterpWeights| over 1001 fractions = %.3g\n",
                    worst);
        // Weights are O(1) and the two libraries evaluate the cubics in different
        // orders: a few ulps of 1 (8 * 2^-52 = 1.8e-15) apart at most.
        expect(worst <= 8.0 * std::ldexp(1.0, -52),
               "VTK's cubic weights are Catmull-Rom's (Keys v = -0.5) to 8 ulps of 1");
    }

    // --- Data- and kernel-derived constants of the bound.
    std::array<double, 3> D{};
    double M = 0.0;
    for (size_t k = 0; k < v.dims[2]; ++k) {
        for (size_t j = 0; j < v.dims[1]; ++j) {
            for (size_t i = 0; i < v.dims[0]; ++i) {
                const double x = v.at(i, j, k);
                M = std::max(M, std::fabs(x));
                if (i + 1 < v.dims[0]) D[0] = std::max(D[0], std::fabs(v.at(i + 1, j, k) - x));
                if (j + 1 < v.dims[1]) D[1] = std::max(D[1], std::fabs(v.at(i, j + 1, k) - x));
                if (k + 1 < v.dims[2]) D[2] = std::max(D[2], std::fabs(v.at(i, j, k + 1) - x));
            }
        }
    }
    const KernelConstants kc = kernel_constants(catmull);
    const double h = std::ldexp(1.0, -17), u = std::ldexp(1.0, -24);
    const double Dmax = std::max({D[0], D[1], D[2]});
    const double W3M = kc.W * kc.W * kc.W * M;
    const double quant = h * kc.W * kc.W * kc.E * (D[0] + D[1] + D[2]);
    const double second = 0.5 * h * h * (3.0 * kc.G * kc.W * kc.W + 6.0 * kc.E * kc.F * kc.W) * Dmax;
    const double float_allowance = u * W3M;
    const double double_allowance = 128.0 * std::ldexp(1.0, -53) * W3M;
    const double bound = quant + second + float_allowance + 2.0 * double_allowance;
    std::printf("grid %zux%zux%zu, origin (%g, %g, %g), spacing %.17g\n", v.dims[0], v.dims[1], v.dims[2],
                v.origin[0], v.origin[1], v.origin[2], v.spacing[0]);
    std::printf("D = max adjacent |difference| per axis = (%.6g, %.6g, %.6g), M = max |sample| = %.6g\n", D[0], D[1],
                D[2], M);
    std::printf("Catmull-Rom constants: W = max sum|w| = %.6f, E = max sum|e| = %.6f, F = max sum|d1| = %.6f, "
                "G = max sum|g| = %.6f\n",
                kc.W, kc.E, kc.F, kc.G);
    std::printf("bound = 2^-17 W^2 E (Dx+Dy+Dz) (%.4g) + second order (%.2g) + u W^3 M (%.3g) "
                "+ 2 * 128*2^-53 W^3 M (%.2g) = %.6g\n",
                quant, second, float_allowance, 2.0 * double_allowance, bound);

    // --- Points: 100,000 uniform in the domain (fixed seed), 8 corners, 1,000 vertices.
    const size_t n_random = 100000;
    std::mt19937_64 rng(0xC0B1C2026ULL);
    std::array<std::uniform_real_distribution<double>, 3> coord;
    std::array<double, 3> hi{};
    for (size_t a = 0; a < 3; ++a) {
        hi[a] = v.origin[a] + v.spacing[a] * static_cast<double>(v.dims[a] - 1);
        coord[a] = std::uniform_real_distribution<double>(v.origin[a], hi[a]);
    }
    std::vector<double> pts;
    std::vector<size_t> vertex_index; // sample index of each vertex point
    pts.reserve(3 * (n_random + 1008));
    for (size_t i = 0; i < n_random; ++i) {
        for (size_t a = 0; a < 3; ++a) pts.push_back(coord[a](rng));
    }
    for (int c = 0; c < 8; ++c) {
        std::array<size_t, 3> ijk{};
        for (size_t a = 0; a < 3; ++a) {
            const bool up = ((c >> a) & 1) != 0;
            pts.push_back(up ? hi[a] : v.origin[a]);
            ijk[a] = up ? v.dims[a] - 1 : 0;
        }
        vertex_index.push_back(ijk[0] + v.dims[0] * (ijk[1] + v.dims[1] * ijk[2]));
    }
    for (int i = 0; i < 1000; ++i) {
        std::array<size_t, 3> ijk{};
        for (size_t a = 0; a < 3; ++a) {
            ijk[a] = static_cast<size_t>(rng() % v.dims[a]);
            pts.push_back(v.origin[a] + static_cast<double>(ijk[a]) * v.spacing[a]);
        }
        vertex_index.push_back(ijk[0] + v.dims[0] * (ijk[1] + v.dims[1] * ijk[2]));
    }
    const size_t n = pts.size() / 3;

    // --- Tessera.
    size_t t_outside = 1;
    const std::vector<float> tsr = tessera_sample(grid, catmull, pts, &t_outside);

    // --- VTK.
    vtkNew<vtkImageData> image;
    image->SetDimensions(static_cast<int>(v.dims[0]), static_cast<int>(v.dims[1]), static_cast<int>(v.dims[2]));
    image->SetOrigin(v.origin.data());
    image->SetSpacing(v.spacing.data());
    image->AllocateScalars(VTK_FLOAT, 1);
    std::copy(v.values, v.values + v.count, static_cast<float*>(image->GetScalarPointer()));
    vtkNew<vtkImageInterpolator> interp;
    interp->SetInterpolationModeToCubic();
    interp->SetBorderModeToClamp();
    interp->Initialize(image);
    interp->Update();
    std::vector<double> vtk(n);
    size_t vtk_inside = 0;
    for (size_t i = 0; i < n; ++i) {
        vtk_inside += interp->Interpolate(&pts[3 * i], &vtk[i]) ? 1u : 0u;
    }
    std::printf("\n%zu points (%zu random, 8 corners, 1000 vertices); inside: tessera %zu, vtk %zu\n", n, n_random,
                n - t_outside, vtk_inside);
    expect(t_outside == 0 && vtk_inside == n, "every point is inside the domain for both libraries");

    // --- Agreement.
    const Diff d = difference(tsr, vtk);
    // Per-point bound: |grad f(t) . (q - t)| <= sum_a |g_a| |q_a - t_a| with the
    // model's gradient (per voxel) at t, plus |q - t|_1^2 / 2 times the bound on
    // the second derivatives, rounding and noise.
    const double hess_bound = std::max(kc.G * kc.W * kc.W, kc.E * kc.F * kc.W) * Dmax;
    double max_model_vtk = 0.0, max_model_tsr = 0.0, max_model_gap = 0.0, worst_ratio = 0.0, max_point_bound = 0.0;
    for (size_t i = 0; i < n; ++i) {
        std::array<double, 3> t{}, q{};
        for (size_t a = 0; a < 3; ++a) {
            t[a] = (pts[3 * i + a] - v.origin[a]) / v.spacing[a];
            q[a] = std::nearbyint(t[a] * 65536.0) / 65536.0; // round to 2^-16, ties to even
        }
        const ModelSample mq = tricubic_double(v, q), mt = tricubic_double(v, t);
        double first = 0.0, l1 = 0.0;
        for (size_t a = 0; a < 3; ++a) {
            first += std::fabs(mt.gradient[a]) * std::fabs(q[a] - t[a]);
            l1 += std::fabs(q[a] - t[a]);
        }
        const double pb = first + 0.5 * l1 * l1 * hess_bound + float_allowance + 2.0 * double_allowance;
        max_point_bound = std::max(max_point_bound, pb);
        worst_ratio = std::max(worst_ratio, std::fabs(static_cast<double>(tsr[i]) - vtk[i]) / pb);
        max_model_vtk = std::max(max_model_vtk, std::fabs(vtk[i] - mq.value));
        max_model_tsr = std::max(max_model_tsr, std::fabs(static_cast<double>(tsr[i]) - mt.value));
        max_model_gap = std::max(max_model_gap, std::fabs(mq.value - mt.value));
    }
    std::printf("\ncubic: max |tessera - vtk| = %.4g (at point %zu: %.9g vs %.17g), RMS = %.4g, a priori bound = %.4g "
                "(max/bound = %.2f)\n",
                d.max, d.worst, static_cast<double>(tsr[d.worst]), vtk[d.worst], d.rms, bound, d.max / bound);
    std::printf("       per-point bound |grad f|.|q - t| + ...: max over points %.4g, worst |diff| / bound = %.3f\n",
                max_point_bound, worst_ratio);
    std::printf("       max |vtk - catmull-rom(double) at q = round(t, 2^-16)| = %.3g (allowed %.3g)\n",
                max_model_vtk, double_allowance);
    std::printf("       max |tessera - catmull-rom(double) at t|               = %.3g (allowed %.3g)\n",
                max_model_tsr, float_allowance + double_allowance);
    std::printf("       max |model(q) - model(t)| (quantisation alone)         = %.3g (allowed %.3g)\n",
                max_model_gap, quant + second);
    expect(d.max <= bound, "cubic: max |tessera - vtk| <= a priori bound");
    expect(worst_ratio <= 1.0, "cubic: |tessera - vtk| <= per-point bound at every point");
    expect(d.max > 0.0, "cubic: the difference is nonzero (VTK's quantisation is visible)");
    expect(max_model_vtk <= double_allowance, "cubic: VTK equals double Catmull-Rom at the 2^-16-quantised position");
    expect(max_model_tsr <= float_allowance + double_allowance,
           "cubic: Tessera equals double Catmull-Rom at t within u W^3 M");
    expect(max_model_gap <= quant + second, "cubic: the quantisation effect stays within its derived part");

    // --- Sample positions reproduce the samples exactly.
    {
        size_t tsr_exact = 0, vtk_exact = 0;
        for (size_t k = 0; k < vertex_index.size(); ++k) {
            const size_t i = n_random + k;
            const float s = v.values[vertex_index[k]];
            tsr_exact += tsr[i] == s ? 1u : 0u;
            vtk_exact += vtk[i] == static_cast<double>(s) ? 1u : 0u;
        }
        std::printf("\nsample positions: tessera reproduces %zu of %zu samples exactly, vtk %zu\n", tsr_exact,
                    vertex_index.size(), vtk_exact);
        expect(tsr_exact == vertex_index.size(), "Tessera reproduces every sample at its position (bit-exact)");
        expect(vtk_exact == vertex_index.size(), "VTK reproduces every sample at its position (bit-exact)");
    }

    // --- Negative controls: other cubics must not match.
    {
        tsr_kernel keys75 = tsr_kernel_default();
        keys75.type = TSR_KERNEL_KEYS;
        keys75.v = -0.75;
        tsr_kernel bspline = tsr_kernel_default();
        check_status(tsr_kernel_preset(TSR_PRESET_B_SPLINE, &bspline), "tsr_kernel_preset(B_SPLINE)");
        size_t o1 = 0, o2 = 0;
        const Diff dk = difference(tessera_sample(grid, keys75, pts, &o1), vtk);
        const Diff db = difference(tessera_sample(grid, bspline, pts, &o2), vtk);
        std::printf("\nnegative controls: Keys v = -0.75 max diff %.4g (%.0f x bound), "
                    "approximating B-spline max diff %.4g (%.0f x bound)\n",
                    dk.max, dk.max / bound, db.max, db.max / bound);
        expect(dk.max > 10.0 * bound, "negative control: Keys v = -0.75 differs from VTK by > 10 x bound");
        expect(db.max > 10.0 * bound, "negative control: the cubic B-spline differs from VTK by > 10 x bound");

        // The border rule matters: VTK's mirror border (reflect about the edge
        // sample) is not Tessera's repeat-the-edge rule near the border.
        vtkNew<vtkImageInterpolator> mirrored;
        mirrored->SetInterpolationModeToCubic();
        mirrored->SetBorderModeToMirror();
        mirrored->Initialize(image);
        mirrored->Update();
        std::vector<double> vm(n);
        for (size_t i = 0; i < n; ++i) mirrored->Interpolate(&pts[3 * i], &vm[i]);
        const Diff dm = difference(tsr, vm);
        std::printf("negative control: VTK cubic with the MIRROR border, max diff %.4g (%.0f x bound)\n", dm.max,
                    dm.max / bound);
        expect(dm.max > 10.0 * bound, "negative control: VTK's mirror border differs near the border (> 10 x bound)");
    }

    tsr_grid_free(grid);
    std::printf("\n%s (%d failure%s)\n", failures ? "FAILED" : "PASSED", failures, failures == 1 ? "" : "s");
    return failures ? 1 : 0;
}
