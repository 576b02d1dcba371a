/*
 * sample_grid: loads a volume (argv[1], NRRD or VTK legacy) or generates the
 * Marschner-Lobb signal on 41^3 vertices, samples a few points with nearest
 * and trilinear reconstruction (value and gradient) and, for the generated
 * volume, compares them with the analytic signal. Every call is checked; on a
 * failure the program prints tsr_last_error_message() and exits with 1.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <tessera.h>

/* Prints the failing call with its status and message; returns nonzero. */
static int failed(tsr_status status, const char *what)
{
    if (status == TSR_OK) {
        return 0;
    }
    fprintf(stderr, "sample_grid: %s failed: %s: %s\n", what,
            tsr_status_string((uint32_t)status), tsr_last_error_message());
    return 1;
}

#define CHECK(call)                                                                                \
    do {                                                                                           \
        if (failed((call), #call)) {                                                               \
            goto fail;                                                                             \
        }                                                                                          \
    } while (0)

int main(int argc, char **argv)
{
    tsr_grid *grid = NULL;
    int generated = argc < 2;
    size_t dims[3];
    double origin[3], spacing[3];
    tsr_scalar_type type = 0;
    double worst_linear = 0.0;

    printf("Tessera %s (C ABI %u, header %u)\n", tsr_version_string(), (unsigned)tsr_abi_version(),
           (unsigned)TSR_ABI_VERSION);
    if (tsr_abi_version() != TSR_ABI_VERSION) {
        fprintf(stderr, "sample_grid: library ABI %u does not match header ABI %u\n",
                (unsigned)tsr_abi_version(), (unsigned)TSR_ABI_VERSION);
        return 1;
    }

    if (generated) {
        CHECK(tsr_grid_create_marschner_lobb(41, &grid));
        printf("generated Marschner-Lobb 41^3\n");
    } else {
        CHECK(tsr_grid_load(argv[1], &grid));
        printf("loaded %s\n", argv[1]);
    }
    CHECK(tsr_grid_dims(grid, dims));
    CHECK(tsr_grid_origin(grid, origin));
    CHECK(tsr_grid_spacing(grid, spacing));
    CHECK(tsr_grid_scalar_type(grid, &type));
    printf("dims %zu x %zu x %zu, origin (%g, %g, %g), spacing (%g, %g, %g), scalar type %u\n",
           dims[0], dims[1], dims[2], origin[0], origin[1], origin[2], spacing[0], spacing[1],
           spacing[2], (unsigned)type);

    {
        /* A few points at fixed fractions of the domain (the centre, near corners, a face). */
        static const double frac[][3] = {
            {0.5, 0.5, 0.5}, {0.1, 0.2, 0.3}, {0.9, 0.15, 0.6}, {0.33, 0.77, 0.51}, {1.0, 0.5, 0.0},
        };
        const size_t n = sizeof frac / sizeof frac[0];
        tsr_sample_options nearest = tsr_sample_options_default();
        tsr_sample_options linear = tsr_sample_options_default();
        size_t i;
        int a;
        nearest.reconstruction = TSR_RECON_NEAREST;
        linear.reconstruction = TSR_RECON_LINEAR;

        printf("%-28s %-9s %12s %12s %12s %12s %s\n", "point", "recon", "value", "d/dx", "d/dy",
               "d/dz", "inside");
        for (i = 0; i < n; ++i) {
            double p[3];
            float vn, vl, gn[3], gl[3];
            uint8_t in_n = 0, in_l = 0;
            for (a = 0; a < 3; ++a) {
                p[a] = origin[a] + frac[i][a] * spacing[a] * (double)(dims[a] - 1);
            }
            CHECK(tsr_grid_sample(grid, &nearest, p, &vn, gn, &in_n));
            CHECK(tsr_grid_sample(grid, &linear, p, &vl, gl, &in_l));
            printf("(%7.4f, %7.4f, %7.4f)  %-9s %12.6f %12.6f %12.6f %12.6f %u\n", p[0], p[1], p[2],
                   "nearest", vn, gn[0], gn[1], gn[2], (unsigned)in_n);
            printf("%-28s %-9s %12.6f %12.6f %12.6f %12.6f %u\n", "", "linear", vl, gl[0], gl[1],
                   gl[2], (unsigned)in_l);
            if (generated) {
                double v, g[3];
                CHECK(tsr_marschner_lobb_eval(p, &v, g));
                printf("%-28s %-9s %12.6f %12.6f %12.6f %12.6f  |linear - exact| = %.3g\n", "",
                       "exact", v, g[0], g[1], g[2], fabs((double)vl - v));
                if (fabs((double)vl - v) > worst_linear) {
                    worst_linear = fabs((double)vl - v);
                }
            }
        }
    }

    if (generated) {
        /* Trilinear reconstruction of Marschner-Lobb at 41^3 is a poor
         * approximation by design (the signal is near Nyquist); the error stays
         * well below the signal's range [0, 1]. */
        printf("max |linear - exact| over the points: %.4g\n", worst_linear);
        if (!(worst_linear < 0.25)) {
            fprintf(stderr, "sample_grid: trilinear error %.4g is implausibly large\n", worst_linear);
            goto fail;
        }
    }
    tsr_grid_free(grid);
    return 0;

fail:
    tsr_grid_free(grid);
    return 1;
}
