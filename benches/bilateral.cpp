// bilateral: the permutohedral-lattice bilateral filter against Tessera's
// brute force (the reference: Tessera's own; no library in the suite has a
// 3D bilateral) on a noisy Marschner-Lobb volume, with 1 and 2 threads
// (tsr_set_num_threads), in one run on the same input.
//
//   bilateral [--size N] [--sub M] [--sigma S] [--sigma-range R] [--noise A] [--seed N]
//
// Defaults: 256^3 float Marschner-Lobb plus Gaussian noise of sigma 0.05
// (std::mt19937_64 + std::normal_distribution, seed 1), sigma_d = 4 voxels,
// sigma_r = 0.1, radius factor 3 (brute-force box of ceil(3 sigma) = 12 voxels
// each side). The lattice filters the whole volume. The brute force is too
// slow for the whole volume (~5e11 taps), so it filters the central block of
// M^3 outputs (default 32^3) together with the 12-voxel margin its
// neighbourhoods need, cut out of the same volume: its M^3 interior outputs
// equal the full-volume brute force exactly. Its time is extrapolated to the
// whole volume by the number of taps (the cost is one exp per tap), and the
// lattice is compared with it (PSNR with the brute force's value range as
// peak, relative L2) on those M^3 samples. The lattice's outputs for 1 and 2
// threads must be bit-identical, or the run fails.
#include <tessera.h>

#include "bench_common.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::vector<float> values_of(const tsr_grid* g) {
    const float* v = nullptr;
    size_t n = 0;
    check(tsr_grid_values(g, &v, &n), "tsr_grid_values");
    return std::vector<float>(v, v + n);
}

tsr_grid* make_grid(size_t nx, size_t ny, size_t nz, const std::vector<float>& v) {
    const size_t dims[3] = {nx, ny, nz};
    const double origin[3] = {0, 0, 0}, spacing[3] = {1, 1, 1};
    tsr_grid* g = nullptr;
    check(tsr_grid_create(dims, origin, spacing, TSR_SCALAR_F32, v.data(), v.size(), &g), "tsr_grid_create");
    return g;
}

// Taps of the clipped box of radius r over an axis of n samples.
double axis_taps(size_t n, size_t r) {
    double t = 0;
    for (size_t i = 0; i < n; ++i) {
        t += static_cast<double>(std::min(i + r, n - 1) - (i >= r ? i - r : 0) + 1);
    }
    return t;
}

} // namespace

int main(int argc, char** argv) {
    size_t n = 256, m = 32;
    double sigma = 4.0, sigma_r = 0.1, noise = 0.05;
    unsigned long seed = 1;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        const char* v = argv[i + 1];
        if (a == "--size") n = std::strtoul(v, nullptr, 10);
        else if (a == "--sub") m = std::strtoul(v, nullptr, 10);
        else if (a == "--sigma") sigma = std::atof(v);
        else if (a == "--sigma-range") sigma_r = std::atof(v);
        else if (a == "--noise") noise = std::atof(v);
        else if (a == "--seed") seed = std::strtoul(v, nullptr, 10);
        else {
            std::fprintf(stderr, "unknown argument %s\n", a.c_str());
            return 2;
        }
    }
    tsr_bilateral_options opts = tsr_bilateral_options_default();
    opts.sigma_range = sigma_r;
    const size_t r = static_cast<size_t>(std::ceil(opts.radius_factor * sigma));
    const size_t c = m + 2 * r;
    if (c > n) {
        std::fprintf(stderr, "sub-block %zu + 2 x %zu margin exceeds the volume %zu\n", m, r, n);
        return 2;
    }
    std::printf("bilateral: Tessera %s, %s\n", tsr_version_string(), cpu_model().c_str());
    std::printf("noisy Marschner-Lobb %zu^3 float (noise sigma %g, seed %lu), sigma_d %g voxels, "
                "sigma_r %g, brute-force radius %zu\n", n, noise, seed, sigma, sigma_r, r);

    tsr_grid* ml = nullptr;
    check(tsr_grid_create_marschner_lobb(n, &ml), "tsr_grid_create_marschner_lobb");
    std::vector<float> v = values_of(ml);
    tsr_grid_free(ml);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0.0, noise);
    for (float& x : v) {
        x = static_cast<float>(x + gauss(rng));
    }
    tsr_grid* grid = make_grid(n, n, n, v);
    // The central block with its margin.
    const size_t o = (n - c) / 2;
    std::vector<float> crop(c * c * c);
    for (size_t k = 0; k < c; ++k)
        for (size_t j = 0; j < c; ++j)
            for (size_t i = 0; i < c; ++i)
                crop[i + c * (j + c * k)] = v[(o + i) + n * ((o + j) + n * (o + k))];
    tsr_grid* block = make_grid(c, c, c, crop);
    const double taps_full = std::pow(axis_taps(n, r), 3), taps_block = std::pow(axis_taps(c, r), 3);

    const double s3[3] = {sigma, sigma, sigma};
    double t_lattice[2] = {0, 0}, t_brute[2] = {0, 0};
    std::vector<float> lat[2], brute;
    for (uint32_t threads = 1; threads <= 2; ++threads) {
        check(tsr_set_num_threads(threads), "tsr_set_num_threads");
        tsr_grid* out = nullptr;
        opts.method = TSR_BILATERAL_LATTICE;
        double t0 = now();
        check(tsr_grid_bilateral(grid, s3, &opts, nullptr, nullptr, &out), "lattice");
        t_lattice[threads - 1] = now() - t0;
        lat[threads - 1] = values_of(out);
        tsr_grid_free(out);
        opts.method = TSR_BILATERAL_BRUTE;
        t0 = now();
        check(tsr_grid_bilateral(block, s3, &opts, nullptr, nullptr, &out), "brute force");
        t_brute[threads - 1] = (now() - t0) * taps_full / taps_block;
        brute = values_of(out);
        tsr_grid_free(out);
        std::printf("  %u thread%s: lattice %8.2f s (whole volume), brute force %8.2f s on the %zu^3 block "
                    "-> %9.1f s extrapolated\n", threads, threads == 1 ? " " : "s", t_lattice[threads - 1],
                    t_brute[threads - 1] * taps_block / taps_full, c, t_brute[threads - 1]);
    }
    if (lat[0] != lat[1]) {
        std::printf("FAIL: lattice output differs between 1 and 2 threads\n");
        return 1;
    }
    double se = 0, norm = 0, lo = 1e300, hi = -1e300;
    for (size_t k = 0; k < m; ++k)
        for (size_t j = 0; j < m; ++j)
            for (size_t i = 0; i < m; ++i) {
                const double b = brute[(r + i) + c * ((r + j) + c * (r + k))];
                const double l = lat[0][(o + r + i) + n * ((o + r + j) + n * (o + r + k))];
                se += (b - l) * (b - l);
                norm += b * b;
                lo = std::min(lo, b);
                hi = std::max(hi, b);
            }
    const double psnr = 10 * std::log10((hi - lo) * (hi - lo) / (se / static_cast<double>(m * m * m)));
    std::printf("\n| threads | lattice s | brute force s (extrapolated) | speed-up |\n|---|---|---|---|\n");
    for (int t = 0; t < 2; ++t) {
        std::printf("| %d | %.2f | %.1f | %.0fx |\n", t + 1, t_lattice[t], t_brute[t], t_brute[t] / t_lattice[t]);
    }
    std::printf("\nlattice vs brute force on the central %zu^3 outputs: PSNR %.2f dB (peak %.3f), "
                "relative L2 %.4f; 1- and 2-thread lattice outputs bit-identical\n",
                m, psnr, hi - lo, std::sqrt(se / norm));
    const bool ok = t_brute[1] / t_lattice[1] >= 10.0 && psnr >= 30.0;
    std::printf("target (lattice >= 10x brute force at 2 threads, PSNR >= 30 dB): %s\n", ok ? "met" : "NOT met");
    tsr_grid_free(block);
    tsr_grid_free(grid);
    return 0;
}
