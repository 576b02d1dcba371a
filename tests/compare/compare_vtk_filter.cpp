// compare_vtk_filter: Tessera's Gaussian and gradient filters, through the C++
// wrapper, against VTK 9.1's vtkImageGaussianSmooth, vtkImageGradient and
// vtkImageSobel3D on a float volume (the Marschner-Lobb signal on an
// anisotropic 37x29x33 lattice, spacing 0.05, 0.07, 0.06).
//
// What VTK computes (Imaging/General/*.cxx, read in the source):
//  * vtkImageGaussianSmooth: radius r = int(sigma * factor) voxels, weights
//    exp(-x^2 / (2 sigma^2)) at x = -r..r divided by their sum; at the border
//    the kernel is cut to the samples inside and divided by its own sum. Passes
//    z, y, x, each summed in double and stored as the input type (float).
//    Tessera: the same kernel (TSR_BORDER_RENORMALIZE, the Gaussian's default),
//    f32 weights and sums. Bound: each pass rounds at most 13 * 2^-24 of the
//    largest |value| (<= 1 here) on Tessera's side plus 2^-24 on VTK's: 1e-5.
//  * vtkImageGradient (Dimensionality 3, HandleBoundaries on): the edge sample
//    is repeated and the difference still divided by 2h: central differences
//    with TSR_BORDER_CLAMP. Double on VTK's side, f32 on Tessera's: bound
//    2^-22 * max|g| + 2^-22 * max|value| / h.
//  * vtkImageSobel3D: [-1 0 1] across the axis, cross-plane mask
//    [0.586 1 0.586; 1 2 1; 0.586 1 0.586] summed partly in float, times
//    0.060445 / h, edge repeated: TSR_GRADIENT_VTK_SOBEL with TSR_BORDER_CLAMP.
//    Its mask sums to 8.344, so on a ramp it gives 0.060445 * 2 * 8.344 =
//    1.00871 times the slope; the 1/44 Sobel's mask is 6:3:1, VTK's 2:1:0.586.
//    Bound: 18 float roundings of sums of <= 8.344 * max|value|: 1e-5 relative
//    to max|g|.
//  * Integer input: VTK stores each Gaussian pass as the input type,
//    truncating toward zero (static_cast of a non-negative double), and the
//    next normalised pass carries that error along, so for uint8 VTK lies
//    in (exact - 3, exact]; Tessera keeps float throughout (output float), so
//    0 <= Tessera - VTK < 3 (+ 1e-3 for Tessera's float rounding at 255).
#include <tessera.hpp>

#include <vtkFloatArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkImageData.h>
#include <vtkImageGaussianSmooth.h>
#include <vtkImageGradient.h>
#include <vtkImageSobel3D.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

int failures = 0;

void expect(bool ok, const char* what, double got, double bound) {
    std::printf("%-58s max %.3g (bound %.3g) %s\n", what, got, bound, ok ? "ok" : "FAIL");
    if (!ok) ++failures;
}

vtkNew<vtkImageData> to_vtk(const std::array<size_t, 3>& d, const std::array<double, 3>& o,
                            const std::array<double, 3>& s, const float* v) {
    vtkNew<vtkImageData> img;
    img->SetDimensions(static_cast<int>(d[0]), static_cast<int>(d[1]), static_cast<int>(d[2]));
    img->SetOrigin(o.data());
    img->SetSpacing(s.data());
    vtkNew<vtkFloatArray> a;
    a->SetNumberOfValues(static_cast<vtkIdType>(d[0] * d[1] * d[2]));
    std::copy(v, v + d[0] * d[1] * d[2], a->GetPointer(0));
    img->GetPointData()->SetScalars(a);
    return img;
}

} // namespace

int main() {
    const std::array<size_t, 3> dims{37, 29, 33};
    const std::array<double, 3> spacing{0.05, 0.07, 0.06};
    const std::array<double, 3> origin{-0.9, -1.0, -0.95};
    std::vector<float> values(dims[0] * dims[1] * dims[2]);
    for (size_t k = 0; k < dims[2]; ++k)
        for (size_t j = 0; j < dims[1]; ++j)
            for (size_t i = 0; i < dims[0]; ++i) {
                std::array<double, 3> p{origin[0] + static_cast<double>(i) * spacing[0],
                                        origin[1] + static_cast<double>(j) * spacing[1],
                                        origin[2] + static_cast<double>(k) * spacing[2]};
                values[i + dims[0] * (j + dims[1] * k)] =
                    tessera::marschner_lobb_eval(p).value;
            }
    tessera::Grid grid = tessera::Grid::create(dims, origin, spacing, values);
    auto img = to_vtk(dims, origin, spacing, values.data());
    const size_t n = values.size();

    // Gaussian, several sigma (voxels) and radius factors.
    struct Case { std::array<double, 3> sigma; double factor; };
    for (const Case& c : {Case{{2.0, 2.0, 2.0}, 3.0}, Case{{1.6, 1.6, 5.0}, 3.0},
                          Case{{1.0, 2.5, 0.7}, 2.0}}) {
        vtkNew<vtkImageGaussianSmooth> vg;
        vg->SetInputData(img);
        vg->SetDimensionality(3);
        vg->SetStandardDeviations(c.sigma[0], c.sigma[1], c.sigma[2]);
        vg->SetRadiusFactors(c.factor, c.factor, c.factor);
        vg->Update();
        const float* ref =
            static_cast<const float*>(vg->GetOutput()->GetPointData()->GetScalars()->GetVoidPointer(0));
        tessera::FilterOptions o;
        o.radius_factor = c.factor;
        tessera::Grid s = tessera::gaussian(grid, c.sigma, o);
        tessera::Values v = s.values();
        double err = 0;
        for (size_t i = 0; i < n; ++i) err = std::max(err, std::fabs(double(v[i]) - double(ref[i])));
        char what[128];
        std::snprintf(what, sizeof what, "gaussian sigma (%.1f, %.1f, %.1f) factor %.0f vs VTK",
                      c.sigma[0], c.sigma[1], c.sigma[2], c.factor);
        expect(err <= 1e-5, what, err, 1e-5);
    }
    // uint8 input: VTK truncates every pass to uint8.
    {
        std::vector<uint8_t> bytes(n);
        for (size_t i = 0; i < n; ++i) bytes[i] = static_cast<uint8_t>(std::lround(values[i] * 255.0f));
        tessera::Grid g8 = tessera::Grid::create(dims, origin, spacing, bytes);
        vtkNew<vtkImageData> img8;
        img8->SetDimensions(static_cast<int>(dims[0]), static_cast<int>(dims[1]), static_cast<int>(dims[2]));
        img8->SetSpacing(spacing.data());
        vtkNew<vtkUnsignedCharArray> a8;
        a8->SetNumberOfValues(static_cast<vtkIdType>(n));
        std::copy(bytes.begin(), bytes.end(), a8->GetPointer(0));
        img8->GetPointData()->SetScalars(a8);
        vtkNew<vtkImageGaussianSmooth> vg;
        vg->SetInputData(img8);
        vg->SetDimensionality(3);
        vg->SetStandardDeviations(2, 2, 2);
        vg->SetRadiusFactors(3, 3, 3);
        vg->Update();
        const uint8_t* ref =
            static_cast<const uint8_t*>(vg->GetOutput()->GetPointData()->GetScalars()->GetVoidPointer(0));
        tessera::Grid s8 = tessera::gaussian(g8, {2.0, 2.0, 2.0});
        double lo = 1e300, hi = -1e300;
        for (size_t i = 0; i < n; ++i) {
            const double d = double(s8.values()[i]) - double(ref[i]);
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
        std::printf("uint8 gaussian: Tessera - VTK in [%.3g, %.3g]\n", lo, hi);
        expect(lo >= -1e-3 && hi < 3 + 1e-3, "uint8 gaussian: 0 <= Tessera - VTK < 3", hi, 3);
    }
    // The same sigma in world units.
    {
        tessera::FilterOptions o;
        o.sigma_units = TSR_SIGMA_WORLD;
        tessera::Grid w = tessera::gaussian(grid, {0.1, 0.14, 0.12}, o);
        tessera::Grid v = tessera::gaussian(grid, {2.0, 2.0, 2.0});
        double err = 0;
        for (size_t i = 0; i < n; ++i)
            err = std::max(err, std::fabs(double(w.values()[i]) - double(v.values()[i])));
        expect(err == 0, "gaussian in world units == voxels", err, 0);
    }

    auto compare_gradient = [&](vtkImageData* out, const std::vector<float>& g, double rel,
                                const char* what) {
        const double* ref = static_cast<const double*>(out->GetPointData()->GetScalars()->GetVoidPointer(0));
        double err = 0, big = 0;
        for (size_t i = 0; i < 3 * n; ++i) {
            err = std::max(err, std::fabs(double(g[i]) - ref[i]));
            big = std::max(big, std::fabs(ref[i]));
        }
        expect(err <= rel * big, what, err, rel * big);
    };
    tessera::FilterOptions clamp;
    clamp.border = TSR_BORDER_CLAMP;
    {
        vtkNew<vtkImageGradient> vg;
        vg->SetInputData(img);
        vg->SetDimensionality(3);
        vg->HandleBoundariesOn();
        vg->Update();
        // |value| <= 1 and h >= 0.05: 2^-22 (max|g| + 20) is within 1e-6 max|g| here.
        compare_gradient(vg->GetOutput(), tessera::gradient(grid, TSR_GRADIENT_CENTRAL_DIFFERENCE, clamp),
                         1e-6, "central differences vs vtkImageGradient (relative)");
    }
    {
        vtkNew<vtkImageSobel3D> vs;
        vs->SetInputData(img);
        vs->Update();
        compare_gradient(vs->GetOutput(), tessera::gradient(grid, TSR_GRADIENT_VTK_SOBEL, clamp),
                         1e-5, "VTK-weight Sobel vs vtkImageSobel3D (relative)");
        // The 1/44 Sobel differs from VTK's: not a bug to hide.
        std::vector<float> s44 = tessera::gradient(grid, TSR_GRADIENT_SOBEL44, clamp);
        const double* ref = static_cast<const double*>(vs->GetOutput()->GetPointData()->GetScalars()->GetVoidPointer(0));
        double diff = 0;
        for (size_t i = 0; i < 3 * n; ++i) diff = std::max(diff, std::fabs(double(s44[i]) - ref[i]));
        std::printf("Sobel 1/44 vs vtkImageSobel3D: max difference %.3g (different weights)\n", diff);
        if (!(diff > 1e-3)) ++failures;
    }
    // Gradient magnitude equals |gradient|.
    {
        std::vector<float> g = tessera::gradient(grid, TSR_GRADIENT_SOBEL44);
        tessera::Grid m = tessera::gradient_magnitude(grid, TSR_GRADIENT_SOBEL44);
        double err = 0;
        for (size_t i = 0; i < n; ++i) {
            double want = std::sqrt(double(g[3 * i]) * g[3 * i] + double(g[3 * i + 1]) * g[3 * i + 1] +
                                    double(g[3 * i + 2]) * g[3 * i + 2]);
            err = std::max(err, std::fabs(double(m.values()[i]) - want) / (1 + want));
        }
        expect(err <= 1e-6, "gradient magnitude == |gradient|", err, 1e-6);
    }
    // Progress through the wrapper: reaches 1, and a false return cancels.
    {
        double last = 0;
        tessera::gaussian(grid, {2.0, 2.0, 2.0}, {}, [&](double f) { last = f; return true; });
        bool cancelled = false;
        try {
            tessera::gradient(grid, TSR_GRADIENT_BSPLINE, {}, [](double f) { return f < 0.5; });
        } catch (const tessera::Error& e) {
            cancelled = e.status() == TSR_ERROR_CANCELLED;
        }
        std::printf("progress reached %.2f, cancellation %s\n", last, cancelled ? "ok" : "FAIL");
        if (last != 1.0 || !cancelled) ++failures;
    }
    std::printf("%s\n", failures ? "FAILED" : "all filter comparisons passed");
    return failures ? 1 : 0;
}
