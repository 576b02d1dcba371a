// compare_vtk_interpolator: Tessera's trilinear and nearest sampling
// (tsr_grid_sample_batch) against VTK 9's vtkImageInterpolator on the
// Marschner-Lobb signal sampled on 41^3 vertices, at 100,000 random points.
//
// What VTK computes (VTK 9.1, Imaging/Core/vtkImageInterpolator.cxx and
// vtkImageInterpolatorInternals.h, checked against the source):
//  * Interpolate(point, value) maps the point to structured coordinates
//    t = (x - origin) / spacing in double, exactly as Tessera does.
//  * Linear mode: vtkInterpolationMath::Floor(t, f) adds the bias 1.5*2^36 to t,
//    so t is rounded to the nearest multiple of 2^-16 (ties to even) before the
//    integer and fractional parts are split. The tolerance 2^-17 written next to
//    the bias is exactly half an ulp of the bias and is absorbed by it (ties to
//    even), so the quantised position q satisfies |q - t| <= 2^-17 per axis. The
//    8 corners are then weighted in double precision.
//  * Nearest mode: vtkInterpolationMath::Round(t) = floor(round_{2^-16}(t + 0.5)):
//    ties go to the higher index like Tessera's, but a fractional part within
//    2^-17 below 0.5 is rounded up by the quantisation, where Tessera goes down.
//
// Tolerances (all derived from the data in this test and printed):
//  * |tessera - vtk| <= 3*D*2^-17 + 3u(M + 3D) + 16*2^-53*M, where
//    D = largest |difference| of adjacent samples along any axis (the partial
//        derivative of the trilinear interpolant w.r.t. the fractional position
//        along an axis is a convex combination of such differences, also across
//        cells, so moving each of 3 axes by <= 2^-17 voxel changes it <= 3*D*2^-17),
//    u = 2^-24 (float unit roundoff), M = max |sample|: Tessera evaluates three
//        nested lerps a + alpha*(b - a) in float; each level rounds the fractional
//        position to float (<= u*D), the difference (<= u*D), the product
//        (<= u*D) and the sum (<= u*M), and convex blending does not amplify
//        earlier errors, so 3 levels give <= 3u(M + 3D) (first order),
//    16*2^-53*M covers VTK's double-precision weighting.
//  * The model is checked on its own, too: VTK must equal a double-precision
//    trilinear evaluation at the quantised position q to <= 64*2^-53*M, and
//    Tessera must equal one at the exact position t to <= 3u(M + 3D).
//  * Nearest: bit-exact wherever every fractional part is farther than 2^-16
//    from 0.5 (twice VTK's quantisation radius); the points excluded are
//    counted (about 3 * 2 * 2^-16 * 100,000 = 9 expected) and must be few.
//  * The test can fail: the measured maximum must be nonzero (VTK's quantisation
//    is visible) and a copy of the image shifted by half a voxel must NOT match
//    (its maximum difference must exceed 100 times the bound).
#include <tessera.h>

#include "compare_common.hpp"

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkImageInterpolator.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {

// Trilinear interpolation in double at structured position t (cell + fraction
// per axis, clamped to the last cell at the far face), for the model checks.
double trilinear_double(const Volume& v, const std::array<double, 3>& t) {
    std::array<size_t, 3> c{};
    std::array<double, 3> f{};
    for (size_t a = 0; a < 3; ++a) {
        const double cells = static_cast<double>(v.dims[a] - 1);
        const double ta = std::min(std::max(t[a], 0.0), cells);
        double fl = std::floor(ta);
        if (fl >= cells) {
            fl = cells - 1;
        }
        c[a] = static_cast<size_t>(fl);
        f[a] = ta - fl;
    }
    double sum = 0.0;
    for (size_t dz = 0; dz < 2; ++dz) {
        for (size_t dy = 0; dy < 2; ++dy) {
            for (size_t dx = 0; dx < 2; ++dx) {
                const double w = (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]);
                if (w != 0.0) {
                    sum += w * static_cast<double>(v.at(c[0] + dx, c[1] + dy, c[2] + dz));
                }
            }
        }
    }
    return sum;
}

vtkNew<vtkImageData> make_image(const Volume& v, double shift_x) {
    vtkNew<vtkImageData> image;
    image->SetDimensions(static_cast<int>(v.dims[0]), static_cast<int>(v.dims[1]),
                         static_cast<int>(v.dims[2]));
    image->SetOrigin(v.origin[0] + shift_x, v.origin[1], v.origin[2]);
    image->SetSpacing(v.spacing[0], v.spacing[1], v.spacing[2]);
    image->AllocateScalars(VTK_FLOAT, 1);
    float* dst = static_cast<float*>(image->GetScalarPointer());
    std::copy(v.values, v.values + v.count, dst);
    return image;
}

// Evaluates VTK's interpolator at every point; returns how many were inside its bounds.
size_t vtk_interpolate(vtkImageData* image, int mode, const std::vector<double>& pts,
                       std::vector<double>& out, std::vector<char>& inside) {
    vtkNew<vtkImageInterpolator> interp;
    interp->SetInterpolationMode(mode);
    interp->SetBorderModeToClamp();
    interp->Initialize(image);
    interp->Update();
    const size_t n = pts.size() / 3;
    out.assign(n, 0.0);
    inside.assign(n, 0);
    size_t n_inside = 0;
    for (size_t i = 0; i < n; ++i) {
        double value = 0.0;
        inside[i] = interp->Interpolate(&pts[3 * i], &value) ? 1 : 0;
        out[i] = value;
        n_inside += static_cast<size_t>(inside[i]);
    }
    return n_inside;
}

} // namespace

int main() {
    std::printf("Tessera %s vs VTK vtkImageInterpolator\n", tsr_version_string());
    tsr_grid* grid = nullptr;
    check_status(tsr_grid_create_marschner_lobb(41, &grid), "tsr_grid_create_marschner_lobb");
    Volume v;
    check_status(tsr_grid_dims(grid, v.dims.data()), "tsr_grid_dims");
    check_status(tsr_grid_origin(grid, v.origin.data()), "tsr_grid_origin");
    check_status(tsr_grid_spacing(grid, v.spacing.data()), "tsr_grid_spacing");
    check_status(tsr_grid_values(grid, &v.values, &v.count), "tsr_grid_values");

    // Data-derived constants of the bound.
    double D = 0.0, M = 0.0;
    for (size_t k = 0; k < v.dims[2]; ++k) {
        for (size_t j = 0; j < v.dims[1]; ++j) {
            for (size_t i = 0; i < v.dims[0]; ++i) {
                const double x = v.at(i, j, k);
                M = std::max(M, std::fabs(x));
                if (i + 1 < v.dims[0]) D = std::max(D, std::fabs(v.at(i + 1, j, k) - x));
                if (j + 1 < v.dims[1]) D = std::max(D, std::fabs(v.at(i, j + 1, k) - x));
                if (k + 1 < v.dims[2]) D = std::max(D, std::fabs(v.at(i, j, k + 1) - x));
            }
        }
    }
    const double u = std::ldexp(1.0, -24);
    const double quant = 3.0 * D * std::ldexp(1.0, -17);
    const double float_allowance = 3.0 * u * (M + 3.0 * D);
    const double vtk_allowance = 16.0 * std::ldexp(1.0, -53) * M;
    const double bound = quant + float_allowance + vtk_allowance;
    std::printf("grid %zux%zux%zu, origin (%g, %g, %g), spacing %.17g\n", v.dims[0], v.dims[1],
                v.dims[2], v.origin[0], v.origin[1], v.origin[2], v.spacing[0]);
    std::printf("D = max adjacent |difference| = %.9g, M = max |sample| = %.9g\n", D, M);
    std::printf("bound = 3*D*2^-17 (%.4g) + 3u(M+3D) (%.4g, u = 2^-24) + 16*2^-53*M (%.2g) = %.6g\n",
                quant, float_allowance, vtk_allowance, bound);

    // 100,000 points uniform in the domain (fixed seed), plus the 8 corners and
    // 1,000 grid vertices, where both sides should reproduce the samples.
    const size_t n_random = 100000;
    std::mt19937_64 rng(0x7e55e7a2026ULL);
    std::array<std::uniform_real_distribution<double>, 3> coord;
    std::array<double, 3> hi{};
    for (size_t a = 0; a < 3; ++a) {
        hi[a] = v.origin[a] + v.spacing[a] * static_cast<double>(v.dims[a] - 1);
        coord[a] = std::uniform_real_distribution<double>(v.origin[a], hi[a]);
    }
    std::vector<double> pts;
    pts.reserve(3 * (n_random + 1008));
    for (size_t i = 0; i < n_random; ++i) {
        for (size_t a = 0; a < 3; ++a) pts.push_back(coord[a](rng));
    }
    for (int c = 0; c < 8; ++c) {
        for (size_t a = 0; a < 3; ++a) pts.push_back(((c >> a) & 1) ? hi[a] : v.origin[a]);
    }
    for (int i = 0; i < 1000; ++i) {
        for (size_t a = 0; a < 3; ++a) {
            const size_t idx = static_cast<size_t>(rng() % v.dims[a]);
            pts.push_back(v.origin[a] + static_cast<double>(idx) * v.spacing[a]);
        }
    }
    const size_t n = pts.size() / 3;

    tsr_sample_options linear = tsr_sample_options_default();
    linear.reconstruction = TSR_RECON_LINEAR;
    tsr_sample_options nearest = tsr_sample_options_default();
    nearest.reconstruction = TSR_RECON_NEAREST;
    std::vector<float> t_lin(n), t_near(n);
    size_t out_lin = 1, out_near = 1;
    check_status(tsr_grid_sample_batch(grid, &linear, pts.data(), n, t_lin.data(), nullptr, nullptr, &out_lin),
                 "tsr_grid_sample_batch (linear)");
    check_status(tsr_grid_sample_batch(grid, &nearest, pts.data(), n, t_near.data(), nullptr, nullptr, &out_near),
                 "tsr_grid_sample_batch (nearest)");

    vtkNew<vtkImageData> image = make_image(v, 0.0);
    std::vector<double> k_lin, k_near;
    std::vector<char> in_lin, in_near;
    const size_t vin_lin = vtk_interpolate(image, VTK_LINEAR_INTERPOLATION, pts, k_lin, in_lin);
    const size_t vin_near = vtk_interpolate(image, VTK_NEAREST_INTERPOLATION, pts, k_near, in_near);

    std::printf("\n%zu points (%zu random, 8 corners, 1000 vertices)\n", n, n_random);
    std::printf("inside: tessera linear %zu, nearest %zu; vtk linear %zu, nearest %zu\n", n - out_lin,
                n - out_near, vin_lin, vin_near);
    expect(out_lin == 0 && out_near == 0 && vin_lin == n && vin_near == n,
           "every point is inside the domain for both libraries");

    // --- Linear.
    double max_diff = 0.0, sum_sq = 0.0, max_model_vtk = 0.0, max_model_tsr = 0.0;
    size_t worst = 0;
    for (size_t i = 0; i < n; ++i) {
        const double d = std::fabs(static_cast<double>(t_lin[i]) - k_lin[i]);
        if (d > max_diff) {
            max_diff = d;
            worst = i;
        }
        sum_sq += d * d;
        std::array<double, 3> t{}, q{};
        for (size_t a = 0; a < 3; ++a) {
            t[a] = (pts[3 * i + a] - v.origin[a]) / v.spacing[a];
            q[a] = std::nearbyint(t[a] * 65536.0) / 65536.0; // round to 2^-16, ties to even
        }
        max_model_vtk = std::max(max_model_vtk, std::fabs(k_lin[i] - trilinear_double(v, q)));
        max_model_tsr = std::max(max_model_tsr, std::fabs(static_cast<double>(t_lin[i]) - trilinear_double(v, t)));
    }
    const double rms = std::sqrt(sum_sq / static_cast<double>(n));
    std::printf("\nlinear: max |tessera - vtk| = %.4g (at point %zu: %.9g vs %.17g), RMS = %.4g, bound = %.4g\n",
                max_diff, worst, static_cast<double>(t_lin[worst]), k_lin[worst], rms, bound);
    std::printf("        max |vtk - trilinear(double) at q = round(t, 2^-16)| = %.3g (allowed %.3g)\n",
                max_model_vtk, 64.0 * std::ldexp(1.0, -53) * M);
    std::printf("        max |tessera - trilinear(double) at t|                = %.3g (allowed %.3g)\n",
                max_model_tsr, float_allowance);
    expect(max_diff <= bound, "linear: max |tessera - vtk| <= bound");
    expect(max_diff > 0.0, "linear: the difference is nonzero (VTK's quantisation is visible)");
    expect(max_model_vtk <= 64.0 * std::ldexp(1.0, -53) * M,
           "linear: VTK equals double trilinear at the 2^-16-quantised position");
    expect(max_model_tsr <= float_allowance, "linear: Tessera equals double trilinear at t within 3u(M+3D)");

    // --- Nearest.
    const double tie_margin = std::ldexp(1.0, -16);
    size_t excluded = 0, compared = 0, mismatched = 0, excluded_disagree = 0;
    for (size_t i = 0; i < n; ++i) {
        bool near_tie = false;
        for (size_t a = 0; a < 3; ++a) {
            const double t = (pts[3 * i + a] - v.origin[a]) / v.spacing[a];
            near_tie = near_tie || std::fabs(t - std::floor(t) - 0.5) <= tie_margin;
        }
        const bool same = static_cast<double>(t_near[i]) == k_near[i];
        if (near_tie) {
            ++excluded;
            excluded_disagree += same ? 0 : 1;
            continue;
        }
        ++compared;
        if (!same) {
            if (mismatched < 5) {
                std::printf("  nearest mismatch at point %zu (%.17g, %.17g, %.17g): %.9g vs %.9g\n", i,
                            pts[3 * i], pts[3 * i + 1], pts[3 * i + 2], static_cast<double>(t_near[i]),
                            k_near[i]);
            }
            ++mismatched;
        }
    }
    std::printf("\nnearest: %zu points compared bit-exactly, %zu mismatches; %zu near-tie points excluded "
                "(|frac - 0.5| <= 2^-16 on some axis; ~9 expected), %zu of them differ\n",
                compared, mismatched, excluded, excluded_disagree);
    expect(mismatched == 0, "nearest: bit-exact away from ties");
    expect(excluded <= 100, "nearest: few near-tie points excluded (<= 100)");

    // Informational: coordinates exactly at half voxels (computed in double).
    // VTK's quantisation snaps them onto the tie and rounds up; Tessera uses the
    // unquantised fraction, which double rounding may leave just below 0.5.
    {
        std::vector<double> ties;
        for (int i = 0; i < 1000; ++i) {
            for (size_t a = 0; a < 3; ++a) {
                const size_t idx = static_cast<size_t>(rng() % (v.dims[a] - 1));
                const double p = v.origin[a] + (static_cast<double>(idx) + 0.5) * v.spacing[a];
                ties.push_back(a == 0 ? p : coord[a](rng));
            }
        }
        const size_t nt = ties.size() / 3;
        std::vector<float> tt(nt);
        check_status(tsr_grid_sample_batch(grid, &nearest, ties.data(), nt, tt.data(), nullptr, nullptr, nullptr),
                     "tsr_grid_sample_batch (ties)");
        std::vector<double> kt;
        std::vector<char> kin;
        vtk_interpolate(image, VTK_NEAREST_INTERPOLATION, ties, kt, kin);
        size_t agree = 0;
        for (size_t i = 0; i < nt; ++i) agree += static_cast<double>(tt[i]) == kt[i] ? 1 : 0;
        std::printf("nearest at exact half-voxel x (not asserted): %zu of %zu agree\n", agree, nt);
    }

    // --- Negative control: the image shifted by half a voxel along x must not match.
    {
        vtkNew<vtkImageData> shifted = make_image(v, 0.5 * v.spacing[0]);
        std::vector<double> s_lin, s_near;
        std::vector<char> s_in, s_in_near;
        vtk_interpolate(shifted, VTK_LINEAR_INTERPOLATION, pts, s_lin, s_in);
        vtk_interpolate(shifted, VTK_NEAREST_INTERPOLATION, pts, s_near, s_in_near);
        double shifted_max = 0.0;
        size_t shifted_inside = 0, near_differ = 0;
        for (size_t i = 0; i < n; ++i) {
            if (!s_in[i]) continue;
            ++shifted_inside;
            shifted_max = std::max(shifted_max, std::fabs(static_cast<double>(t_lin[i]) - s_lin[i]));
            near_differ += static_cast<double>(t_near[i]) != s_near[i] ? 1 : 0;
        }
        std::printf("\nnegative control (VTK origin shifted by half a voxel in x): %zu points inside, "
                    "linear max diff %.4g (= %.0f x bound), nearest differs at %zu\n",
                    shifted_inside, shifted_max, shifted_max / bound, near_differ);
        expect(shifted_inside > n / 2 && shifted_max > 100.0 * bound,
               "negative control: a half-voxel shift is detected (max diff > 100 x bound)");
        expect(near_differ > shifted_inside / 4, "negative control: nearest differs at > 25% of points");
    }

    tsr_grid_free(grid);
    std::printf("\n%s (%d failure%s)\n", failures ? "FAILED" : "PASSED", failures, failures == 1 ? "" : "s");
    return failures ? 1 : 0;
}
