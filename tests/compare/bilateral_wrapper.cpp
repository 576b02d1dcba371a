// bilateral_wrapper: tessera::bilateral (C++ wrapper over tsr_grid_bilateral):
// both methods give a grid of the input's geometry that agree to the measured
// accuracy, bad σ throws Error(TSR_ERROR_INVALID_ARGUMENT), and a progress
// lambda that returns false throws Error(TSR_ERROR_CANCELLED).
#include <tessera.hpp>

#include <cmath>
#include <cstdio>

namespace {
int failures = 0;

void expect(bool ok, const char* what) {
    std::printf("[%s] %s\n", ok ? "ok" : "FAIL", what);
    if (!ok) {
        ++failures;
    }
}
} // namespace

int main() {
    const tessera::Grid g = tessera::Grid::marschner_lobb(24);
    const std::array<double, 3> sigma{1.5, 1.5, 1.5};
    const tessera::Grid lattice = tessera::bilateral(g, sigma);
    const tessera::Grid brute =
        tessera::bilateral(g, sigma, tessera::BilateralOptions(TSR_BILATERAL_BRUTE, 0.1));
    expect(lattice.dims() == g.dims() && brute.dims() == g.dims(), "geometry kept");
    const tessera::Values a = brute.values(), b = lattice.values();
    double se = 0.0;
    for (size_t i = 0; i < a.size; ++i) {
        const double d = static_cast<double>(a[i]) - static_cast<double>(b[i]);
        se += d * d;
    }
    const double rms = std::sqrt(se / static_cast<double>(a.size));
    std::printf("lattice vs brute force: RMS %.3g (signal range 1)\n", rms);
    expect(rms < 0.006, "lattice RMS difference < 0.006 (measured 0.0053)");

    try {
        tessera::bilateral(g, {1.0, 0.0, 1.0});
        expect(false, "sigma 0 throws");
    } catch (const tessera::Error& e) {
        expect(e.status() == TSR_ERROR_INVALID_ARGUMENT, "sigma 0 throws TSR_ERROR_INVALID_ARGUMENT");
    }
    int calls = 0;
    try {
        tessera::bilateral(g, sigma, {}, [&](double f) {
            ++calls;
            return f < 0.5;
        });
        expect(false, "cancelling lambda throws");
    } catch (const tessera::Error& e) {
        expect(e.status() == TSR_ERROR_CANCELLED && calls >= 1, "cancelling lambda throws TSR_ERROR_CANCELLED");
    }
    return failures == 0 ? 0 : 1;
}
