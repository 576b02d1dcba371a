// sample_grid (C++): loads a volume (argv[1], NRRD or VTK legacy) or generates
// the Marschner-Lobb signal on 41^3 vertices, samples a few points with nearest
// and trilinear reconstruction (value and gradient) through the C++ wrapper
// and, for the generated volume, compares them with the analytic signal.
// Errors arrive as tessera::Error; the program prints them and exits with 1.
#include <tessera.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    try {
        std::printf("Tessera %s (C ABI %u, header %u)\n", tessera::version().c_str(),
                    tessera::abi_version(), static_cast<unsigned>(TSR_ABI_VERSION));
        if (!tessera::abi_compatible()) {
            std::fprintf(stderr, "sample_grid: library and header ABI differ\n");
            return 1;
        }
        const bool generated = argc < 2;
        tessera::Grid grid = generated ? tessera::Grid::marschner_lobb(41)
                                       : tessera::Grid::load(argv[1]);
        std::printf("%s\n", generated ? "generated Marschner-Lobb 41^3"
                                      : ("loaded " + std::string(argv[1])).c_str());
        const auto dims = grid.dims();
        const auto origin = grid.origin();
        const auto spacing = grid.spacing();
        std::printf("dims %zu x %zu x %zu, origin (%g, %g, %g), spacing (%g, %g, %g), "
                    "scalar type %u, %zu samples\n",
                    dims[0], dims[1], dims[2], origin[0], origin[1], origin[2], spacing[0],
                    spacing[1], spacing[2], grid.scalar_type(), grid.values().size);

        const std::vector<std::array<double, 3>> frac = {
            {0.5, 0.5, 0.5}, {0.1, 0.2, 0.3}, {0.9, 0.15, 0.6}, {0.33, 0.77, 0.51}, {1.0, 0.5, 0.0}};
        std::vector<std::array<double, 3>> points;
        for (const auto& f : frac) {
            std::array<double, 3> p{};
            for (size_t a = 0; a < 3; ++a) {
                p[a] = origin[a] + f[a] * spacing[a] * static_cast<double>(dims[a] - 1);
            }
            points.push_back(p);
        }

        const auto nearest = tessera::SampleOptions::nearest();
        const auto linear = tessera::SampleOptions::linear();
        // The batch call must agree with the single-point call bit for bit.
        const tessera::BatchSamples batch = grid.sample_batch(points, linear, true);

        double worst = 0.0;
        std::printf("%-28s %-9s %12s %12s %12s %12s %s\n", "point", "recon", "value", "d/dx",
                    "d/dy", "d/dz", "inside");
        for (size_t i = 0; i < points.size(); ++i) {
            const auto& p = points[i];
            const tessera::Sample sn = grid.sample(p, nearest);
            const tessera::Sample sl = grid.sample(p, linear);
            std::printf("(%7.4f, %7.4f, %7.4f)  %-9s %12.6f %12.6f %12.6f %12.6f %d\n", p[0], p[1],
                        p[2], "nearest", sn.value, sn.gradient[0], sn.gradient[1], sn.gradient[2],
                        sn.inside);
            std::printf("%-28s %-9s %12.6f %12.6f %12.6f %12.6f %d\n", "", "linear", sl.value,
                        sl.gradient[0], sl.gradient[1], sl.gradient[2], sl.inside);
            if (batch.values[i] != sl.value || batch.gradients[i] != sl.gradient) {
                std::fprintf(stderr, "sample_grid: batch and single sample differ at point %zu\n", i);
                return 1;
            }
            if (generated) {
                const tessera::AnalyticSample e = tessera::marschner_lobb_eval(p);
                const double err = std::fabs(static_cast<double>(sl.value) - e.value);
                std::printf("%-28s %-9s %12.6f %12.6f %12.6f %12.6f  |linear - exact| = %.3g\n", "",
                            "exact", e.value, e.gradient[0], e.gradient[1], e.gradient[2], err);
                worst = std::max(worst, err);
            }
        }
        if (generated) {
            // Marschner-Lobb at 41^3 is near Nyquist: trilinear is coarse, but
            // its error stays well below the signal's range [0, 1].
            std::printf("max |linear - exact| over the points: %.4g\n", worst);
            if (!(worst < 0.25)) {
                std::fprintf(stderr, "sample_grid: trilinear error %.4g is implausibly large\n", worst);
                return 1;
            }
        }
        return 0;
    } catch (const tessera::Error& e) {
        std::fprintf(stderr, "sample_grid: %s: %s\n", e.status_name(), e.what());
        return 1;
    }
}
