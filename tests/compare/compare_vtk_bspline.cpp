// compare_vtk_bspline: Tessera's interpolating cubic B-spline (tsr_sampler with
// TSR_PRESET_INTERPOLATING_BSPLINE, and tsr_grid_bspline_coefficients) against
// VTK 9's vtkImageBSplineCoefficients (SplineDegree 3) followed by
// vtkImageBSplineInterpolator (SplineDegree 3), on the Marschner-Lobb signal
// sampled on 41^3 vertices, at 100,000 random points.
//
// What VTK computes (VTK 9.1, Imaging/Core/vtkImageBSplineCoefficients.cxx,
// vtkImageBSplineInternals.cxx, vtkImageBSplineInterpolator.cxx and
// vtkImageInterpolatorInternals.h, read in the source):
//  * Border modes. vtkImageBSplineCoefficients::SetBorderMode takes
//    VTK_IMAGE_BORDER_CLAMP (0, the default), VTK_IMAGE_BORDER_REPEAT (1) or
//    VTK_IMAGE_BORDER_MIRROR (2):
//      clamp  - the signal repeats its edge sample (Ruijters & Thevenaz 2010):
//               causal init c0 + sum z^(n+1) c[n], anticausal z/(z-1) c[N-1];
//      repeat - periodic, period N;
//      mirror - whole-sample symmetric, s[-k] = s[k], s[N-1+k] = s[N-1-k]
//               (period 2(N-1), Thevenaz's original code): causal init
//               sum_{n<28} z^n c[n] (horizon ceil(ln eps / ln|z|) = 28 for lines
//               longer than 16, else the exact mirrored sum), anticausal
//               z/(z^2-1) (z c[N-2] + c[N-1]).
//    The interpolators' border modes have the same names: Clamp clamps tap
//    indices into [0, n-1], Repeat wraps them, Mirror reflects them about the
//    edge sample (vtkInterpolationMath::Mirror, period 2(n-1), unless VTK is
//    built with VTK_IMAGE_BORDER_LEGACY_MIRROR).
//    Tessera's prefilter is the mirror one (pole sqrt(3) - 2, gain 6, exact
//    mirrored sum for lines of <= 30 samples, 30 terms otherwise), and its
//    sampler mirrors coefficient indices beyond the border. So VTK's MIRROR
//    mode is the same spline and the comparison covers the WHOLE domain; VTK's
//    default CLAMP mode is a different spline near the border (checked below:
//    it agrees only >= 10 samples inside).
//  * Arithmetic. The pole is sqrt(3) - 2 and the gain (1 - z)(1 - 1/z) = 6.
//    Each axis pass reads one line into a double buffer, filters it and stores
//    it in the output scalar type: with the default float output the
//    coefficients are rounded to float after each of the 3 passes, with
//    SetOutputScalarTypeToDouble() never. The interpolator locates the point as
//    vtkImageInterpolator does: t = (x - origin)/spacing, then Floor(t + 0, f)
//    rounds t to a multiple of 2^-16 (|q - t| <= 2^-17), and sums the 4^3 taps
//    with Thevenaz's degree-3 weights in double. vtkImageBSplineCoefficients::
//    Evaluate() evaluates the same spline without that quantisation.
//
// Tolerances (derived from the data, all printed):
//  * Let c be the coefficients (VTK, double, mirror), C = max |c|, D_a the
//    largest difference of adjacent coefficients along axis a, M = max |sample|,
//    u = 2^-24. The B-spline's weights are >= 0 and sum to 1 (W = 1), and its
//    derivative on differences has the quadratic B-spline's weights (E = 1), so
//    quantisation moves the value by <= 2^-17 (D_x + D_y + D_z) plus a second-
//    order term 2^-35 (3G + 6EF) max(D) / 2 (constants from tsr_kernel_weights).
//  * Tessera stores its coefficients as float (<= u C on the value: the weights
//    are a convex combination) and rounds the double sum to float (<= u C).
//  * Double-precision noise of both prefilters and sums: <= 256 * 2^-53 * 27 M
//    (27 M bounds every intermediate: the inverse filter's l1 gain is
//    sum_k sqrt(3)|z|^|k| = 3 per axis).
//    => a priori, Tessera vs VTK (double coefficients):
//       2^-17 (D_x+D_y+D_z) + second order + 2 u C + noise.
//    D bounds |df/dalpha| everywhere and is loose (here D_x = 0.72 while the
//    spline's steepest slope is far smaller), so this comes out just above
//    1e-5 (1.14e-5). The per-point bound is tight: with the double model's
//    gradient g (per voxel) at t and VTK's quantised position q,
//       |g_x||q_x - t_x| + |g_y||q_y - t_y| + |g_z||q_z - t_z|
//       + |q - t|_1^2 / 2 * max(G W^2, E F W) max(D) + 2 u C + noise
//    must hold at every point, and its maximum over the points must be
//    <= 1e-5: that is the 1e-5 agreement asserted (as is max |diff| <= 1e-5).
//  * VTK's float coefficients: the rounding after pass 1 (<= 3uM) is amplified
//    3x by each later pass, so they are off by <= u (9 + 9 + 54) ... precisely
//    <= u(54 M + C) from the double ones; that is added for that comparison.
//  * Coefficients: Tessera's must be VTK's double ones rounded to float:
//    |c_tsr - c_vtk| <= u |c_vtk| + noise, each.
//  * Against Evaluate() (no quantisation): 2 u C + noise.
//  * The test can fail: Tessera's approximating B-spline (no prefilter) and
//    VTK's clamp-border spline over the whole domain must both exceed the bound
//    by more than 10x.
#include <tessera.h>

#include "compare_common.hpp"

#include <vtkImageBSplineCoefficients.h>
#include <vtkImageBSplineInterpolator.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {

struct Geometry {
    std::array<size_t, 3> dims{};
    std::array<double, 3> origin{}, spacing{};
    size_t index(size_t i, size_t j, size_t k) const { return i + dims[0] * (j + dims[1] * k); }
};

// Whole-sample mirror of an index into [0, n) (n >= 2).
size_t mirror(long i, size_t n) {
    const long period = 2 * (static_cast<long>(n) - 1);
    long m = i % period;
    if (m < 0) m += period;
    return static_cast<size_t>(m < static_cast<long>(n) ? m : period - m);
}

// The cubic B-spline beta3(x) and its derivative, written independently of
// both libraries.
double beta3(double x) {
    const double t = std::fabs(x);
    if (t < 1.0) return 2.0 / 3.0 - t * t + 0.5 * t * t * t;
    if (t < 2.0) return (2.0 - t) * (2.0 - t) * (2.0 - t) / 6.0;
    return 0.0;
}

double beta3_derivative(double x) {
    const double t = std::fabs(x), sign = x < 0.0 ? -1.0 : 1.0;
    if (t < 1.0) return sign * (-2.0 * t + 1.5 * t * t);
    if (t < 2.0) return -sign * 0.5 * (2.0 - t) * (2.0 - t);
    return 0.0;
}

struct ModelSample {
    double value = 0.0;
    std::array<double, 3> gradient{}; // per voxel
};

// sum c[k] beta3(t - k) and its gradient in double at structured position t,
// mirrored indices.
ModelSample spline_double(const Geometry& g, const std::vector<double>& c, const std::array<double, 3>& t) {
    std::array<long, 3> base{};
    std::array<std::array<double, 4>, 3> w{}, d{};
    for (size_t a = 0; a < 3; ++a) {
        double fl = std::floor(t[a]);
        if (fl >= static_cast<double>(g.dims[a] - 1)) fl = static_cast<double>(g.dims[a] - 2);
        base[a] = static_cast<long>(fl) - 1;
        for (int o = 0; o < 4; ++o) {
            w[a][static_cast<size_t>(o)] = beta3(t[a] - (fl + o - 1));
            d[a][static_cast<size_t>(o)] = beta3_derivative(t[a] - (fl + o - 1));
        }
    }
    ModelSample m;
    for (size_t z = 0; z < 4; ++z) {
        const size_t kz = mirror(base[2] + static_cast<long>(z), g.dims[2]);
        for (size_t y = 0; y < 4; ++y) {
            const size_t ky = mirror(base[1] + static_cast<long>(y), g.dims[1]);
            for (size_t x = 0; x < 4; ++x) {
                const double s = c[g.index(mirror(base[0] + static_cast<long>(x), g.dims[0]), ky, kz)];
                m.value += w[0][x] * w[1][y] * w[2][z] * s;
                m.gradient[0] += d[0][x] * w[1][y] * w[2][z] * s;
                m.gradient[1] += w[0][x] * d[1][y] * w[2][z] * s;
                m.gradient[2] += w[0][x] * w[1][y] * d[2][z] * s;
            }
        }
    }
    return m;
}

// VTK's coefficients of `image` with the given border mode and output type.
std::vector<double> vtk_coefficients(vtkImageBSplineCoefficients* filter, vtkImageData* image, int border,
                                     bool as_double) {
    filter->SetInputData(image);
    filter->SetSplineDegree(3);
    filter->SetBorderMode(border);
    if (as_double) {
        filter->SetOutputScalarTypeToDouble();
    } else {
        filter->SetOutputScalarTypeToFloat();
    }
    filter->Update();
    vtkImageData* out = filter->GetOutput();
    const size_t n = static_cast<size_t>(out->GetNumberOfPoints());
    std::vector<double> c(n);
    if (as_double) {
        const double* p = static_cast<const double*>(out->GetScalarPointer());
        std::copy(p, p + n, c.begin());
    } else {
        const float* p = static_cast<const float*>(out->GetScalarPointer());
        std::copy(p, p + n, c.begin());
    }
    return c;
}

// vtkImageBSplineInterpolator (degree 3) over `coefficients` at every point;
// returns how many were inside.
size_t vtk_interpolate(vtkImageData* coefficients, int border, const std::vector<double>& pts,
                       std::vector<double>& out) {
    vtkNew<vtkImageBSplineInterpolator> interp;
    interp->SetSplineDegree(3);
    interp->SetBorderMode(border);
    interp->Initialize(coefficients);
    interp->Update();
    const size_t n = pts.size() / 3;
    out.assign(n, 0.0);
    size_t inside = 0;
    for (size_t i = 0; i < n; ++i) {
        inside += interp->Interpolate(&pts[3 * i], &out[i]) ? 1u : 0u;
    }
    return inside;
}

std::vector<float> tessera_sample(const tsr_grid* grid, const tsr_kernel& kernel, const std::vector<double>& pts,
                                  size_t* n_outside) {
    tsr_sampler* sampler = nullptr;
    check_status(tsr_sampler_create(grid, &kernel, &sampler), "tsr_sampler_create");
    const size_t n = pts.size() / 3;
    std::vector<float> out(n);
    check_status(tsr_sampler_sample_batch(sampler, nullptr, pts.data(), n, out.data(), nullptr, nullptr, nullptr,
                                          n_outside),
                 "tsr_sampler_sample_batch");
    tsr_sampler_free(sampler);
    return out;
}

} // namespace

int main() {
    std::printf("Tessera %s interpolating cubic B-spline vs VTK vtkImageBSplineCoefficients + "
                "vtkImageBSplineInterpolator (degree 3)\n",
                tsr_version_string());
    tsr_grid* grid = nullptr;
    check_status(tsr_grid_create_marschner_lobb(41, &grid), "tsr_grid_create_marschner_lobb");
    Geometry g;
    const float* samples = nullptr;
    size_t count = 0;
    check_status(tsr_grid_dims(grid, g.dims.data()), "tsr_grid_dims");
    check_status(tsr_grid_origin(grid, g.origin.data()), "tsr_grid_origin");
    check_status(tsr_grid_spacing(grid, g.spacing.data()), "tsr_grid_spacing");
    check_status(tsr_grid_values(grid, &samples, &count), "tsr_grid_values");

    tsr_kernel ibs = tsr_kernel_default();
    check_status(tsr_kernel_preset(TSR_PRESET_INTERPOLATING_BSPLINE, &ibs), "tsr_kernel_preset");

    // --- Tessera's coefficients.
    tsr_grid* tcoef_grid = nullptr;
    check_status(tsr_grid_bspline_coefficients(grid, &tcoef_grid), "tsr_grid_bspline_coefficients");
    const float* tcoef = nullptr;
    size_t tcount = 0;
    check_status(tsr_grid_values(tcoef_grid, &tcoef, &tcount), "tsr_grid_values(coefficients)");
    expect(tcount == count, "tsr_grid_bspline_coefficients keeps the geometry");

    // --- VTK's coefficients: mirror (double and float output) and clamp (double).
    vtkNew<vtkImageData> image;
    image->SetDimensions(static_cast<int>(g.dims[0]), static_cast<int>(g.dims[1]), static_cast<int>(g.dims[2]));
    image->SetOrigin(g.origin.data());
    image->SetSpacing(g.spacing.data());
    image->AllocateScalars(VTK_FLOAT, 1);
    std::copy(samples, samples + count, static_cast<float*>(image->GetScalarPointer()));
    vtkNew<vtkImageBSplineCoefficients> mirror_d, mirror_f, clamp_d;
    const std::vector<double> cm = vtk_coefficients(mirror_d, image, VTK_IMAGE_BORDER_MIRROR, true);
    const std::vector<double> cmf = vtk_coefficients(mirror_f, image, VTK_IMAGE_BORDER_MIRROR, false);
    const std::vector<double> cc = vtk_coefficients(clamp_d, image, VTK_IMAGE_BORDER_CLAMP, true);
    {
        vtkNew<vtkImageBSplineCoefficients> probe;
        std::printf("vtkImageBSplineCoefficients border modes: default %s;", probe->GetBorderModeAsString());
        for (int mode : {VTK_IMAGE_BORDER_CLAMP, VTK_IMAGE_BORDER_REPEAT, VTK_IMAGE_BORDER_MIRROR}) {
            probe->SetBorderMode(mode);
            std::printf(" %d = %s", mode, probe->GetBorderModeAsString());
        }
        std::printf("\n");
    }

    // --- Constants of the bounds.
    double M = 0.0, C = 0.0;
    std::array<double, 3> D{};
    for (size_t k = 0; k < g.dims[2]; ++k) {
        for (size_t j = 0; j < g.dims[1]; ++j) {
            for (size_t i = 0; i < g.dims[0]; ++i) {
                const size_t idx = g.index(i, j, k);
                M = std::max(M, std::fabs(static_cast<double>(samples[idx])));
                C = std::max(C, std::fabs(cm[idx]));
                if (i + 1 < g.dims[0]) D[0] = std::max(D[0], std::fabs(cm[g.index(i + 1, j, k)] - cm[idx]));
                if (j + 1 < g.dims[1]) D[1] = std::max(D[1], std::fabs(cm[g.index(i, j + 1, k)] - cm[idx]));
                if (k + 1 < g.dims[2]) D[2] = std::max(D[2], std::fabs(cm[g.index(i, j, k + 1)] - cm[idx]));
            }
        }
    }
    const KernelConstants kc = kernel_constants(ibs);
    const double h = std::ldexp(1.0, -17), u = std::ldexp(1.0, -24);
    const double Dmax = std::max({D[0], D[1], D[2]});
    const double quant = h * kc.W * kc.W * kc.E * (D[0] + D[1] + D[2]);
    const double second = 0.5 * h * h * (3.0 * kc.G * kc.W * kc.W + 6.0 * kc.E * kc.F * kc.W) * Dmax;
    const double noise = 256.0 * std::ldexp(1.0, -53) * 27.0 * M;
    const double tsr_round = 2.0 * u * C;
    const double bound = quant + second + tsr_round + noise;
    const double vtk_float_coef = u * (54.0 * M + C);
    const double bound_float = bound + vtk_float_coef;
    const double bound_eval = tsr_round + noise;
    std::printf("grid %zux%zux%zu, spacing %.17g; M = max |sample| = %.6g, C = max |coefficient| = %.6g\n",
                g.dims[0], g.dims[1], g.dims[2], g.spacing[0], M, C);
    std::printf("D = max adjacent |coefficient difference| per axis = (%.6g, %.6g, %.6g)\n", D[0], D[1], D[2]);
    std::printf("B-spline constants: W = %.6f, E = %.6f, F = %.6f, G = %.6f\n", kc.W, kc.E, kc.F, kc.G);
    std::printf("bound (vs VTK, double coefficients) = 2^-17 W^2 E (Dx+Dy+Dz) (%.4g) + second order (%.2g) "
                "+ 2uC (%.3g) + noise (%.2g) = %.6g\n",
                quant, second, tsr_round, noise, bound);
    std::printf("bound (vs VTK, float coefficients)  = that + u(54M + C) (%.3g) = %.6g\n", vtk_float_coef,
                bound_float);
    std::printf("bound (vs VTK Evaluate(), no quantisation) = 2uC + noise = %.4g\n", bound_eval);

    // --- Coefficients.
    {
        double worst_rel = 0.0, max_abs = 0.0;
        size_t rounded_exactly = 0;
        for (size_t i = 0; i < count; ++i) {
            const double e = std::fabs(static_cast<double>(tcoef[i]) - cm[i]);
            max_abs = std::max(max_abs, e);
            worst_rel = std::max(worst_rel, e / (u * std::fabs(cm[i]) + noise));
            rounded_exactly += tcoef[i] == static_cast<float>(cm[i]) ? 1u : 0u;
        }
        const Diff df = difference(std::vector<float>(tcoef, tcoef + count), cmf);
        // Interior / border split against VTK's clamp-border coefficients.
        std::vector<char> interior(count, 0), border_layer(count, 0);
        for (size_t k = 0; k < g.dims[2]; ++k) {
            for (size_t j = 0; j < g.dims[1]; ++j) {
                for (size_t i = 0; i < g.dims[0]; ++i) {
                    const std::array<size_t, 3> ijk{i, j, k};
                    size_t dist = SIZE_MAX;
                    for (size_t a = 0; a < 3; ++a) dist = std::min({dist, ijk[a], g.dims[a] - 1 - ijk[a]});
                    interior[g.index(i, j, k)] = dist >= 10 ? 1 : 0;
                    border_layer[g.index(i, j, k)] = dist == 0 ? 1 : 0;
                }
            }
        }
        const std::vector<float> tc(tcoef, tcoef + count);
        const Diff dci = difference(tc, cc, interior), dcb = difference(tc, cc, border_layer);
        std::printf("\ncoefficients (%zu): max |tessera - vtk mirror double| = %.3g, worst / (u|c| + noise) = %.3f, "
                    "%zu of %zu are VTK's rounded to float\n",
                    count, max_abs, worst_rel, rounded_exactly, count);
        std::printf("              max |tessera - vtk mirror float|  = %.3g (bound u(54M + C) + uC + noise = %.3g)\n",
                    df.max, vtk_float_coef + u * C + noise);
        std::printf("              vs vtk CLAMP double: max %.3g on the border faces, %.3g at >= 10 samples inside "
                    "(%zu coefficients)\n",
                    dcb.max, dci.max, dci.count);
        expect(worst_rel <= 1.0, "coefficients: Tessera's are VTK's (mirror, double) rounded to float, each");
        expect(df.max <= vtk_float_coef + u * C + noise, "coefficients: VTK's float output within u(54M + C) + uC");
        expect(dci.max <= 1e-5, "coefficients: VTK's clamp border agrees to 1e-5 at >= 10 samples inside");
        expect(dcb.max > 100.0 * bound, "coefficients: VTK's clamp border differs at the border (a different spline)");
    }

    // --- Points: 100,000 uniform in the domain (fixed seed), 8 corners, 1,000 vertices.
    const size_t n_random = 100000;
    std::mt19937_64 rng(0xB5B1E2026ULL);
    std::array<std::uniform_real_distribution<double>, 3> coord;
    std::array<double, 3> hi{};
    for (size_t a = 0; a < 3; ++a) {
        hi[a] = g.origin[a] + g.spacing[a] * static_cast<double>(g.dims[a] - 1);
        coord[a] = std::uniform_real_distribution<double>(g.origin[a], hi[a]);
    }
    std::vector<double> pts;
    std::vector<size_t> vertex_index;
    pts.reserve(3 * (n_random + 1008));
    for (size_t i = 0; i < n_random; ++i) {
        for (size_t a = 0; a < 3; ++a) pts.push_back(coord[a](rng));
    }
    for (int c = 0; c < 8; ++c) {
        std::array<size_t, 3> ijk{};
        for (size_t a = 0; a < 3; ++a) {
            const bool up = ((c >> a) & 1) != 0;
            pts.push_back(up ? hi[a] : g.origin[a]);
            ijk[a] = up ? g.dims[a] - 1 : 0;
        }
        vertex_index.push_back(g.index(ijk[0], ijk[1], ijk[2]));
    }
    for (int i = 0; i < 1000; ++i) {
        std::array<size_t, 3> ijk{};
        for (size_t a = 0; a < 3; ++a) {
            ijk[a] = static_cast<size_t>(rng() % g.dims[a]);
            pts.push_back(g.origin[a] + static_cast<double>(ijk[a]) * g.spacing[a]);
        }
        vertex_index.push_back(g.index(ijk[0], ijk[1], ijk[2]));
    }
    const size_t n = pts.size() / 3;
    std::vector<char> interior_pts(n, 0);
    for (size_t i = 0; i < n; ++i) {
        bool in = true;
        for (size_t a = 0; a < 3; ++a) {
            const double t = (pts[3 * i + a] - g.origin[a]) / g.spacing[a];
            in = in && t >= 10.0 && t <= static_cast<double>(g.dims[a] - 1) - 10.0;
        }
        interior_pts[i] = in ? 1 : 0;
    }

    // --- Tessera.
    size_t t_outside = 1;
    const std::vector<float> tsr = tessera_sample(grid, ibs, pts, &t_outside);

    // --- VTK: mirror (double and float coefficients), clamp (double), and Evaluate().
    std::vector<double> vm, vmf, vc, ve(n);
    const size_t in_m = vtk_interpolate(mirror_d->GetOutput(), VTK_IMAGE_BORDER_MIRROR, pts, vm);
    const size_t in_mf = vtk_interpolate(mirror_f->GetOutput(), VTK_IMAGE_BORDER_MIRROR, pts, vmf);
    const size_t in_c = vtk_interpolate(clamp_d->GetOutput(), VTK_IMAGE_BORDER_CLAMP, pts, vc);
    for (size_t i = 0; i < n; ++i) {
        mirror_d->Evaluate(&pts[3 * i], &ve[i]);
    }
    std::printf("\n%zu points (%zu random, 8 corners, 1000 vertices; %zu at >= 10 samples from every border); "
                "inside: tessera %zu, vtk %zu / %zu / %zu\n",
                n, n_random, static_cast<size_t>(std::count(interior_pts.begin(), interior_pts.end(), 1)),
                n - t_outside, in_m, in_mf, in_c);
    expect(t_outside == 0 && in_m == n && in_mf == n && in_c == n, "every point is inside for both libraries");

    // --- Agreement.
    const Diff d = difference(tsr, vm);
    const Diff dfl = difference(tsr, vmf);
    const Diff de = difference(tsr, ve);
    const Diff dci = difference(tsr, vc, interior_pts);
    const Diff dca = difference(tsr, vc);
    // Per-point bound: the first-order change |grad f(t) . (q - t)| <= sum_a |g_a| |q_a - t_a|
    // with the model's gradient at t (per voxel), plus the second-order term
    // (|q - t|_1^2 / 2 times the bound on second derivatives used above), plus
    // rounding and noise.
    const double hess_bound = std::max(kc.G * kc.W * kc.W, kc.E * kc.F * kc.W) * Dmax;
    double max_model_vtk = 0.0, max_model_eval = 0.0, max_model_tsr = 0.0;
    double worst_ratio = 0.0, worst_ratio_float = 0.0, max_point_bound = 0.0, max_point_bound_float = 0.0;
    for (size_t i = 0; i < n; ++i) {
        std::array<double, 3> t{}, q{};
        for (size_t a = 0; a < 3; ++a) {
            t[a] = (pts[3 * i + a] - g.origin[a]) / g.spacing[a];
            q[a] = std::nearbyint(t[a] * 65536.0) / 65536.0;
        }
        const ModelSample mt = spline_double(g, cm, t);
        double first = 0.0, l1 = 0.0;
        for (size_t a = 0; a < 3; ++a) {
            first += std::fabs(mt.gradient[a]) * std::fabs(q[a] - t[a]);
            l1 += std::fabs(q[a] - t[a]);
        }
        const double pb = first + 0.5 * l1 * l1 * hess_bound + tsr_round + noise;
        max_point_bound = std::max(max_point_bound, pb);
        max_point_bound_float = std::max(max_point_bound_float, pb + vtk_float_coef);
        worst_ratio = std::max(worst_ratio, std::fabs(static_cast<double>(tsr[i]) - vm[i]) / pb);
        worst_ratio_float =
            std::max(worst_ratio_float, std::fabs(static_cast<double>(tsr[i]) - vmf[i]) / (pb + vtk_float_coef));
        max_model_vtk = std::max(max_model_vtk, std::fabs(vm[i] - spline_double(g, cm, q).value));
        max_model_eval = std::max(max_model_eval, std::fabs(ve[i] - mt.value));
        max_model_tsr = std::max(max_model_tsr, std::fabs(static_cast<double>(tsr[i]) - mt.value));
    }
    std::printf("\nmirror, whole domain:\n");
    std::printf("  max |tessera - vtk interpolator (double coefficients)| = %.4g (at point %zu), RMS %.3g; "
                "a priori bound %.4g (max/bound = %.2f)\n",
                d.max, d.worst, d.rms, bound, d.max / bound);
    std::printf("      per-point bound |grad f|.|q - t| + ... : max over points %.4g, worst |diff| / bound = %.3f\n",
                max_point_bound, worst_ratio);
    std::printf("  max |tessera - vtk interpolator (float coefficients)|  = %.4g, RMS %.3g; a priori bound %.4g, "
                "per-point max %.4g, worst ratio %.3f\n",
                dfl.max, dfl.rms, bound_float, max_point_bound_float, worst_ratio_float);
    std::printf("  max |tessera - vtk Evaluate() (no quantisation)|       = %.4g, RMS %.3g, bound %.4g\n", de.max,
                de.rms, bound_eval);
    std::printf("  model checks: |vtk - spline(double) at q| <= %.3g, |Evaluate - spline(double) at t| <= %.3g, "
                "|tessera - spline(double) at t| <= %.3g (allowed %.3g, %.3g, %.3g)\n",
                max_model_vtk, max_model_eval, max_model_tsr, noise, noise, bound_eval);
    expect(d.max <= bound, "mirror: max |tessera - vtk| <= a priori bound over the whole domain");
    expect(worst_ratio <= 1.0, "mirror: |tessera - vtk| <= per-point bound at every point");
    expect(max_point_bound <= 1e-5 && d.max <= 1e-5, "mirror: per-point bounds and max |tessera - vtk| <= 1e-5");
    expect(d.max > 0.0, "mirror: the difference is nonzero (VTK's quantisation is visible)");
    expect(dfl.max <= bound_float && worst_ratio_float <= 1.0,
           "mirror: |tessera - vtk (float coefficients)| <= bounds + u(54M + C)");
    expect(max_point_bound_float <= 1e-5 && dfl.max <= 1e-5, "mirror: float coefficients agree to 1e-5 as well");
    expect(de.max <= bound_eval, "mirror: max |tessera - vtk Evaluate()| <= 2uC + noise");
    expect(max_model_vtk <= noise, "model: VTK's interpolator is the double spline at the 2^-16-quantised position");
    expect(max_model_eval <= noise, "model: VTK's Evaluate() is the double spline at t");
    expect(max_model_tsr <= bound_eval, "model: Tessera is the double spline at t within 2uC + noise");

    std::printf("\nclamp (VTK's default border) vs Tessera's mirror spline: max %.4g at >= 10 samples inside "
                "(%zu points), %.4g over the whole domain\n",
                dci.max, dci.count, dca.max);
    expect(dci.count > 1000 && dci.max <= 1e-5, "clamp: agrees to 1e-5 at points >= 10 samples from every border");
    expect(dca.max > 10.0 * bound, "negative control: VTK's clamp spline differs near the border (> 10 x bound)");

    // --- Sample positions.
    {
        double tsr_repro = 0.0, vtk_repro = 0.0;
        for (size_t k = 0; k < vertex_index.size(); ++k) {
            const double s = samples[vertex_index[k]];
            tsr_repro = std::max(tsr_repro, std::fabs(static_cast<double>(tsr[n_random + k]) - s));
            vtk_repro = std::max(vtk_repro, std::fabs(vm[n_random + k] - s));
        }
        std::printf("\nsample positions (%zu): max |tessera - sample| = %.3g (allowed 2uC + noise = %.3g), "
                    "max |vtk - sample| = %.3g (allowed noise = %.3g)\n",
                    vertex_index.size(), tsr_repro, bound_eval, vtk_repro, noise);
        expect(tsr_repro <= bound_eval, "Tessera's spline interpolates the samples (2uC + noise)");
        expect(vtk_repro <= noise, "VTK's spline interpolates the samples (noise)");
    }

    // --- Negative control: the approximating B-spline (no prefilter).
    {
        tsr_kernel bs = tsr_kernel_default();
        check_status(tsr_kernel_preset(TSR_PRESET_B_SPLINE, &bs), "tsr_kernel_preset(B_SPLINE)");
        size_t o = 0;
        const Diff db = difference(tessera_sample(grid, bs, pts, &o), vm);
        std::printf("\nnegative control: approximating B-spline (no prefilter) max diff %.4g (%.0f x bound)\n", db.max,
                    db.max / bound);
        expect(db.max > 10.0 * bound, "negative control: the unfiltered B-spline differs by > 10 x bound");
    }

    tsr_grid_free(tcoef_grid);
    tsr_grid_free(grid);
    std::printf("\n%s (%d failure%s)\n", failures ? "FAILED" : "PASSED", failures, failures == 1 ? "" : "s");
    return failures ? 1 : 0;
}
