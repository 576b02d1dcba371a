/*
 * bilateral_error_paths: the C ABI of the bilateral filter (tsr_grid_bilateral,
 * tsr_bilateral_options_default). Every documented failure gives its exact
 * status, a fresh non-empty message naming the thing at fault, and leaves
 * `*out` untouched; the progress callback reaches 1, and returning 0 from it
 * cancels with TSR_ERROR_CANCELLED (also when it cancels on its first call);
 * NULL options mean the defaults; brute force and lattice agree to the
 * accuracy measured in tests/bilateral.rs. Tessera's own brute force is the
 * only reference: ITK's BilateralImageFilter is not part of this suite.
 * Plain C11.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tessera.h>

#include "expect.h"

static int sentinel_storage;
#define SENTINEL ((tsr_grid *)(void *)&sentinel_storage)

struct counter {
    int calls;
    double last;
    double cancel_at; /* returns 0 once the fraction reaches this */
};

static int on_progress(void *user, double fraction)
{
    struct counter *c = user;
    ++c->calls;
    c->last = fraction;
    return fraction < c->cancel_at;
}

/* PSNR of b against a (peak: a's value range), over n samples. */
static double psnr(const float *a, const float *b, size_t n)
{
    double se = 0.0, lo = a[0], hi = a[0];
    size_t i;
    for (i = 0; i < n; ++i) {
        double d = (double)a[i] - (double)b[i];
        se += d * d;
        lo = a[i] < lo ? a[i] : lo;
        hi = a[i] > hi ? a[i] : hi;
    }
    return 10.0 * log10((hi - lo) * (hi - lo) / (se / (double)n));
}

int main(void)
{
    tsr_grid *g = NULL, *out = SENTINEL, *brute = NULL, *lattice = NULL;
    tsr_bilateral_options o = tsr_bilateral_options_default(), bad;
    const double sigma[3] = {1.0, 1.0, 1.0};
    const double bad_sigmas[4] = {0.0, -1.0, NAN, INFINITY};
    struct counter c;
    int i;

    printf("bilateral_error_paths: Tessera %s\n", tsr_version_string());
    if (tsr_grid_create_marschner_lobb(24, &g) != TSR_OK) {
        printf("tsr_grid_create_marschner_lobb: %s\n", tsr_last_error_message());
        return 2;
    }
    EXPECT(o.struct_size == sizeof(tsr_bilateral_options) && o.method == TSR_BILATERAL_LATTICE &&
           o.sigma_range == 0.1 && o.radius_factor == 3.0 && o.units == TSR_SIGMA_VOXELS);

    printf("\n-- NULL arguments\n");
    EXPECT_ERROR(tsr_grid_bilateral(NULL, sigma, &o, NULL, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "`grid`");
    EXPECT_ERROR(tsr_grid_bilateral(g, NULL, &o, NULL, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "`sigma_spatial`");
    EXPECT_ERROR(tsr_grid_bilateral(g, sigma, &o, NULL, NULL, NULL), TSR_ERROR_NULL_ARGUMENT, "`out`");
    EXPECT(out == SENTINEL);

    printf("\n-- bad sigmas and options\n");
    for (i = 0; i < 4; ++i) {
        double s[3] = {1.0, 1.0, 1.0};
        s[2] = bad_sigmas[i];
        EXPECT_ERROR(tsr_grid_bilateral(g, s, &o, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "spatial sigma");
        bad = o;
        bad.sigma_range = bad_sigmas[i];
        EXPECT_ERROR(tsr_grid_bilateral(g, sigma, &bad, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "sigma_range");
        bad = o;
        bad.radius_factor = bad_sigmas[i];
        EXPECT_ERROR(tsr_grid_bilateral(g, sigma, &bad, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "radius_factor");
    }
    {
        /* ceil(3 x 8) = 24 voxels on an axis of 24 samples (at most 23). */
        const double wide[3] = {1.0, 8.0, 1.0};
        EXPECT_ERROR(tsr_grid_bilateral(g, wide, &o, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "radius too large");
    }
    bad = o;
    bad.method = 99;
    EXPECT_ERROR(tsr_grid_bilateral(g, sigma, &bad, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "method 99");
    bad = o;
    bad.units = 0;
    EXPECT_ERROR(tsr_grid_bilateral(g, sigma, &bad, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "units 0");
    bad = o;
    bad.struct_size = 4;
    EXPECT_ERROR(tsr_grid_bilateral(g, sigma, &bad, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    EXPECT(out == SENTINEL);

    printf("\n-- progress and cancellation\n");
    c.calls = 0;
    c.last = -1.0;
    c.cancel_at = 0.3;
    EXPECT_ERROR(tsr_grid_bilateral(g, sigma, &o, on_progress, &c, &out), TSR_ERROR_CANCELLED, "cancelled");
    EXPECT(out == SENTINEL && c.calls >= 1 && c.last >= 0.3 && c.last < 1.0);
    o.method = TSR_BILATERAL_BRUTE;
    c.calls = 0;
    c.cancel_at = 0.0; /* cancels on the first call */
    EXPECT_ERROR(tsr_grid_bilateral(g, sigma, &o, on_progress, &c, &out), TSR_ERROR_CANCELLED, "cancelled");
    EXPECT(out == SENTINEL && c.calls == 1);

    printf("\n-- success: defaults, progress to 1, brute force against lattice\n");
    c.calls = 0;
    c.cancel_at = 2.0;
    EXPECT(tsr_grid_bilateral(g, sigma, &o, on_progress, &c, &brute) == TSR_OK && brute != NULL);
    EXPECT(c.calls >= 1 && c.last == 1.0);
    EXPECT(tsr_grid_bilateral(g, sigma, NULL, NULL, NULL, &lattice) == TSR_OK && lattice != NULL);
    if (brute != NULL && lattice != NULL) {
        const float *a = NULL, *b = NULL;
        size_t na = 0, nb = 0;
        double p;
        tsr_grid_values(brute, &a, &na);
        tsr_grid_values(lattice, &b, &nb);
        p = psnr(a, b, na);
        printf("lattice vs brute force, ML 24^3, sigma 1 voxel, sigma_r 0.1: PSNR %.2f dB\n", p);
        /* Measured 41.97 dB (noise-free ML 24^3); tests/bilateral.rs has the noisy table. */
        EXPECT(na == 24 * 24 * 24 && nb == na && p > 41.5);
    }
    tsr_grid_free(brute);
    tsr_grid_free(lattice);
    tsr_grid_free(g);
    printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
