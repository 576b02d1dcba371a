/*
 * error_paths: every documented failure of the C ABI gives its exact status, a
 * fresh non-empty message from tsr_last_error_message() that names the thing
 * at fault, and leaves every out-argument untouched (each is pre-set to a
 * sentinel and compared afterwards). Plain C11.
 *
 *   error_paths <scratch directory>
 */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tessera.h>

#include "expect.h"

static char scratch[4096];

/* Writes `len` bytes to scratch/name and returns the path (static buffer per slot). */
static const char *write_file(int slot, const char *name, const void *bytes, size_t len)
{
    static char paths[16][4200];
    FILE *f;
    snprintf(paths[slot], sizeof paths[slot], "%s/%s", scratch, name);
    f = fopen(paths[slot], "wb");
    if (f == NULL || fwrite(bytes, 1, len, f) != len || fclose(f) != 0) {
        fprintf(stderr, "cannot write %s\n", paths[slot]);
        exit(2);
    }
    return paths[slot];
}

/* A NRRD header followed by `data_bytes` zero bytes of attached data. */
static const char *write_nrrd(int slot, const char *name, const char *header, size_t data_bytes)
{
    size_t hl = strlen(header);
    char *buf = calloc(1, hl + data_bytes + 1);
    const char *path;
    if (buf == NULL) {
        exit(2);
    }
    memcpy(buf, header, hl);
    path = write_file(slot, name, buf, hl + data_bytes);
    free(buf);
    return path;
}

static void *thread_message(void *arg)
{
    /* The message is thread-local: a new thread that has not failed sees "".
     * The pointer dies with the thread, so the text is copied here. */
    char *out = arg;
    snprintf(out, 512, "%s", tsr_last_error_message());
    return NULL;
}

#define SENTINEL_GRID ((tsr_grid *)&sentinel_storage)
static int sentinel_storage;

static void version_and_misc(void)
{
    const char *v = tsr_version_string();
    unsigned major = 0, minor = 0, patch = 0;
    tsr_sample_options o = tsr_sample_options_default();

    printf("\n-- version, ABI, status strings, free(NULL)\n");
    EXPECT(tsr_abi_version() == TSR_ABI_VERSION);
    EXPECT(v != NULL && sscanf(v, "%u.%u.%u", &major, &minor, &patch) == 3);
    EXPECT(strcmp(tsr_status_string(TSR_OK), "TSR_OK") == 0);
    EXPECT(strcmp(tsr_status_string(TSR_ERROR_PARSE), "TSR_ERROR_PARSE") == 0);
    EXPECT(strcmp(tsr_status_string(TSR_ERROR_INTERNAL), "TSR_ERROR_INTERNAL") == 0);
    EXPECT(strcmp(tsr_status_string(123456u), "unknown status") == 0);
    EXPECT(tsr_last_error_message() != NULL);
    tsr_grid_free(NULL); /* must be harmless */
    EXPECT(o.struct_size == sizeof(tsr_sample_options));
    EXPECT(o.reconstruction == TSR_RECON_LINEAR && o.outside == TSR_OUTSIDE_CLAMP && o.outside_value == 0.0f);
    {
        tsr_nrrd_write_options n = tsr_nrrd_write_options_default();
        tsr_raw_layout r = tsr_raw_layout_default();
        EXPECT(n.struct_size == sizeof(tsr_nrrd_write_options) && n.encoding == TSR_NRRD_RAW && n.detached == 0);
        EXPECT(r.struct_size == sizeof(tsr_raw_layout) && r.scalar_type == TSR_SCALAR_F32 &&
               r.endian == TSR_ENDIAN_LITTLE && r.dims[0] == 0 && r.spacing[2] == 1.0);
    }
    {
        uint32_t before = tsr_get_num_threads();
        EXPECT_ERROR(tsr_set_num_threads(5000), TSR_ERROR_INVALID_ARGUMENT, "5000");
        EXPECT(tsr_get_num_threads() == before);
    }
    {
        /* Successful calls leave the message unchanged; it is per thread. */
        pthread_t th;
        char other[512] = "not written";
        char before[512];
        tsr_grid *g = NULL;
        prime();
        snprintf(before, sizeof before, "%s", tsr_last_error_message());
        EXPECT_OK(tsr_grid_create_marschner_lobb(3, &g));
        EXPECT(strcmp(tsr_last_error_message(), before) == 0);
        tsr_grid_free(g);
        EXPECT(pthread_create(&th, NULL, thread_message, (void *)other) == 0 && pthread_join(th, NULL) == 0);
        EXPECT(other[0] == '\0');
    }
}

static void creation(void)
{
    size_t dims[3] = {4, 3, 2};
    double origin[3] = {0.0, -1.0, 2.0};
    double spacing[3] = {0.5, 1.0, 2.0};
    float data[24];
    uint8_t d8[24];
    uint16_t d16[24];
    int16_t di16[24];
    tsr_grid *out = SENTINEL_GRID;
    int i;
    for (i = 0; i < 24; ++i) {
        data[i] = (float)i;
        d8[i] = (uint8_t)i;
        d16[i] = (uint16_t)(1000 * i);
        di16[i] = (int16_t)(i - 12);
    }

    printf("\n-- tsr_grid_create / tsr_grid_create_marschner_lobb\n");
    EXPECT_ERROR(tsr_grid_create(NULL, origin, spacing, TSR_SCALAR_F32, data, 24, &out), TSR_ERROR_NULL_ARGUMENT, "dims");
    EXPECT_ERROR(tsr_grid_create(dims, NULL, spacing, TSR_SCALAR_F32, data, 24, &out), TSR_ERROR_NULL_ARGUMENT, "origin");
    EXPECT_ERROR(tsr_grid_create(dims, origin, NULL, TSR_SCALAR_F32, data, 24, &out), TSR_ERROR_NULL_ARGUMENT, "spacing");
    EXPECT_ERROR(tsr_grid_create(dims, origin, spacing, TSR_SCALAR_F32, NULL, 24, &out), TSR_ERROR_NULL_ARGUMENT, "data");
    EXPECT_ERROR(tsr_grid_create(dims, origin, spacing, TSR_SCALAR_F32, data, 24, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    {
        size_t zero[3] = {4, 0, 2};
        EXPECT_ERROR(tsr_grid_create(zero, origin, spacing, TSR_SCALAR_F32, data, 0, &out), TSR_ERROR_INVALID_ARGUMENT, "axis 1");
    }
    {
        size_t huge[3] = {SIZE_MAX / 2 + 1, 2, 2};                      /* product overflows size_t */
        size_t bytes[3] = {(size_t)1 << 31, (size_t)1 << 31, 1};         /* 2^62 floats overflow bytes */
        EXPECT_ERROR(tsr_grid_create(huge, origin, spacing, TSR_SCALAR_F32, data, 24, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");
        EXPECT_ERROR(tsr_grid_create(bytes, origin, spacing, TSR_SCALAR_F32, data, 24, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");
    }
    EXPECT_ERROR(tsr_grid_create(dims, origin, spacing, TSR_SCALAR_F32, data, 23, &out), TSR_ERROR_INVALID_ARGUMENT, "got 23");
    EXPECT_ERROR(tsr_grid_create(dims, origin, spacing, TSR_SCALAR_F32, data, 25, &out), TSR_ERROR_INVALID_ARGUMENT, "got 25");
    {
        double bad[3] = {0.5, NAN, 2.0};
        EXPECT_ERROR(tsr_grid_create(dims, origin, bad, TSR_SCALAR_F32, data, 24, &out), TSR_ERROR_INVALID_ARGUMENT, "spacing");
        bad[1] = 0.0;
        EXPECT_ERROR(tsr_grid_create(dims, origin, bad, TSR_SCALAR_F32, data, 24, &out), TSR_ERROR_INVALID_ARGUMENT, "spacing");
        bad[1] = -1.0;
        EXPECT_ERROR(tsr_grid_create(dims, origin, bad, TSR_SCALAR_F32, data, 24, &out), TSR_ERROR_INVALID_ARGUMENT, "spacing");
        bad[1] = INFINITY;
        EXPECT_ERROR(tsr_grid_create(dims, origin, bad, TSR_SCALAR_F32, data, 24, &out), TSR_ERROR_INVALID_ARGUMENT, "spacing");
    }
    {
        double bad[3] = {0.0, INFINITY, 0.0};
        EXPECT_ERROR(tsr_grid_create(dims, bad, spacing, TSR_SCALAR_F32, data, 24, &out), TSR_ERROR_INVALID_ARGUMENT, "origin");
    }
    EXPECT_ERROR(tsr_grid_create(dims, origin, spacing, 99, data, 24, &out), TSR_ERROR_INVALID_ARGUMENT, "scalar type 99");
    EXPECT_ERROR(tsr_grid_create(dims, origin, spacing, 0, data, 24, &out), TSR_ERROR_INVALID_ARGUMENT, "scalar type 0");
    {
        float nan_data[24];
        memcpy(nan_data, data, sizeof data);
        nan_data[5] = NAN;
        EXPECT_ERROR(tsr_grid_create(dims, origin, spacing, TSR_SCALAR_F32, nan_data, 24, &out), TSR_ERROR_INVALID_ARGUMENT, "sample 5");
    }
    {
        /* A misaligned float pointer is rejected, not dereferenced. */
        static float storage[26];
        const void *misaligned = (const void *)((const char *)storage + 1);
        EXPECT_ERROR(tsr_grid_create(dims, origin, spacing, TSR_SCALAR_F32, misaligned, 24, &out), TSR_ERROR_INVALID_ARGUMENT, "align");
    }
    EXPECT_ERROR(tsr_grid_create_marschner_lobb(1, &out), TSR_ERROR_INVALID_ARGUMENT, "got 1");
    EXPECT_ERROR(tsr_grid_create_marschner_lobb(0, &out), TSR_ERROR_INVALID_ARGUMENT, "got 0");
    EXPECT_ERROR(tsr_grid_create_marschner_lobb(SIZE_MAX / 4, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");
    EXPECT_ERROR(tsr_grid_create_marschner_lobb(8, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT(out == SENTINEL_GRID);

    /* The four scalar types are accepted and remembered. */
    {
        const void *buffers[4] = {d8, d16, di16, data};
        const tsr_scalar_type types[4] = {TSR_SCALAR_U8, TSR_SCALAR_U16, TSR_SCALAR_I16, TSR_SCALAR_F32};
        const float expect_last[4] = {23.0f, 23000.0f, 11.0f, 23.0f};
        int t;
        for (t = 0; t < 4; ++t) {
            tsr_grid *g = NULL;
            tsr_scalar_type ty = 0;
            const float *vals = NULL;
            size_t count = 0;
            EXPECT_OK(tsr_grid_create(dims, origin, spacing, types[t], buffers[t], 24, &g));
            EXPECT_OK(tsr_grid_scalar_type(g, &ty));
            EXPECT_OK(tsr_grid_values(g, &vals, &count));
            EXPECT(ty == types[t] && count == 24 && vals != NULL && vals[23] == expect_last[t]);
            tsr_grid_free(g);
        }
    }
}

static void getters_and_sampling(void)
{
    tsr_grid *g = NULL;
    size_t dims[3] = {777, 777, 777};
    double vec[3] = {7.0, 7.0, 7.0};
    tsr_scalar_type ty = 777;
    const float *vals = (const float *)&sentinel_storage;
    size_t count = 777;
    float value = -7.0f, grad[3] = {-7.0f, -7.0f, -7.0f};
    uint8_t inside = 7;
    const double p[3] = {0.1, 0.2, 0.3};
    tsr_sample_options opts = tsr_sample_options_default();

    printf("\n-- getters, locate, sample\n");
    if (tsr_grid_create_marschner_lobb(9, &g) != TSR_OK) {
        report(0, __LINE__, "tsr_grid_create_marschner_lobb(9)", tsr_last_error_message());
        return;
    }
    EXPECT_ERROR(tsr_grid_dims(NULL, dims), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_ERROR(tsr_grid_origin(NULL, vec), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_ERROR(tsr_grid_spacing(NULL, vec), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_ERROR(tsr_grid_scalar_type(NULL, &ty), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_ERROR(tsr_grid_values(NULL, &vals, &count), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_ERROR(tsr_grid_dims(g, NULL), TSR_ERROR_NULL_ARGUMENT, "dims");
    EXPECT_ERROR(tsr_grid_origin(g, NULL), TSR_ERROR_NULL_ARGUMENT, "origin");
    EXPECT_ERROR(tsr_grid_spacing(g, NULL), TSR_ERROR_NULL_ARGUMENT, "spacing");
    EXPECT_ERROR(tsr_grid_scalar_type(g, NULL), TSR_ERROR_NULL_ARGUMENT, "type");
    EXPECT_ERROR(tsr_grid_values(g, NULL, &count), TSR_ERROR_NULL_ARGUMENT, "values");
    EXPECT_ERROR(tsr_grid_values(g, &vals, NULL), TSR_ERROR_NULL_ARGUMENT, "count");
    EXPECT(dims[0] == 777 && dims[1] == 777 && dims[2] == 777 && vec[0] == 7.0 && vec[2] == 7.0 &&
           ty == 777 && vals == (const float *)&sentinel_storage && count == 777);

    /* Locate. */
    {
        size_t cell[3] = {55, 55, 55};
        double alpha[3] = {5.0, 5.0, 5.0};
        const double nanp[3] = {0.0, NAN, 0.0};
        const double far[3] = {0.0, 5.0, 0.0};
        EXPECT_ERROR(tsr_grid_locate(NULL, p, cell, alpha, &inside), TSR_ERROR_NULL_ARGUMENT, "grid");
        EXPECT_ERROR(tsr_grid_locate(g, NULL, cell, alpha, &inside), TSR_ERROR_NULL_ARGUMENT, "point");
        EXPECT_ERROR(tsr_grid_locate(g, p, NULL, alpha, &inside), TSR_ERROR_NULL_ARGUMENT, "cell");
        EXPECT_ERROR(tsr_grid_locate(g, p, cell, NULL, &inside), TSR_ERROR_NULL_ARGUMENT, "alpha");
        EXPECT_ERROR(tsr_grid_locate(g, p, cell, alpha, NULL), TSR_ERROR_NULL_ARGUMENT, "inside");
        EXPECT_ERROR(tsr_grid_locate(g, nanp, cell, alpha, &inside), TSR_ERROR_INVALID_ARGUMENT, "finite");
        EXPECT(cell[0] == 55 && cell[2] == 55 && alpha[0] == 5.0 && alpha[2] == 5.0 && inside == 7);
        /* Outside is not an error: inside = 0 and cell/alpha untouched. */
        EXPECT_OK(tsr_grid_locate(g, far, cell, alpha, &inside));
        EXPECT(inside == 0 && cell[0] == 55 && cell[1] == 55 && alpha[1] == 5.0);
        inside = 7;
    }

    /* Single-point sampling. */
    {
        const double nanp[3] = {NAN, 0.0, 0.0};
        const double infp[3] = {0.0, 0.0, -INFINITY};
        tsr_sample_options bad = opts;
        EXPECT_ERROR(tsr_grid_sample(NULL, &opts, p, &value, grad, &inside), TSR_ERROR_NULL_ARGUMENT, "grid");
        EXPECT_ERROR(tsr_grid_sample(g, &opts, NULL, &value, grad, &inside), TSR_ERROR_NULL_ARGUMENT, "point");
        EXPECT_ERROR(tsr_grid_sample(g, &opts, p, NULL, grad, &inside), TSR_ERROR_NULL_ARGUMENT, "value");
        EXPECT_ERROR(tsr_grid_sample(g, &opts, nanp, &value, grad, &inside), TSR_ERROR_INVALID_ARGUMENT, "non-finite");
        EXPECT_ERROR(tsr_grid_sample(g, &opts, infp, &value, grad, &inside), TSR_ERROR_INVALID_ARGUMENT, "-inf");
        bad.struct_size = 0;
        EXPECT_ERROR(tsr_grid_sample(g, &bad, p, &value, grad, &inside), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
        bad.struct_size = 4;
        EXPECT_ERROR(tsr_grid_sample(g, &bad, p, &value, grad, &inside), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
        bad.struct_size = (uint32_t)sizeof(tsr_sample_options) + 8;
        EXPECT_ERROR(tsr_grid_sample(g, &bad, p, &value, grad, &inside), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
        bad = opts;
        bad.reconstruction = 99;
        EXPECT_ERROR(tsr_grid_sample(g, &bad, p, &value, grad, &inside), TSR_ERROR_INVALID_ARGUMENT, "reconstruction");
        bad = opts;
        bad.outside = 77;
        EXPECT_ERROR(tsr_grid_sample(g, &bad, p, &value, grad, &inside), TSR_ERROR_INVALID_ARGUMENT, "outside");
        EXPECT(value == -7.0f && grad[0] == -7.0f && grad[1] == -7.0f && grad[2] == -7.0f && inside == 7);
        /* NULL options mean the defaults; NULL gradient/inside are optional. */
        {
            float v1 = 0.0f, v2 = 1.0f;
            EXPECT_OK(tsr_grid_sample(g, NULL, p, &v1, NULL, NULL));
            EXPECT_OK(tsr_grid_sample(g, &opts, p, &v2, grad, &inside));
            EXPECT(v1 == v2 && inside == 1);
        }
    }

    /* Batch sampling: a NaN or Inf point fails the whole call and writes nothing. */
    {
        enum { N = 32 };
        double pts[3 * N];
        float values[N], grads[3 * N];
        uint8_t flags[N];
        size_t n_outside = 4242;
        int i, untouched = 1;
        for (i = 0; i < 3 * N; ++i) {
            pts[i] = -0.9 + 1.8 * (double)((i * 37) % 101) / 100.0;
            grads[i] = -9.0f;
        }
        for (i = 0; i < N; ++i) {
            values[i] = -9.0f;
            flags[i] = 9;
        }
        pts[3 * 17 + 1] = NAN;
        EXPECT_ERROR(tsr_grid_sample_batch(g, &opts, pts, N, values, grads, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "point 17");
        pts[3 * 17 + 1] = 0.0;
        pts[3 * 31 + 2] = INFINITY;
        EXPECT_ERROR(tsr_grid_sample_batch(g, &opts, pts, N, values, grads, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "point 31");
        pts[3 * 31 + 2] = 0.0;
        EXPECT_ERROR(tsr_grid_sample_batch(NULL, &opts, pts, N, values, grads, flags, &n_outside), TSR_ERROR_NULL_ARGUMENT, "grid");
        EXPECT_ERROR(tsr_grid_sample_batch(g, &opts, NULL, N, values, grads, flags, &n_outside), TSR_ERROR_NULL_ARGUMENT, "points");
        EXPECT_ERROR(tsr_grid_sample_batch(g, &opts, pts, N, NULL, grads, flags, &n_outside), TSR_ERROR_NULL_ARGUMENT, "values");
        {
            tsr_sample_options bad = opts;
            bad.struct_size = 3;
            EXPECT_ERROR(tsr_grid_sample_batch(g, &bad, pts, N, values, grads, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
        }
        EXPECT_ERROR(tsr_grid_sample_batch(g, &opts, pts, SIZE_MAX / 2, values, grads, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "overflow");
        {
            const double *misaligned = (const double *)(const void *)((const char *)pts + 4);
            EXPECT_ERROR(tsr_grid_sample_batch(g, &opts, misaligned, N - 1, values, grads, flags, &n_outside), TSR_ERROR_INVALID_ARGUMENT, "align");
        }
        for (i = 0; i < N; ++i) {
            untouched = untouched && values[i] == -9.0f && flags[i] == 9 && grads[3 * i] == -9.0f &&
                        grads[3 * i + 1] == -9.0f && grads[3 * i + 2] == -9.0f;
        }
        EXPECT(untouched && n_outside == 4242);
        /* n = 0 with NULL buffers is a valid empty batch. */
        EXPECT_OK(tsr_grid_sample_batch(g, NULL, NULL, 0, NULL, NULL, NULL, &n_outside));
        EXPECT(n_outside == 0);
        /* And the valid batch equals single-point sampling bit for bit. */
        EXPECT_OK(tsr_grid_sample_batch(g, &opts, pts, N, values, grads, flags, &n_outside));
        {
            int same = 1;
            for (i = 0; i < N; ++i) {
                float v = 0.0f, gr[3];
                uint8_t in = 0;
                same = same && tsr_grid_sample(g, &opts, &pts[3 * i], &v, gr, &in) == TSR_OK &&
                       memcmp(&v, &values[i], sizeof v) == 0 && memcmp(gr, &grads[3 * i], sizeof gr) == 0 &&
                       in == flags[i];
            }
            EXPECT(same && n_outside == 0);
        }
    }

    /* The analytic signal. */
    {
        double v = -5.0, gr[3] = {-5.0, -5.0, -5.0};
        const double nanp[3] = {0.0, 0.0, NAN};
        EXPECT_ERROR(tsr_marschner_lobb_eval(nanp, &v, gr), TSR_ERROR_INVALID_ARGUMENT, "finite");
        EXPECT_ERROR(tsr_marschner_lobb_eval(NULL, &v, gr), TSR_ERROR_NULL_ARGUMENT, "point");
        EXPECT_ERROR(tsr_marschner_lobb_eval(p, NULL, gr), TSR_ERROR_NULL_ARGUMENT, "value");
        EXPECT(v == -5.0 && gr[0] == -5.0 && gr[1] == -5.0 && gr[2] == -5.0);
        EXPECT_OK(tsr_marschner_lobb_eval(p, &v, NULL));
        EXPECT(v >= 0.0 && v <= 1.0);
    }
    tsr_grid_free(g);
}

static void files(void)
{
    tsr_grid *out = SENTINEL_GRID;
    tsr_grid *g = NULL;
    char missing[4200];
    char missing_dir[4200];
    const char *path;

    printf("\n-- loading and saving files\n");
    snprintf(missing, sizeof missing, "%s/no-such-file.nrrd", scratch);
    snprintf(missing_dir, sizeof missing_dir, "%s/no-such-dir/out.nrrd", scratch);
    remove(missing);

    EXPECT_ERROR(tsr_grid_load(missing, &out), TSR_ERROR_IO, "no-such-file.nrrd");
    EXPECT_ERROR(tsr_grid_load(NULL, &out), TSR_ERROR_NULL_ARGUMENT, "path");
    EXPECT_ERROR(tsr_grid_load("", &out), TSR_ERROR_INVALID_ARGUMENT, "empty");
    EXPECT_ERROR(tsr_grid_load(missing, NULL), TSR_ERROR_NULL_ARGUMENT, "out");

    /* A valid header over too few bytes: 4*3*2 floats need 96 bytes, 50 given. */
    path = write_nrrd(0, "truncated.nrrd",
                      "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nencoding: raw\nendian: little\n\n", 50);
    EXPECT_ERROR(tsr_grid_load(path, &out), TSR_ERROR_PARSE, "truncated");
    EXPECT_ERROR(tsr_grid_load(path, &out), TSR_ERROR_PARSE, "truncated.nrrd");
    /* Malformed or missing header fields. */
    path = write_nrrd(1, "bad_sizes.nrrd",
                      "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 three 2\nencoding: raw\nendian: little\n\n", 96);
    EXPECT_ERROR(tsr_grid_load(path, &out), TSR_ERROR_PARSE, "sizes");
    path = write_nrrd(2, "bad_type.nrrd",
                      "NRRD0004\ntype: quaternion\ndimension: 3\nsizes: 4 3 2\nencoding: raw\nendian: little\n\n", 96);
    EXPECT_ERROR(tsr_grid_load(path, &out), TSR_ERROR_PARSE, "type");
    path = write_nrrd(3, "no_sizes.nrrd",
                      "NRRD0004\ntype: float\ndimension: 3\nencoding: raw\nendian: little\n\n", 96);
    EXPECT_ERROR(tsr_grid_load(path, &out), TSR_ERROR_PARSE, "sizes");
    path = write_nrrd(4, "bad_encoding.nrrd",
                      "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nencoding: lzma\nendian: little\n\n", 96);
    EXPECT_ERROR(tsr_grid_load(path, &out), TSR_ERROR_PARSE, "encoding");
    path = write_nrrd(5, "bad_gzip.nrrd",
                      "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nencoding: gzip\nendian: little\n\n", 40);
    EXPECT_ERROR(tsr_grid_load(path, &out), TSR_ERROR_PARSE, "gzip");
    path = write_file(6, "not_nrrd.nrrd", "hello, world\n", 13);
    EXPECT_ERROR(tsr_grid_load(path, &out), TSR_ERROR_PARSE, "not_nrrd.nrrd");
    /* A detached header whose data file does not exist is an I/O error. */
    path = write_nrrd(7, "detached.nhdr",
                      "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nencoding: raw\nendian: little\n"
                      "data file: missing-data.raw\n", 0);
    EXPECT_ERROR(tsr_grid_load(path, &out), TSR_ERROR_IO, "missing-data.raw");
    /* A malformed VTK legacy file. */
    {
        const char vtk[] = "# vtk DataFile Version 3.0\ntest\nASCII\nDATASET STRUCTURED_POINTS\n"
                           "DIMENSIONS 2 two 2\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\n";
        path = write_file(8, "bad.vtk", vtk, sizeof vtk - 1);
        EXPECT_ERROR(tsr_grid_load(path, &out), TSR_ERROR_PARSE, "line 5");
    }
    EXPECT(out == SENTINEL_GRID);

    /* Raw volumes. */
    {
        tsr_raw_layout layout = tsr_raw_layout_default();
        float samples[24] = {0};
        layout.dims[0] = 4;
        layout.dims[1] = 3;
        layout.dims[2] = 2;
        path = write_file(9, "short.raw", samples, 95);
        EXPECT_ERROR(tsr_grid_load_raw(path, &layout, &out), TSR_ERROR_PARSE, "truncated");
        path = write_file(10, "long.raw", samples, 96);
        layout.dims[2] = 1;
        EXPECT_ERROR(tsr_grid_load_raw(path, &layout, &out), TSR_ERROR_PARSE, "larger");
        layout.dims[2] = 2;
        EXPECT_ERROR(tsr_grid_load_raw(missing, &layout, &out), TSR_ERROR_IO, "no-such-file.nrrd");
        EXPECT_ERROR(tsr_grid_load_raw(path, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "layout");
        EXPECT_ERROR(tsr_grid_load_raw(NULL, &layout, &out), TSR_ERROR_NULL_ARGUMENT, "path");
        {
            tsr_raw_layout bad = layout;
            bad.struct_size = 8;
            EXPECT_ERROR(tsr_grid_load_raw(path, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
            bad = layout;
            bad.endian = 3;
            EXPECT_ERROR(tsr_grid_load_raw(path, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "endian");
            bad = layout;
            bad.scalar_type = 42;
            EXPECT_ERROR(tsr_grid_load_raw(path, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "scalar type 42");
            bad = layout;
            bad.dims[1] = 0;
            EXPECT_ERROR(tsr_grid_load_raw(path, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "dims");
            bad = layout;
            bad.spacing[0] = NAN;
            EXPECT_ERROR(tsr_grid_load_raw(path, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "spacing");
        }
        EXPECT(out == SENTINEL_GRID);
        EXPECT_OK(tsr_grid_load_raw(path, &layout, &g));
        tsr_grid_free(g);
        g = NULL;
    }

    /* Saving. */
    if (tsr_grid_create_marschner_lobb(5, &g) != TSR_OK) {
        report(0, __LINE__, "tsr_grid_create_marschner_lobb(5)", tsr_last_error_message());
        return;
    }
    {
        tsr_nrrd_write_options o = tsr_nrrd_write_options_default();
        char ok_path[4200];
        snprintf(ok_path, sizeof ok_path, "%s/saved.nrrd", scratch);
        EXPECT_ERROR(tsr_grid_save_nrrd(NULL, ok_path, &o), TSR_ERROR_NULL_ARGUMENT, "grid");
        EXPECT_ERROR(tsr_grid_save_nrrd(g, NULL, &o), TSR_ERROR_NULL_ARGUMENT, "path");
        EXPECT_ERROR(tsr_grid_save_nrrd(g, missing_dir, &o), TSR_ERROR_IO, "no-such-dir");
        o.encoding = 9;
        EXPECT_ERROR(tsr_grid_save_nrrd(g, ok_path, &o), TSR_ERROR_INVALID_ARGUMENT, "encoding");
        o = tsr_nrrd_write_options_default();
        o.struct_size = 2;
        EXPECT_ERROR(tsr_grid_save_nrrd(g, ok_path, &o), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
        EXPECT_OK(tsr_grid_save_nrrd(g, ok_path, NULL));
        EXPECT_ERROR(tsr_grid_save_vtk(g, missing_dir, 1), TSR_ERROR_IO, "no-such-dir");
        EXPECT_ERROR(tsr_grid_save_vtk(NULL, ok_path, 1), TSR_ERROR_NULL_ARGUMENT, "grid");
        EXPECT_ERROR(tsr_grid_save_raw(g, ok_path, 0), TSR_ERROR_INVALID_ARGUMENT, "endian");
        EXPECT_ERROR(tsr_grid_save_raw(g, missing_dir, TSR_ENDIAN_BIG), TSR_ERROR_IO, "no-such-dir");
    }
    {
        float px[6] = {0, 1, 2, 3, 4, 5};
        char png[4200];
        snprintf(png, sizeof png, "%s/image.png", scratch);
        EXPECT_ERROR(tsr_image_write_png_gray(png, 3, 2, px, 1.0f, 1.0f), TSR_ERROR_INVALID_ARGUMENT, "lo");
        EXPECT_ERROR(tsr_image_write_png_gray(png, 3, 2, px, NAN, 1.0f), TSR_ERROR_INVALID_ARGUMENT, "finite");
        EXPECT_ERROR(tsr_image_write_png_gray(png, 3, 2, NULL, 0.0f, 1.0f), TSR_ERROR_NULL_ARGUMENT, "pixels");
        EXPECT_ERROR(tsr_image_write_png_gray(png, SIZE_MAX, 2, px, 0.0f, 1.0f), TSR_ERROR_INVALID_ARGUMENT, "overflow");
        EXPECT_ERROR(tsr_image_write_png_gray(png, 0, 2, px, 0.0f, 1.0f), TSR_ERROR_INVALID_ARGUMENT, "0x2");
        EXPECT_ERROR(tsr_image_write_png_gray(missing_dir, 3, 2, px, 0.0f, 5.0f), TSR_ERROR_IO, "no-such-dir");
        EXPECT_OK(tsr_image_write_png_gray(png, 3, 2, px, 0.0f, 5.0f));
    }
    tsr_grid_free(g);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: error_paths <scratch directory>\n");
        return 2;
    }
    snprintf(scratch, sizeof scratch, "%s", argv[1]);
    printf("error_paths: Tessera %s, scratch %s\n", tsr_version_string(), scratch);
    version_and_misc();
    creation();
    getters_and_sampling();
    files();
    printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
