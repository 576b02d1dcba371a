/*
 * recon_error_paths: every documented failure of the reconstruction C ABI
 * (tsr_kernel_*, tsr_sampler_*, tsr_grid_bspline_coefficients,
 * tsr_grid_resample) gives its exact status, a fresh non-empty message from
 * tsr_last_error_message() that names the thing at fault, and leaves every
 * out-argument untouched (each is pre-set to a sentinel and compared
 * afterwards). Also: the boundary cases that must succeed (1-sample axes,
 * alpha = 0 and 1, NULL optional outputs, n = 0), Hessians only from C^2
 * kernels with direct evaluation, and a sampler that outlives its grid and is
 * shared by several threads. Plain C11.
 */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tessera.h>

#include "expect.h"
#include "progress_callbacks.h"

static int sentinel_storage;
#define SENTINEL_GRID ((tsr_grid *)(void *)&sentinel_storage)
#define SENTINEL_SAMPLER ((tsr_sampler *)(void *)&sentinel_storage)

static tsr_grid *make_grid(size_t nx, size_t ny, size_t nz)
{
    size_t dims[3];
    double origin[3] = {0.0, 0.0, 0.0}, spacing[3] = {0.5, 0.25, 1.0};
    size_t n = nx * ny * nz, i;
    float *data = malloc(n * sizeof *data);
    tsr_grid *g = NULL;
    dims[0] = nx;
    dims[1] = ny;
    dims[2] = nz;
    if (data == NULL) {
        exit(2);
    }
    for (i = 0; i < n; ++i) {
        data[i] = (float)sin(0.37 * (double)i) + 0.01f * (float)i;
    }
    if (tsr_grid_create(dims, origin, spacing, TSR_SCALAR_F32, data, n, &g) != TSR_OK) {
        printf("tsr_grid_create(%zu, %zu, %zu): %s\n", nx, ny, nz, tsr_last_error_message());
        exit(2);
    }
    free(data);
    return g;
}

static tsr_kernel preset(uint32_t which)
{
    tsr_kernel k = tsr_kernel_default();
    if (tsr_kernel_preset(which, &k) != TSR_OK) {
        printf("tsr_kernel_preset(%u): %s\n", (unsigned)which, tsr_last_error_message());
        exit(2);
    }
    return k;
}

static int same_bytes(const void *a, const void *b, size_t n) { return memcmp(a, b, n) == 0; }

static void kernels(void)
{
    tsr_kernel k = tsr_kernel_default(), sentinel, bad;
    tsr_sampler_options o = tsr_sampler_options_default();
    double w[4] = {-7, -7, -7, -7}, d1[4] = {-7, -7, -7, -7}, d2[4] = {-7, -7, -7, -7};
    const double seven[4] = {-7, -7, -7, -7};
    uint32_t p;

    printf("\n-- tsr_kernel_default / tsr_kernel_preset / tsr_kernel_weights\n");
    EXPECT(k.struct_size == sizeof(tsr_kernel) && k.type == TSR_KERNEL_KEYS && k.v == -0.5);
    EXPECT(o.struct_size == sizeof(tsr_sampler_options) && o.outside == TSR_OUTSIDE_CLAMP &&
           o.outside_value == 0.0f && o.evaluation == TSR_EVAL_DIRECT);

    memset(&sentinel, 0x5A, sizeof sentinel);
    k = sentinel;
    EXPECT_ERROR(tsr_kernel_preset(TSR_PRESET_CATMULL_ROM, NULL), TSR_ERROR_NULL_ARGUMENT, "`out`");
    EXPECT_ERROR(tsr_kernel_preset(99, &k), TSR_ERROR_INVALID_ARGUMENT, "preset 99");
    EXPECT_ERROR(tsr_kernel_preset(0, &k), TSR_ERROR_INVALID_ARGUMENT, "preset 0");
    EXPECT(same_bytes(&k, &sentinel, sizeof k));
    {
        const uint32_t types[8] = {0, TSR_KERNEL_KEYS, TSR_KERNEL_BC, TSR_KERNEL_BC, TSR_KERNEL_BC,
                                   TSR_KERNEL_INTERPOLATING_BSPLINE, TSR_KERNEL_LINEAR, TSR_KERNEL_NEAREST};
        int all = 1;
        for (p = 1; p <= 7; ++p) {
            tsr_kernel q = preset(p);
            all = all && q.struct_size == sizeof(tsr_kernel) && q.type == types[p];
        }
        EXPECT(all);
        k = preset(TSR_PRESET_MITCHELL);
        EXPECT(k.b == 1.0 / 3.0 && k.c == 1.0 / 3.0);
        k = preset(TSR_PRESET_NOTCH);
        EXPECT(k.b == 1.5 && k.c == -0.25);
    }

    k = preset(TSR_PRESET_CATMULL_ROM);
    EXPECT_ERROR(tsr_kernel_weights(NULL, 0.5, w, d1, d2), TSR_ERROR_NULL_ARGUMENT, "`kernel`");
    EXPECT_ERROR(tsr_kernel_weights(&k, 0.5, NULL, d1, d2), TSR_ERROR_NULL_ARGUMENT, "`w`");
    EXPECT_ERROR(tsr_kernel_weights(&k, -0.25, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "alpha");
    EXPECT_ERROR(tsr_kernel_weights(&k, 1.5, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "alpha");
    EXPECT_ERROR(tsr_kernel_weights(&k, nextafter(1.0, 2.0), w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "alpha");
    EXPECT_ERROR(tsr_kernel_weights(&k, -0.0 - 1e-300, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "alpha");
    EXPECT_ERROR(tsr_kernel_weights(&k, NAN, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "alpha");
    EXPECT_ERROR(tsr_kernel_weights(&k, INFINITY, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "alpha");
    bad = k;
    bad.type = 42;
    EXPECT_ERROR(tsr_kernel_weights(&bad, 0.5, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "kernel type 42");
    bad.type = 0;
    EXPECT_ERROR(tsr_kernel_weights(&bad, 0.5, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "kernel type 0");
    bad = k;
    bad.v = NAN;
    EXPECT_ERROR(tsr_kernel_weights(&bad, 0.5, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "finite");
    bad.v = -INFINITY;
    EXPECT_ERROR(tsr_kernel_weights(&bad, 0.5, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "finite");
    bad = preset(TSR_PRESET_MITCHELL);
    bad.b = INFINITY;
    EXPECT_ERROR(tsr_kernel_weights(&bad, 0.5, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "finite");
    bad = preset(TSR_PRESET_MITCHELL);
    bad.c = NAN;
    EXPECT_ERROR(tsr_kernel_weights(&bad, 0.5, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "finite");
    bad = k;
    bad.struct_size = 0;
    EXPECT_ERROR(tsr_kernel_weights(&bad, 0.5, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "`kernel`: struct_size");
    bad.struct_size = 4;
    EXPECT_ERROR(tsr_kernel_weights(&bad, 0.5, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    bad.struct_size = (uint32_t)sizeof(tsr_kernel) + 8;
    EXPECT_ERROR(tsr_kernel_weights(&bad, 0.5, w, d1, d2), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    /* Parameters of the types that do not use them are ignored. */
    bad = preset(TSR_PRESET_INTERPOLATING_BSPLINE);
    bad.v = NAN;
    bad.b = INFINITY;
    EXPECT(same_bytes(w, seven, sizeof w) && same_bytes(d1, seven, sizeof d1) && same_bytes(d2, seven, sizeof d2));
    EXPECT_OK(tsr_kernel_weights(&bad, 0.5, w, NULL, NULL));

    /* Valid edges: alpha = 0 and 1, NULL derivative outputs; known values. */
    EXPECT_OK(tsr_kernel_weights(&k, 0.0, w, NULL, NULL));
    EXPECT(w[0] == 0.0 && w[1] == 1.0 && w[2] == 0.0 && w[3] == 0.0);
    EXPECT_OK(tsr_kernel_weights(&k, 1.0, w, d1, NULL));
    EXPECT(w[0] == 0.0 && w[1] == 0.0 && w[2] == 1.0 && w[3] == 0.0);
    EXPECT_OK(tsr_kernel_weights(&k, 0.5, w, d1, d2));
    EXPECT(w[0] == -0.0625 && w[1] == 0.5625 && w[2] == 0.5625 && w[3] == -0.0625);
    EXPECT(fabs(d1[0] + d1[1] + d1[2] + d1[3]) < 1e-15 && fabs(-d1[0] + d1[2] + 2 * d1[3] - 1.0) < 1e-15);
    k = preset(TSR_PRESET_NEAREST);
    EXPECT_OK(tsr_kernel_weights(&k, 0.25, w, d1, d2));
    EXPECT(w[1] == 1.0 && d1[1] == 0.0 && d2[1] == 0.0);
}

static void creation(void)
{
    tsr_grid *g = make_grid(6, 5, 4);
    tsr_sampler *out = SENTINEL_SAMPLER;
    tsr_kernel k = preset(TSR_PRESET_CATMULL_ROM), bad;

    printf("\n-- tsr_sampler_create\n");
    EXPECT_ERROR(tsr_sampler_create(NULL, &k, &out), TSR_ERROR_NULL_ARGUMENT, "`grid`");
    EXPECT_ERROR(tsr_sampler_create(g, &k, NULL), TSR_ERROR_NULL_ARGUMENT, "`out`");
    bad = k;
    bad.type = 17;
    EXPECT_ERROR(tsr_sampler_create(g, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "kernel type 17");
    bad = k;
    bad.v = NAN;
    EXPECT_ERROR(tsr_sampler_create(g, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "finite");
    bad = preset(TSR_PRESET_B_SPLINE);
    bad.c = INFINITY;
    EXPECT_ERROR(tsr_sampler_create(g, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "finite");
    bad = k;
    bad.struct_size = 3;
    EXPECT_ERROR(tsr_sampler_create(g, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    EXPECT(out == SENTINEL_SAMPLER);

    /* Grids too small for a cubic: 2 or 3 samples on an axis; 1 is allowed. */
    {
        tsr_grid *x3 = make_grid(3, 5, 5), *z3 = make_grid(5, 5, 3), *y2 = make_grid(5, 2, 5);
        tsr_grid *flat = make_grid(1, 5, 5), *line = make_grid(5, 1, 1), *point = make_grid(1, 1, 1);
        tsr_grid *two = make_grid(2, 2, 2);
        tsr_kernel ib = preset(TSR_PRESET_INTERPOLATING_BSPLINE), lin = preset(TSR_PRESET_LINEAR);
        tsr_kernel nea = preset(TSR_PRESET_NEAREST), mit = preset(TSR_PRESET_MITCHELL);
        tsr_sampler *s = NULL;
        EXPECT_ERROR(tsr_sampler_create(x3, &k, &out), TSR_ERROR_INVALID_ARGUMENT, "axis 0 has 3 samples");
        EXPECT_ERROR(tsr_sampler_create(z3, &k, &out), TSR_ERROR_INVALID_ARGUMENT, "axis 2 has 3 samples");
        EXPECT_ERROR(tsr_sampler_create(y2, &mit, &out), TSR_ERROR_INVALID_ARGUMENT, "axis 1 has 2 samples");
        EXPECT_ERROR(tsr_sampler_create(x3, &ib, &out), TSR_ERROR_INVALID_ARGUMENT, "at least 4");
        EXPECT_ERROR(tsr_sampler_create(x3, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "catmull-rom");
        EXPECT(out == SENTINEL_SAMPLER);
        EXPECT_OK(tsr_sampler_create(flat, &k, &s));
        tsr_sampler_free(s);
        s = NULL;
        EXPECT_OK(tsr_sampler_create(line, &ib, &s));
        tsr_sampler_free(s);
        s = NULL;
        EXPECT_OK(tsr_sampler_create(point, &ib, &s));
        tsr_sampler_free(s);
        s = NULL;
        EXPECT_OK(tsr_sampler_create(x3, &lin, &s));
        tsr_sampler_free(s);
        s = NULL;
        EXPECT_OK(tsr_sampler_create(two, &lin, &s));
        tsr_sampler_free(s);
        s = NULL;
        EXPECT_OK(tsr_sampler_create(two, &nea, &s));
        tsr_sampler_free(s);
        s = NULL;
        tsr_grid_free(x3);
        tsr_grid_free(z3);
        tsr_grid_free(y2);
        tsr_grid_free(flat);
        tsr_grid_free(line);
        tsr_grid_free(point);
        tsr_grid_free(two);
    }

    /* NULL kernel means Catmull-Rom. */
    {
        tsr_sampler *a = NULL, *b = NULL;
        const double p[3] = {1.3, 0.6, 1.7};
        float va = 1.0f, vb = 2.0f, ga[3], gb[3];
        EXPECT_OK(tsr_sampler_create(g, NULL, &a));
        EXPECT_OK(tsr_sampler_create(g, &k, &b));
        EXPECT_OK(tsr_sampler_sample(a, NULL, p, &va, ga, NULL, NULL));
        EXPECT_OK(tsr_sampler_sample(b, NULL, p, &vb, gb, NULL, NULL));
        EXPECT(same_bytes(&va, &vb, sizeof va) && same_bytes(ga, gb, sizeof ga));
        tsr_sampler_free(a);
        tsr_sampler_free(b);
    }
    tsr_sampler_free(NULL); /* must be harmless */
    tsr_grid_free(g);
}

static void single_point(void)
{
    tsr_grid *g = make_grid(7, 6, 5);
    tsr_sampler *cr = NULL, *ib = NULL, *bs = NULL, *keys = NULL;
    tsr_kernel kk = tsr_kernel_default(), kib = preset(TSR_PRESET_INTERPOLATING_BSPLINE),
               kbs = preset(TSR_PRESET_B_SPLINE);
    tsr_sampler_options o = tsr_sampler_options_default(), bad;
    const double p[3] = {1.1, 0.7, 2.2};
    float value = -7.0f, grad[3] = {-7.0f, -7.0f, -7.0f}, hess[6] = {-7, -7, -7, -7, -7, -7};
    const float seven[6] = {-7, -7, -7, -7, -7, -7};
    uint8_t inside = 7;

    printf("\n-- tsr_sampler_sample\n");
    kk.v = -0.75;
    if (tsr_sampler_create(g, NULL, &cr) != TSR_OK || tsr_sampler_create(g, &kib, &ib) != TSR_OK ||
        tsr_sampler_create(g, &kbs, &bs) != TSR_OK || tsr_sampler_create(g, &kk, &keys) != TSR_OK) {
        report(0, __LINE__, "tsr_sampler_create", tsr_last_error_message());
        return;
    }
    EXPECT_ERROR(tsr_sampler_sample(NULL, &o, p, &value, grad, NULL, &inside), TSR_ERROR_NULL_ARGUMENT, "`sampler`");
    EXPECT_ERROR(tsr_sampler_sample(cr, &o, NULL, &value, grad, NULL, &inside), TSR_ERROR_NULL_ARGUMENT, "`point`");
    EXPECT_ERROR(tsr_sampler_sample(cr, &o, p, NULL, grad, NULL, &inside), TSR_ERROR_NULL_ARGUMENT, "`value`");
    {
        const double nanp[3] = {0.5, NAN, 0.5}, infp[3] = {INFINITY, 0.5, 0.5};
        EXPECT_ERROR(tsr_sampler_sample(cr, &o, nanp, &value, grad, NULL, &inside), TSR_ERROR_INVALID_ARGUMENT, "non-finite");
        EXPECT_ERROR(tsr_sampler_sample(ib, &o, infp, &value, grad, hess, &inside), TSR_ERROR_INVALID_ARGUMENT, "non-finite");
    }
    bad = o;
    bad.struct_size = 0;
    EXPECT_ERROR(tsr_sampler_sample(cr, &bad, p, &value, grad, NULL, &inside), TSR_ERROR_INVALID_ARGUMENT, "`options`: struct_size");
    bad.struct_size = (uint32_t)sizeof(tsr_sampler_options) + 4;
    EXPECT_ERROR(tsr_sampler_sample(cr, &bad, p, &value, grad, NULL, &inside), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    bad = o;
    bad.evaluation = 99;
    EXPECT_ERROR(tsr_sampler_sample(cr, &bad, p, &value, grad, NULL, &inside), TSR_ERROR_INVALID_ARGUMENT, "evaluation 99");
    bad.evaluation = 0;
    EXPECT_ERROR(tsr_sampler_sample(cr, &bad, p, &value, grad, NULL, &inside), TSR_ERROR_INVALID_ARGUMENT, "evaluation 0");
    bad = o;
    bad.outside = 77;
    EXPECT_ERROR(tsr_sampler_sample(cr, &bad, p, &value, grad, NULL, &inside), TSR_ERROR_INVALID_ARGUMENT, "outside mode 77");

    /* Hessians: C^2 kernels only (the cubic B-spline, plain or interpolating). */
    EXPECT_ERROR(tsr_sampler_sample(cr, &o, p, &value, grad, hess, &inside), TSR_ERROR_INVALID_ARGUMENT, "Hessian");
    EXPECT_ERROR(tsr_sampler_sample(cr, &o, p, &value, grad, hess, &inside), TSR_ERROR_INVALID_ARGUMENT, "catmull-rom");
    EXPECT_ERROR(tsr_sampler_sample(keys, &o, p, &value, NULL, hess, NULL), TSR_ERROR_INVALID_ARGUMENT, "Hessian");
    /* ... and direct evaluation only. */
    bad = o;
    bad.evaluation = TSR_EVAL_LINEAR_FETCH;
    EXPECT_ERROR(tsr_sampler_sample(ib, &bad, p, &value, grad, hess, &inside), TSR_ERROR_INVALID_ARGUMENT, "Hessian");
    bad.evaluation = TSR_EVAL_TWO_FETCHES_PER_AXIS;
    EXPECT_ERROR(tsr_sampler_sample(bs, &bad, p, &value, grad, hess, &inside), TSR_ERROR_INVALID_ARGUMENT, "Hessian");
    EXPECT(value == -7.0f && same_bytes(grad, seven, sizeof grad) && same_bytes(hess, seven, sizeof hess) &&
           inside == 7);

    EXPECT_OK(tsr_sampler_sample(ib, &o, p, &value, grad, hess, &inside));
    EXPECT(inside == 1 && !same_bytes(hess, seven, sizeof hess));
    EXPECT_OK(tsr_sampler_sample(bs, NULL, p, &value, NULL, hess, NULL));
    {
        /* Linear fetches give the value and gradient (exactly, up to rounding). */
        float v1 = 0.0f, v2 = 0.0f, g1[3], g2[3];
        tsr_sampler_options lf = o;
        lf.evaluation = TSR_EVAL_LINEAR_FETCH;
        EXPECT_OK(tsr_sampler_sample(cr, &o, p, &v1, g1, NULL, NULL));
        EXPECT_OK(tsr_sampler_sample(cr, &lf, p, &v2, g2, NULL, NULL));
        EXPECT(fabsf(v1 - v2) <= 1e-5f && fabsf(g1[0] - g2[0]) <= 1e-4f && fabsf(g1[2] - g2[2]) <= 1e-4f);
    }
    {
        /* Outside: report gives NaN and inside = 0 (not an error); constant its value. */
        const double far[3] = {-5.0, 0.5, 0.5};
        tsr_sampler_options rep = o, con = o;
        float v = 0.0f, gr[3] = {0, 0, 0};
        uint8_t in = 9;
        rep.outside = TSR_OUTSIDE_REPORT;
        con.outside = TSR_OUTSIDE_CONSTANT;
        con.outside_value = -3.5f;
        EXPECT_OK(tsr_sampler_sample(ib, &rep, far, &v, gr, NULL, &in));
        EXPECT(isnan(v) && isnan(gr[0]) && in == 0);
        EXPECT_OK(tsr_sampler_sample(cr, &con, far, &v, gr, NULL, &in));
        EXPECT(v == -3.5f && gr[0] == 0.0f && in == 0);
    }
    tsr_sampler_free(cr);
    tsr_sampler_free(ib);
    tsr_sampler_free(bs);
    tsr_sampler_free(keys);
    tsr_grid_free(g);
}

enum { N = 32 };

static int batch_untouched(const float *values, const float *grads, const float *hess, const uint8_t *flags,
                           size_t n_outside)
{
    int i, ok = n_outside == 4242;
    for (i = 0; i < N; ++i) {
        ok = ok && values[i] == -9.0f && flags[i] == 9;
    }
    for (i = 0; i < 3 * N; ++i) {
        ok = ok && grads[i] == -9.0f;
    }
    for (i = 0; i < 6 * N; ++i) {
        ok = ok && hess[i] == -9.0f;
    }
    return ok;
}

static void batch(void)
{
    tsr_grid *g = make_grid(7, 6, 5);
    tsr_sampler *cr = NULL, *ib = NULL;
    tsr_kernel kib = preset(TSR_PRESET_INTERPOLATING_BSPLINE);
    tsr_sampler_options o = tsr_sampler_options_default(), bad;
    double pts[3 * N];
    float values[N], grads[3 * N], hess[6 * N];
    uint8_t flags[N];
    size_t n_outside = 4242;
    int i;

    printf("\n-- tsr_sampler_sample_batch\n");
    if (tsr_sampler_create(g, NULL, &cr) != TSR_OK || tsr_sampler_create(g, &kib, &ib) != TSR_OK) {
        report(0, __LINE__, "tsr_sampler_create", tsr_last_error_message());
        return;
    }
    for (i = 0; i < 3 * N; ++i) {
        pts[i] = 0.1 + 0.9 * (double)((i * 37) % 101) / 100.0;
        grads[i] = -9.0f;
    }
    for (i = 0; i < 6 * N; ++i) {
        hess[i] = -9.0f;
    }
    for (i = 0; i < N; ++i) {
        values[i] = -9.0f;
        flags[i] = 9;
    }
    pts[3 * 17 + 1] = NAN;
    EXPECT_ERROR(tsr_sampler_sample_batch(cr, &o, pts, N, values, grads, NULL, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "point 17");
    EXPECT_ERROR(tsr_sampler_sample_batch(ib, &o, pts, N, values, grads, hess, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "point 17");
    pts[3 * 17 + 1] = 0.5;
    pts[3 * 31 + 2] = -INFINITY;
    EXPECT_ERROR(tsr_sampler_sample_batch(cr, &o, pts, N, values, grads, NULL, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "point 31");
    pts[3 * 31 + 2] = 0.5;
    EXPECT_ERROR(tsr_sampler_sample_batch(NULL, &o, pts, N, values, grads, NULL, flags, &n_outside), TSR_ERROR_NULL_ARGUMENT, "`sampler`");
    EXPECT_ERROR(tsr_sampler_sample_batch(cr, &o, NULL, N, values, grads, NULL, flags, &n_outside), TSR_ERROR_NULL_ARGUMENT, "`points`");
    EXPECT_ERROR(tsr_sampler_sample_batch(cr, &o, pts, N, NULL, grads, NULL, flags, &n_outside), TSR_ERROR_NULL_ARGUMENT, "`values`");
    EXPECT_ERROR(tsr_sampler_sample_batch(cr, &o, pts, N, values, grads, hess, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "Hessian");
    bad = o;
    bad.evaluation = TSR_EVAL_LINEAR_FETCH;
    EXPECT_ERROR(tsr_sampler_sample_batch(ib, &bad, pts, N, values, grads, hess, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "Hessian");
    bad.evaluation = 5;
    EXPECT_ERROR(tsr_sampler_sample_batch(ib, &bad, pts, N, values, grads, NULL, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "evaluation 5");
    bad = o;
    bad.struct_size = 2;
    EXPECT_ERROR(tsr_sampler_sample_batch(ib, &bad, pts, N, values, grads, NULL, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    EXPECT_ERROR(tsr_sampler_sample_batch(cr, &o, pts, SIZE_MAX / 2, values, grads, NULL, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "overflow");
    {
        const double *misaligned = (const double *)(const void *)((const char *)pts + 4);
        EXPECT_ERROR(tsr_sampler_sample_batch(cr, &o, misaligned, N - 1, values, grads, NULL, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "align");
    }
    EXPECT(batch_untouched(values, grads, hess, flags, n_outside));

    /* n = 0 with NULL buffers is a valid empty batch. */
    EXPECT_OK(tsr_sampler_sample_batch(cr, NULL, NULL, 0, NULL, NULL, NULL, NULL, &n_outside));
    EXPECT(n_outside == 0);
    /* A valid batch equals single-point sampling bit for bit (value, gradient, Hessian). */
    EXPECT_OK(tsr_sampler_sample_batch(ib, &o, pts, N, values, grads, hess, flags, &n_outside));
    {
        int same = 1;
        for (i = 0; i < N; ++i) {
            float v = 0.0f, gr[3], h[6];
            uint8_t in = 0;
            same = same && tsr_sampler_sample(ib, &o, &pts[3 * i], &v, gr, h, &in) == TSR_OK &&
                   same_bytes(&v, &values[i], sizeof v) && same_bytes(gr, &grads[3 * i], sizeof gr) &&
                   same_bytes(h, &hess[6 * i], sizeof h) && in == flags[i];
        }
        EXPECT(same && n_outside == 0);
    }
    /* Report mode counts the points outside. */
    {
        tsr_sampler_options rep = o;
        rep.outside = TSR_OUTSIDE_REPORT;
        pts[0] = -1.0;
        pts[3 * 5 + 2] = 99.0;
        EXPECT_OK(tsr_sampler_sample_batch(cr, &rep, pts, N, values, NULL, NULL, flags, &n_outside));
        EXPECT(n_outside == 2 && flags[0] == 0 && flags[5] == 0 && flags[1] == 1 && isnan(values[0]) &&
               !isnan(values[1]));
    }
    tsr_sampler_free(cr);
    tsr_sampler_free(ib);
    tsr_grid_free(g);
}

static void coefficients_and_resample(void)
{
    tsr_grid *g = make_grid(6, 5, 4), *out = SENTINEL_GRID, *small = make_grid(6, 3, 4);
    tsr_kernel k = preset(TSR_PRESET_CATMULL_ROM), bad;
    tsr_sampler_options o = tsr_sampler_options_default(), rep = o;
    size_t dims[3] = {9, 7, 5};
    double origin[3] = {0.0, 0.0, 0.0}, spacing[3] = {0.3, 0.15, 0.7};

    printf("\n-- tsr_grid_bspline_coefficients / tsr_grid_resample\n");
    EXPECT_ERROR(tsr_grid_bspline_coefficients(NULL, &out), TSR_ERROR_NULL_ARGUMENT, "`grid`");
    EXPECT_ERROR(tsr_grid_bspline_coefficients(g, NULL), TSR_ERROR_NULL_ARGUMENT, "`out`");
    EXPECT(out == SENTINEL_GRID);
    {
        /* Any grid has coefficients (axes of 1 sample are left as they are). */
        tsr_grid *c = NULL, *thin = make_grid(2, 3, 1);
        size_t d[3] = {0, 0, 0};
        EXPECT_OK(tsr_grid_bspline_coefficients(g, &c));
        EXPECT(c != NULL && tsr_grid_dims(c, d) == TSR_OK && d[0] == 6 && d[1] == 5 && d[2] == 4);
        tsr_grid_free(c);
        c = NULL;
        EXPECT_OK(tsr_grid_bspline_coefficients(thin, &c));
        tsr_grid_free(c);
        tsr_grid_free(thin);
    }

    rep.outside = TSR_OUTSIDE_REPORT;
    EXPECT_ERROR(tsr_grid_resample(g, &k, dims, origin, spacing, &rep, &out), TSR_ERROR_INVALID_ARGUMENT, "outside");
    {
        size_t zero[3] = {9, 0, 5};
        EXPECT_ERROR(tsr_grid_resample(g, &k, zero, origin, spacing, &o, &out), TSR_ERROR_INVALID_ARGUMENT, "axis 1 is 0");
        zero[1] = 7;
        zero[2] = 0;
        EXPECT_ERROR(tsr_grid_resample(g, NULL, zero, origin, spacing, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "axis 2 is 0");
    }
    {
        double bad_spacing[3] = {0.3, 0.0, 0.7}, bad_origin[3] = {0.0, NAN, 0.0};
        size_t huge[3] = {SIZE_MAX / 2 + 1, 2, 2};
        EXPECT_ERROR(tsr_grid_resample(g, &k, dims, origin, bad_spacing, &o, &out), TSR_ERROR_INVALID_ARGUMENT, "spacing");
        bad_spacing[1] = -1.0;
        EXPECT_ERROR(tsr_grid_resample(g, &k, dims, origin, bad_spacing, &o, &out), TSR_ERROR_INVALID_ARGUMENT, "spacing");
        EXPECT_ERROR(tsr_grid_resample(g, &k, dims, bad_origin, spacing, &o, &out), TSR_ERROR_INVALID_ARGUMENT, "origin");
        EXPECT_ERROR(tsr_grid_resample(g, &k, huge, origin, spacing, &o, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");
    }
    {
        /* Progress: the last report is 1; a callback returning 0 cancels and
         * nothing is written. */
        int calls = 0;
        double last = -1.0;
        tsr_sampler_options p = o;
        tsr_grid *r = NULL;
        p.progress = keep_going;
        p.progress_user = &last;
        EXPECT_OK(tsr_grid_resample(g, &k, dims, origin, spacing, &p, &r));
        EXPECT(r != NULL && last == 1.0);
        tsr_grid_free(r);
        p.progress = cancel_at_third;
        p.progress_user = &calls;
        EXPECT_ERROR(tsr_grid_resample(g, &k, dims, origin, spacing, &p, &out), TSR_ERROR_CANCELLED, "cancelled");
        EXPECT(calls == 3 && out == SENTINEL_GRID);
        p.struct_size = 16; /* before the progress fields: no progress */
        EXPECT_OK(tsr_grid_resample(g, &k, dims, origin, spacing, &p, &r));
        EXPECT(calls == 3);
        tsr_grid_free(r);
    }
    EXPECT_ERROR(tsr_grid_resample(NULL, &k, dims, origin, spacing, &o, &out), TSR_ERROR_NULL_ARGUMENT, "`grid`");
    EXPECT_ERROR(tsr_grid_resample(g, &k, NULL, origin, spacing, &o, &out), TSR_ERROR_NULL_ARGUMENT, "`dims`");
    EXPECT_ERROR(tsr_grid_resample(g, &k, dims, NULL, spacing, &o, &out), TSR_ERROR_NULL_ARGUMENT, "`origin`");
    EXPECT_ERROR(tsr_grid_resample(g, &k, dims, origin, NULL, &o, &out), TSR_ERROR_NULL_ARGUMENT, "`spacing`");
    EXPECT_ERROR(tsr_grid_resample(g, &k, dims, origin, spacing, &o, NULL), TSR_ERROR_NULL_ARGUMENT, "`out`");
    bad = k;
    bad.type = 9;
    EXPECT_ERROR(tsr_grid_resample(g, &bad, dims, origin, spacing, &o, &out), TSR_ERROR_INVALID_ARGUMENT, "kernel type 9");
    bad = k;
    bad.v = NAN;
    EXPECT_ERROR(tsr_grid_resample(g, &bad, dims, origin, spacing, &o, &out), TSR_ERROR_INVALID_ARGUMENT, "finite");
    EXPECT_ERROR(tsr_grid_resample(small, &k, dims, origin, spacing, &o, &out), TSR_ERROR_INVALID_ARGUMENT, "axis 1 has 3 samples");
    {
        tsr_sampler_options badopt = o;
        badopt.evaluation = 12;
        EXPECT_ERROR(tsr_grid_resample(g, &k, dims, origin, spacing, &badopt, &out), TSR_ERROR_INVALID_ARGUMENT, "evaluation 12");
    }
    EXPECT(out == SENTINEL_GRID);
    {
        tsr_grid *r = NULL;
        size_t d[3] = {0, 0, 0};
        EXPECT_OK(tsr_grid_resample(g, NULL, dims, origin, spacing, NULL, &r));
        EXPECT(r != NULL && tsr_grid_dims(r, d) == TSR_OK && d[0] == 9 && d[1] == 7 && d[2] == 5);
        tsr_grid_free(r);
    }
    tsr_grid_free(small);
    tsr_grid_free(g);
}

struct shared_job {
    const tsr_sampler *sampler;
    const double *pts;
    size_t n;
    float *values;
    float *hess;
    tsr_status status;
};

static void *sample_job(void *arg)
{
    struct shared_job *j = arg;
    j->status = tsr_sampler_sample_batch(j->sampler, NULL, j->pts, j->n, j->values, NULL, j->hess, NULL, NULL);
    return NULL;
}

static void lifetime_and_threads(void)
{
    enum { P = 4096, T = 4 };
    tsr_grid *g = make_grid(12, 10, 9);
    tsr_sampler *cr = NULL, *ib = NULL;
    tsr_kernel kib = preset(TSR_PRESET_INTERPOLATING_BSPLINE);
    static double pts[3 * P];
    static float before_cr[P], before_ib[P], after_cr[P], after_ib[P], hess_before[6 * P];
    static float tv[T][P], th[T][6 * P];
    pthread_t threads[T];
    struct shared_job jobs[T];
    int i, ok = 1;

    printf("\n-- a sampler outlives its grid; one sampler, several threads\n");
    for (i = 0; i < 3 * P; ++i) {
        pts[i] = -0.5 + 7.0 * (double)((i * 7919) % 1000) / 1000.0;
    }
    EXPECT_OK(tsr_sampler_create(g, NULL, &cr));
    EXPECT_OK(tsr_sampler_create(g, &kib, &ib));
    EXPECT_OK(tsr_sampler_sample_batch(cr, NULL, pts, P, before_cr, NULL, NULL, NULL, NULL));
    EXPECT_OK(tsr_sampler_sample_batch(ib, NULL, pts, P, before_ib, NULL, hess_before, NULL, NULL));
    tsr_grid_free(g); /* the samplers share the samples */
    EXPECT_OK(tsr_sampler_sample_batch(cr, NULL, pts, P, after_cr, NULL, NULL, NULL, NULL));
    EXPECT_OK(tsr_sampler_sample_batch(ib, NULL, pts, P, after_ib, NULL, NULL, NULL, NULL));
    EXPECT(same_bytes(before_cr, after_cr, sizeof before_cr) && same_bytes(before_ib, after_ib, sizeof before_ib));

    for (i = 0; i < T; ++i) {
        jobs[i].sampler = ib;
        jobs[i].pts = pts;
        jobs[i].n = P;
        jobs[i].values = tv[i];
        jobs[i].hess = th[i];
        jobs[i].status = TSR_ERROR_INTERNAL;
        ok = ok && pthread_create(&threads[i], NULL, sample_job, &jobs[i]) == 0;
    }
    for (i = 0; i < T; ++i) {
        ok = ok && pthread_join(threads[i], NULL) == 0;
    }
    for (i = 0; i < T; ++i) {
        ok = ok && jobs[i].status == TSR_OK && same_bytes(tv[i], before_ib, sizeof before_ib) &&
             same_bytes(th[i], hess_before, sizeof hess_before);
    }
    EXPECT(ok);
    tsr_sampler_free(cr);
    tsr_sampler_free(ib);
}

int main(void)
{
    printf("recon_error_paths: Tessera %s\n", tsr_version_string());
    kernels();
    creation();
    single_point();
    batch();
    coefficients_and_resample();
    lifetime_and_threads();
    printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
