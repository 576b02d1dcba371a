/*
 * filter_error_paths: every documented failure of the filter C ABI
 * (tsr_grid_gaussian, tsr_grid_convolve_separable, tsr_grid_gradient,
 * tsr_grid_gradient_magnitude) gives its exact status and a fresh message
 * naming the fault, and writes nothing (out-arguments are pre-set to
 * sentinels and compared afterwards). Cancellation from a C progress callback
 * returns TSR_ERROR_CANCELLED and writes nothing. Plain C11.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tessera.h>

#include "expect.h"

struct counter {
    int calls;
    double last;
    double stop_at;
};

static int progress(void *user, double fraction)
{
    struct counter *c = (struct counter *)user;
    c->calls++;
    c->last = fraction;
    return fraction < c->stop_at;
}

int main(void)
{
    tsr_grid *grid = NULL;
    if (tsr_grid_create_marschner_lobb(17, &grid) != TSR_OK) {
        printf("cannot create the test grid: %s\n", tsr_last_error_message());
        return 1;
    }
    tsr_grid *const sentinel = (tsr_grid *)(uintptr_t)0x1234;
    tsr_grid *out = sentinel;
    const double sigma[3] = {1.0, 1.0, 1.0};
    tsr_filter_options o = tsr_filter_options_default();
    EXPECT(o.struct_size == sizeof(tsr_filter_options));
    EXPECT(o.border == TSR_BORDER_DEFAULT && o.radius_factor == 3.0);

    /* Gaussian: NULLs, bad sigma, too large a radius, bad options. */
    EXPECT_ERROR(tsr_grid_gaussian(NULL, sigma, NULL, NULL, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_ERROR(tsr_grid_gaussian(grid, NULL, NULL, NULL, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "sigma");
    EXPECT_ERROR(tsr_grid_gaussian(grid, sigma, NULL, NULL, NULL, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    const double zero[3] = {1.0, 0.0, 1.0};
    EXPECT_ERROR(tsr_grid_gaussian(grid, zero, NULL, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "sigma");
    const double negative[3] = {-1.0, 1.0, 1.0};
    EXPECT_ERROR(tsr_grid_gaussian(grid, negative, NULL, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "sigma");
    const double nan3[3] = {1.0, 1.0, NAN};
    EXPECT_ERROR(tsr_grid_gaussian(grid, nan3, NULL, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "sigma");
    const double huge[3] = {1.0, 6.0, 1.0}; /* radius 18 > 17 samples */
    EXPECT_ERROR(tsr_grid_gaussian(grid, huge, NULL, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "radius");
    tsr_filter_options bad = o;
    bad.struct_size = 2;
    EXPECT_ERROR(tsr_grid_gaussian(grid, sigma, &bad, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    bad = o;
    bad.border = 77;
    EXPECT_ERROR(tsr_grid_gaussian(grid, sigma, &bad, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "border");
    bad = o;
    bad.sigma_units = 9;
    EXPECT_ERROR(tsr_grid_gaussian(grid, sigma, &bad, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "sigma units");
    bad = o;
    bad.radius_factor = -1.0;
    EXPECT_ERROR(tsr_grid_gaussian(grid, sigma, &bad, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "radius factor");
    bad = o;
    bad.border = TSR_BORDER_CONSTANT;
    bad.border_value = INFINITY;
    EXPECT_ERROR(tsr_grid_gaussian(grid, sigma, &bad, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "border_value");
    EXPECT(out == sentinel);

    /* Separable convolution: even or non-finite kernels, too long, renormalised derivative. */
    const double even[2] = {0.5, 0.5};
    EXPECT_ERROR(tsr_grid_convolve_separable(grid, even, 2, NULL, 0, NULL, 0, NULL, NULL, NULL, &out),
                 TSR_ERROR_INVALID_ARGUMENT, "odd");
    const double inf3[3] = {0.0, INFINITY, 0.0};
    EXPECT_ERROR(tsr_grid_convolve_separable(grid, NULL, 0, inf3, 3, NULL, 0, NULL, NULL, NULL, &out),
                 TSR_ERROR_INVALID_ARGUMENT, "ky");
    EXPECT_ERROR(tsr_grid_convolve_separable(grid, NULL, 0, NULL, 3, NULL, 0, NULL, NULL, NULL, &out),
                 TSR_ERROR_NULL_ARGUMENT, "ky");
    double longk[37];
    for (int i = 0; i < 37; ++i) longk[i] = 1.0 / 37.0;
    EXPECT_ERROR(tsr_grid_convolve_separable(grid, NULL, 0, NULL, 0, longk, 37, NULL, NULL, NULL, &out),
                 TSR_ERROR_INVALID_ARGUMENT, "axis 2");
    const double deriv[3] = {-0.5, 0.0, 0.5};
    tsr_filter_options renorm = o;
    renorm.border = TSR_BORDER_RENORMALIZE;
    EXPECT_ERROR(tsr_grid_convolve_separable(grid, deriv, 3, NULL, 0, NULL, 0, &renorm, NULL, NULL, &out),
                 TSR_ERROR_INVALID_ARGUMENT, "non-negative");
    EXPECT(out == sentinel);

    /* Gradient: operator, buffer too small, renormalise, NULL buffer. */
    const size_t n = 17 * 17 * 17;
    float *g = (float *)malloc(3 * n * sizeof(float));
    for (size_t i = 0; i < 3 * n; ++i) g[i] = -7.0f;
    EXPECT_ERROR(tsr_grid_gradient(grid, 99, NULL, g, 3 * n, NULL, NULL), TSR_ERROR_INVALID_ARGUMENT, "operator");
    EXPECT_ERROR(tsr_grid_gradient(grid, TSR_GRADIENT_SOBEL44, NULL, g, 3 * n - 1, NULL, NULL),
                 TSR_ERROR_INVALID_ARGUMENT, "capacity");
    EXPECT_ERROR(tsr_grid_gradient(grid, TSR_GRADIENT_SOBEL44, &renorm, g, 3 * n, NULL, NULL),
                 TSR_ERROR_INVALID_ARGUMENT, "renormalize");
    EXPECT_ERROR(tsr_grid_gradient(grid, TSR_GRADIENT_SOBEL44, NULL, NULL, 3 * n, NULL, NULL),
                 TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_grid_gradient_magnitude(grid, 0, NULL, NULL, NULL, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "operator");
    int untouched = 1;
    for (size_t i = 0; i < 3 * n; ++i) untouched &= g[i] == -7.0f;
    EXPECT(untouched);
    EXPECT(out == sentinel);

    /* Cancellation from C: status, nothing written, the callback saw < 1. */
    struct counter c = {0, 0.0, 0.5};
    EXPECT_ERROR(tsr_grid_gaussian(grid, sigma, NULL, progress, &c, &out), TSR_ERROR_CANCELLED, "cancel");
    EXPECT(out == sentinel && c.calls > 0 && c.last >= 0.5 && c.last < 1.0);
    c.calls = 0;
    EXPECT_ERROR(tsr_grid_gradient(grid, TSR_GRADIENT_CENTRAL_DIFFERENCE, NULL, g, 3 * n, progress, &c),
                 TSR_ERROR_CANCELLED, "cancel");
    untouched = 1;
    for (size_t i = 0; i < 3 * n; ++i) untouched &= g[i] == -7.0f;
    EXPECT(untouched && c.calls > 0);
    EXPECT_ERROR(tsr_grid_gradient_magnitude(grid, TSR_GRADIENT_SOBEL32, NULL, progress, &c, &out),
                 TSR_ERROR_CANCELLED, "cancel");
    EXPECT(out == sentinel);

    /* And the successful calls, with a callback that lets them finish. */
    c.stop_at = 2.0;
    c.calls = 0;
    EXPECT(tsr_grid_gaussian(grid, sigma, NULL, progress, &c, &out) == TSR_OK && out != sentinel);
    EXPECT(c.last == 1.0 && c.calls <= 101);
    tsr_grid_free(out);
    EXPECT(tsr_grid_gradient(grid, TSR_GRADIENT_BSPLINE, NULL, g, 3 * n, progress, &c) == TSR_OK);
    EXPECT(g[3 * (8 + 17 * (8 + 17 * 8)) + 2] != -7.0f);
    out = NULL;
    EXPECT(tsr_grid_gradient_magnitude(grid, TSR_GRADIENT_VTK_SOBEL, NULL, NULL, NULL, &out) == TSR_OK);
    tsr_grid_free(out);
    out = NULL;
    const double box[3] = {1.0 / 3, 1.0 / 3, 1.0 / 3};
    EXPECT(tsr_grid_convolve_separable(grid, box, 3, box, 3, NULL, 0, NULL, NULL, NULL, &out) == TSR_OK);
    tsr_grid_free(out);

    free(g);
    tsr_grid_free(grid);
    printf("%d checks, %d failures\n", checks, failures);
    return failures ? 1 : 0;
}
