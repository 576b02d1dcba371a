// Helpers shared by the VTK comparison tests: check reporting, status checks,
// a view of a grid's samples, kernel constants for error bounds, and max/RMS
// differences between result vectors.
#ifndef TESSERA_COMPARE_COMMON_HPP
#define TESSERA_COMPARE_COMMON_HPP

#include <tessera.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

int failures = 0;

inline void expect(bool ok, const char* what) {
    std::printf("  [%s] %s\n", ok ? "ok" : "FAIL", what);
    if (!ok) {
        ++failures;
    }
}

inline void check_status(tsr_status s, const char* what) {
    if (s != TSR_OK) {
        std::fprintf(stderr, "%s failed: %s: %s\n", what, tsr_status_string(static_cast<uint32_t>(s)),
                     tsr_last_error_message());
        std::exit(1);
    }
}

// A grid's samples and geometry, borrowed from Tessera.
struct Volume {
    std::array<size_t, 3> dims{};
    std::array<double, 3> origin{}, spacing{};
    const float* values = nullptr;
    size_t count = 0;

    float at(size_t i, size_t j, size_t k) const { return values[i + dims[0] * (j + dims[1] * k)]; }
};

struct KernelConstants {
    double W = 0.0, E = 0.0, F = 0.0, G = 0.0;
};

// Constants of a cubic kernel, from tsr_kernel_weights over alpha in [0, 1]
// (as in compare_vtk_cubic): W = max sum|w|, E = max sum|e| with e the first
// derivative weights on differences, F = max sum|d1|, G = max sum|g| (second
// derivative on differences).
inline KernelConstants kernel_constants(const tsr_kernel& k) {
    KernelConstants c;
    const int steps = 20000;
    for (int s = 0; s <= steps; ++s) {
        const double alpha = static_cast<double>(s) / steps;
        double w[4], d1[4], d2[4];
        check_status(tsr_kernel_weights(&k, alpha, w, d1, d2), "tsr_kernel_weights");
        double sw = 0.0, sd = 0.0, se = 0.0, sg = 0.0, cum1 = 0.0, cum2 = 0.0;
        for (int i = 0; i < 4; ++i) {
            sw += std::fabs(w[i]);
            sd += std::fabs(d1[i]);
            if (i < 3) {
                cum1 += d1[i];
                cum2 += d2[i];
                se += std::fabs(cum1);
                sg += std::fabs(cum2);
            }
        }
        c.W = std::max(c.W, sw);
        c.E = std::max(c.E, se);
        c.F = std::max(c.F, sd);
        c.G = std::max(c.G, sg);
    }
    const double margin = 1.0 + 1e-6;
    c.W *= margin;
    c.E *= margin;
    c.F *= margin;
    c.G *= margin;
    return c;
}

struct Diff {
    double max = 0.0, rms = 0.0;
    size_t worst = 0, count = 0;
};

// |a - b| over the points selected by `use` (all when empty).
template <class A, class B>
Diff difference(const std::vector<A>& a, const std::vector<B>& b, const std::vector<char>& use = {}) {
    Diff d;
    double sum_sq = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
        if (!use.empty() && !use[i]) continue;
        const double e = std::fabs(static_cast<double>(a[i]) - static_cast<double>(b[i]));
        if (e > d.max) {
            d.max = e;
            d.worst = i;
        }
        sum_sq += e * e;
        ++d.count;
    }
    d.rms = d.count ? std::sqrt(sum_sq / static_cast<double>(d.count)) : 0.0;
    return d;
}

} // namespace

#endif
