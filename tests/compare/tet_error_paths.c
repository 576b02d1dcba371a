/*
 * tet_error_paths: every documented failure of the tetrahedral-mesh C ABI
 * (tsr_tetmesh_*) gives its exact status, a fresh non-empty message from
 * tsr_last_error_message() that names the fault (a key word is checked), and
 * leaves every out-argument untouched (each is pre-set to a sentinel and
 * compared afterwards). Plain C11.
 *
 * The valid mesh: tets A = (0,1,2,3), the unit corner tet, and B = (1,2,3,4)
 * with 4 = (1,1,1) across A's face (1,2,3); both positively oriented
 * (det[x1-x0, x2-x0, x3-x0] = 1 and 2), 6 boundary faces.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tessera.h>

#include "expect.h"
#include "progress_callbacks.h"

#define SENTINEL_MESH ((tsr_tetmesh *)(uintptr_t)0x5e47)
#define SENTINEL_U32 0xA5A5A5A5u
#define SENTINEL_SIZE ((size_t)123456789)
#define SENTINEL_F64 (-777.25)

static const double pts[7 * 3] = {
    0, 0, 0,  1, 0, 0,  0, 1, 0,  0, 0, 1, /* 0..3: unit corner tet */
    1, 1, 1,                               /* 4: apex of B */
    0.2, 0.2, -1,                          /* 5: below face (0,1,2) */
    0.2, 0.2, 2,                           /* 6: above face (0,1,2) */
};
static const uint32_t two[8] = {0, 1, 2, 3, 1, 2, 3, 4};

static int all_u32(const uint32_t *a, size_t n, uint32_t v)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (a[i] != v) {
            return 0;
        }
    }
    return 1;
}

static int all_f64(const double *a, size_t n, double v)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (a[i] != v) {
            return 0;
        }
    }
    return 1;
}

/* tsr_tetmesh_create: NULLs, sizes, coordinates, indices, degenerate,
 * inverted and non-manifold tets, options. *out must stay the sentinel. */
static void creation(void)
{
    tsr_tetmesh *out = SENTINEL_MESH;
    tsr_tetmesh_options o = tsr_tetmesh_options_default();
    double p[7 * 3];

    printf("\n-- tsr_tetmesh_create\n");
    EXPECT(o.struct_size == sizeof(tsr_tetmesh_options) && o.fix_orientation == 0);
    EXPECT_ERROR(tsr_tetmesh_create(NULL, 5, two, 2, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "points");
    EXPECT_ERROR(tsr_tetmesh_create(pts, 5, NULL, 2, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "tets");
    EXPECT_ERROR(tsr_tetmesh_create(pts, 5, two, 2, NULL, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_tetmesh_create(pts, SIZE_MAX / 2, two, 2, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");
    EXPECT_ERROR(tsr_tetmesh_create(pts, 5, two, SIZE_MAX / 2, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");

    /* Empty mesh, with and without a tets pointer. */
    EXPECT_ERROR(tsr_tetmesh_create(pts, 5, NULL, 0, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "no tets");
    EXPECT_ERROR(tsr_tetmesh_create(pts, 5, two, 0, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "no tets");

    /* Index out of range: vertex 5 of a 5-vertex mesh, in tet 1. */
    {
        const uint32_t t[8] = {0, 1, 2, 3, 1, 2, 3, 5};
        EXPECT_ERROR(tsr_tetmesh_create(pts, 5, t, 2, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "out of range");
        EXPECT_ERROR(tsr_tetmesh_create(pts, 5, t, 2, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "tet 1");
    }

    /* Non-finite coordinates name the vertex. */
    memcpy(p, pts, sizeof p);
    p[3 * 2 + 1] = NAN;
    EXPECT_ERROR(tsr_tetmesh_create(p, 5, two, 2, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "vertex 2");
    memcpy(p, pts, sizeof p);
    p[3 * 4 + 2] = -INFINITY;
    EXPECT_ERROR(tsr_tetmesh_create(p, 5, two, 2, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "non-finite");

    /* Zero volume: coplanar vertices, and a repeated vertex. */
    {
        const uint32_t flat[4] = {0, 1, 2, 4}; /* with 4 moved to (1,1,0), in the plane z = 0 */
        memcpy(p, pts, sizeof p);
        p[3 * 4 + 2] = 0.0;
        EXPECT_ERROR(tsr_tetmesh_create(p, 5, flat, 1, NULL, &out), TSR_ERROR_DEGENERATE, "zero volume");
    }
    {
        const uint32_t rep[4] = {0, 1, 1, 3};
        EXPECT_ERROR(tsr_tetmesh_create(pts, 5, rep, 1, NULL, &out), TSR_ERROR_DEGENERATE, "zero volume");
    }

    /* Negative orientation without fix_orientation; fixed with it (also zero
     * volume is still rejected with it). */
    {
        const uint32_t neg[8] = {0, 1, 2, 3, 1, 3, 2, 4}; /* tet 1 inverted */
        const uint32_t rep[4] = {0, 1, 1, 3};
        tsr_tetmesh *m = NULL;
        size_t np = 0, nt = 0, nf = 0;
        const uint32_t *st = NULL;
        EXPECT_ERROR(tsr_tetmesh_create(pts, 5, neg, 2, NULL, &out), TSR_ERROR_DEGENERATE, "negatively oriented");
        EXPECT_ERROR(tsr_tetmesh_create(pts, 5, neg, 2, &o, &out), TSR_ERROR_DEGENERATE, "tet 1");
        o.fix_orientation = 1;
        EXPECT_ERROR(tsr_tetmesh_create(pts, 5, rep, 1, &o, &out), TSR_ERROR_DEGENERATE, "zero volume");
        EXPECT_OK(tsr_tetmesh_create(pts, 5, neg, 2, &o, &m));
        EXPECT_OK(tsr_tetmesh_counts(m, &np, &nt, &nf));
        EXPECT_OK(tsr_tetmesh_arrays(m, NULL, &st, NULL));
        EXPECT(np == 5 && nt == 2 && nf == 1);
        EXPECT(st != NULL && st[4] == 1 && st[5] == 3 && st[6] == 4 && st[7] == 2); /* 2 and 3 swapped */
        tsr_tetmesh_free(m);
        o.fix_orientation = 0;
    }

    /* Non-manifold face (0,1,2): A above it, (1,0,2,5) below, (0,1,2,6) above. */
    {
        const uint32_t t[12] = {0, 1, 2, 3, 1, 0, 2, 5, 0, 1, 2, 6};
        EXPECT_ERROR(tsr_tetmesh_create(pts, 7, t, 3, NULL, &out), TSR_ERROR_DEGENERATE, "non-manifold");
    }
    /* Duplicate tets; two tets on the same side of a shared face. */
    {
        const uint32_t dup[8] = {0, 1, 2, 3, 0, 1, 2, 3};
        const uint32_t same[8] = {0, 1, 2, 3, 0, 1, 2, 6};
        EXPECT_ERROR(tsr_tetmesh_create(pts, 5, dup, 2, NULL, &out), TSR_ERROR_DEGENERATE, "duplicates");
        EXPECT_ERROR(tsr_tetmesh_create(pts, 7, same, 2, NULL, &out), TSR_ERROR_DEGENERATE, "same side");
    }

    /* Bad options: struct_size 0, too small, too large. */
    {
        tsr_tetmesh_options bad = tsr_tetmesh_options_default();
        bad.struct_size = 0;
        EXPECT_ERROR(tsr_tetmesh_create(pts, 5, two, 2, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
        bad.struct_size = 4;
        EXPECT_ERROR(tsr_tetmesh_create(pts, 5, two, 2, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
        bad.struct_size = (uint32_t)sizeof(tsr_tetmesh_options) + 4;
        EXPECT_ERROR(tsr_tetmesh_create(pts, 5, two, 2, &bad, &out), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    }
    EXPECT(out == SENTINEL_MESH);
}

/* Queries on the valid two-tet mesh. */
static void queries(void)
{
    tsr_tetmesh *m = NULL;
    uint32_t index = SENTINEL_U32, n_attr = SENTINEL_U32;
    const double f[6] = {0.0, 1.0, 2.0, 3.0, 6.0, 0.0}; /* x + 2y + 3z at the 5 vertices, and a spare */
    double q[9] = {0.1, 0.1, 0.1, 0.6, 0.6, 0.6, 5.0, 5.0, 5.0}; /* in A, in B, outside */
    uint32_t tets[3] = {SENTINEL_U32, SENTINEL_U32, SENTINEL_U32};
    double values[9];
    size_t count = SENTINEL_SIZE, np = SENTINEL_SIZE;
    uint32_t faces[6];
    uint32_t tris[18];
    static const char sentinel_name[] = "sentinel";
    const char *name = sentinel_name;
    const double *vals = f;
    const uint32_t *opp = NULL;
    uint32_t t = SENTINEL_U32;
    double w[4];

    printf("\n-- counts, arrays, attributes\n");
    EXPECT_OK(tsr_tetmesh_create(pts, 5, two, 2, NULL, &m));
    EXPECT_ERROR(tsr_tetmesh_counts(NULL, &np, NULL, NULL), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_tetmesh_arrays(NULL, NULL, NULL, &opp), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT(np == SENTINEL_SIZE && opp == NULL);
    EXPECT_OK(tsr_tetmesh_arrays(m, NULL, NULL, &opp));
    /* A's face 0 (1,2,3) <-> B's face 3 (opposite its vertex 4); the rest is boundary. */
    EXPECT(opp != NULL && opp[0] == 4 * 1 + 3 && opp[7] == 0 && opp[1] == TSR_BOUNDARY && opp[4] == TSR_BOUNDARY);

    EXPECT_ERROR(tsr_tetmesh_add_attribute(NULL, "f", f, 5, &index), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_tetmesh_add_attribute(m, NULL, f, 5, &index), TSR_ERROR_NULL_ARGUMENT, "name");
    EXPECT_ERROR(tsr_tetmesh_add_attribute(m, "f", NULL, 5, &index), TSR_ERROR_NULL_ARGUMENT, "values");
    EXPECT_ERROR(tsr_tetmesh_add_attribute(m, "f", f, 4, &index), TSR_ERROR_INVALID_ARGUMENT, "4 values");
    EXPECT_ERROR(tsr_tetmesh_add_attribute(m, "f", f, 6, &index), TSR_ERROR_INVALID_ARGUMENT, "6 values");
    {
        double bad[5] = {0.0, 1.0, NAN, 3.0, 6.0};
        EXPECT_ERROR(tsr_tetmesh_add_attribute(m, "f", bad, 5, &index), TSR_ERROR_INVALID_ARGUMENT, "value 2");
        bad[2] = INFINITY;
        EXPECT_ERROR(tsr_tetmesh_add_attribute(m, "f", bad, 5, &index), TSR_ERROR_INVALID_ARGUMENT, "not finite");
    }
    EXPECT_ERROR(tsr_tetmesh_add_attribute(m, "\xff\xfe", f, 5, &index), TSR_ERROR_INVALID_ARGUMENT, "UTF-8");
    EXPECT_OK(tsr_tetmesh_num_attributes(m, &n_attr));
    EXPECT(index == SENTINEL_U32 && n_attr == 0); /* nothing was added */
    EXPECT_OK(tsr_tetmesh_add_attribute(m, "f", f, 5, &index));
    EXPECT(index == 0);
    index = SENTINEL_U32;
    EXPECT_ERROR(tsr_tetmesh_attribute_index(m, "nope", &index), TSR_ERROR_INVALID_ARGUMENT, "no attribute `nope`");
    EXPECT_ERROR(tsr_tetmesh_attribute_index(m, "nope", &index), TSR_ERROR_INVALID_ARGUMENT, "the mesh has: f");
    EXPECT_ERROR(tsr_tetmesh_attribute_index(m, NULL, &index), TSR_ERROR_NULL_ARGUMENT, "name");
    EXPECT_ERROR(tsr_tetmesh_attribute_index(m, "f", NULL), TSR_ERROR_NULL_ARGUMENT, "index");
    EXPECT_ERROR(tsr_tetmesh_attribute(m, 1, &name, &vals), TSR_ERROR_INVALID_ARGUMENT, "out of range");
    EXPECT_ERROR(tsr_tetmesh_num_attributes(m, NULL), TSR_ERROR_NULL_ARGUMENT, "count");
    EXPECT(index == SENTINEL_U32 && name == sentinel_name && vals == f);

    printf("\n-- location, interpolation, gradients\n");
    {
        int i;
        for (i = 0; i < 9; ++i) values[i] = SENTINEL_F64;
        for (i = 0; i < 4; ++i) w[i] = SENTINEL_F64;
    }
    /* Attribute index out of range. */
    EXPECT_ERROR(tsr_tetmesh_interpolate(m, 1, q, 3, 0.0, tets, values), TSR_ERROR_INVALID_ARGUMENT, "attribute index 1");
    EXPECT_ERROR(tsr_tetmesh_gradients(m, 3, 0, values), TSR_ERROR_INVALID_ARGUMENT, "attribute index 3");
    EXPECT_ERROR(tsr_tetmesh_gradients(m, 3, 1, values), TSR_ERROR_INVALID_ARGUMENT, "out of range");
    EXPECT_ERROR(tsr_tetmesh_interpolate_gradient(m, 2, q, 3, 0.0, tets, values), TSR_ERROR_INVALID_ARGUMENT,
                 "attribute index 2");
    /* NULLs. */
    EXPECT_ERROR(tsr_tetmesh_interpolate(NULL, 0, q, 3, 0.0, tets, values), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_tetmesh_interpolate(m, 0, NULL, 3, 0.0, tets, values), TSR_ERROR_NULL_ARGUMENT, "points");
    EXPECT_ERROR(tsr_tetmesh_interpolate(m, 0, q, 3, 0.0, tets, NULL), TSR_ERROR_NULL_ARGUMENT, "values");
    EXPECT_ERROR(tsr_tetmesh_locate(m, q, 3, NULL), TSR_ERROR_NULL_ARGUMENT, "tets");
    EXPECT_ERROR(tsr_tetmesh_locate(m, NULL, 3, tets), TSR_ERROR_NULL_ARGUMENT, "points");
    EXPECT_ERROR(tsr_tetmesh_gradients(m, 0, 0, NULL), TSR_ERROR_NULL_ARGUMENT, "gradients");
    EXPECT_ERROR(tsr_tetmesh_locate_point(NULL, q, TSR_NO_TET, &t, w), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_tetmesh_locate_point(m, NULL, TSR_NO_TET, &t, w), TSR_ERROR_NULL_ARGUMENT, "point");
    EXPECT_ERROR(tsr_tetmesh_locate_point(m, q, TSR_NO_TET, NULL, w), TSR_ERROR_NULL_ARGUMENT, "tet");
    /* Non-finite query points: the batch functions name the point's index. */
    {
        double bad[3] = {0.1, NAN, 0.1};
        EXPECT_ERROR(tsr_tetmesh_locate_point(m, bad, TSR_NO_TET, &t, w), TSR_ERROR_INVALID_ARGUMENT, "non-finite");
    }
    q[4] = NAN;
    EXPECT_ERROR(tsr_tetmesh_locate(m, q, 3, tets), TSR_ERROR_INVALID_ARGUMENT, "point 1");
    q[4] = 0.6;
    q[8] = INFINITY;
    EXPECT_ERROR(tsr_tetmesh_interpolate(m, 0, q, 3, 0.0, tets, values), TSR_ERROR_INVALID_ARGUMENT, "point 2");
    EXPECT_ERROR(tsr_tetmesh_interpolate_gradient(m, 0, q, 3, 0.0, tets, values), TSR_ERROR_INVALID_ARGUMENT,
                 "point 2");
    q[8] = 5.0;
    EXPECT(all_u32(tets, 3, SENTINEL_U32) && all_f64(values, 9, SENTINEL_F64) && t == SENTINEL_U32 &&
           all_f64(w, 4, SENTINEL_F64));

    /* The same calls succeed on good input (so the sentinels were reachable). */
    EXPECT_OK(tsr_tetmesh_interpolate(m, 0, q, 3, -1.0, tets, values));
    EXPECT(tets[0] == 0 && tets[1] == 1 && tets[2] == TSR_NO_TET);
    /* f = x + 2y + 3z is linear on the mesh: 0.6 at (.1,.1,.1), 3.6 at (.6,.6,.6). */
    EXPECT(fabs(values[0] - 0.6) < 1e-12 && fabs(values[1] - 3.6) < 1e-12 && values[2] == -1.0);
    EXPECT_OK(tsr_tetmesh_locate_point(m, q, TSR_NO_TET, &t, w));
    EXPECT(t == 0 && fabs(w[0] - 0.7) < 1e-12 && fabs(w[1] - 0.1) < 1e-12);

    printf("\n-- boundary queries\n");
    {
        size_t n = SENTINEL_SIZE;
        int i;
        for (i = 0; i < 6; ++i) faces[i] = SENTINEL_U32;
        for (i = 0; i < 18; ++i) tris[i] = SENTINEL_U32;
        EXPECT_OK(tsr_tetmesh_boundary_faces(m, NULL, 0, &count));
        EXPECT(count == 6);
        EXPECT_ERROR(tsr_tetmesh_boundary_faces(m, faces, 5, &n), TSR_ERROR_INVALID_ARGUMENT, "capacity 5");
        EXPECT_ERROR(tsr_tetmesh_boundary_triangles(m, tris, 5, &n), TSR_ERROR_INVALID_ARGUMENT, "capacity");
        EXPECT_ERROR(tsr_tetmesh_boundary_faces(m, faces, 6, NULL), TSR_ERROR_NULL_ARGUMENT, "count");
        EXPECT_ERROR(tsr_tetmesh_boundary_triangles(NULL, tris, 6, &n), TSR_ERROR_NULL_ARGUMENT, "mesh");
        EXPECT(n == SENTINEL_SIZE && all_u32(faces, 6, SENTINEL_U32) && all_u32(tris, 18, SENTINEL_U32));
        EXPECT_OK(tsr_tetmesh_boundary_faces(m, faces, 6, &n));
        EXPECT(n == 6 && faces[0] == 1 && faces[5] == 6); /* ascending: A's 1..3, B's 0..2 */
    }
    tsr_tetmesh_free(m);
    tsr_tetmesh_free(NULL); /* harmless */
}

/* tsr_tetmesh_locate_ex and tsr_tetmesh_interpolate_ex: progress up to 1,
 * the results of the plain calls, cancellation with nothing written. */
static void progress(void)
{
    enum { N = 5000 };
    static double q[N * 3], values[N], plain_values[N];
    static uint32_t tets[N], plain[N];
    tsr_grid *g = NULL;
    tsr_tetmesh *m = NULL;
    tsr_locate_options o = tsr_locate_options_default();
    double last = -1.0;
    int calls = 0, i;

    printf("\n-- tsr_tetmesh_locate_ex, tsr_tetmesh_interpolate_ex: progress and cancellation\n");
    EXPECT_OK(tsr_grid_create_marschner_lobb(9, &g));
    EXPECT_OK(tsr_tetmesh_from_grid(g, TSR_CELL_SPLIT_FIVE, &m));
    for (i = 0; i < N; ++i) {
        const double s = (double)i / N;
        q[3 * i] = 2.4 * s - 1.2;
        q[3 * i + 1] = 2.0 * fmod(7.3 * s, 1.0) - 1.0;
        q[3 * i + 2] = 2.0 * fmod(13.1 * s, 1.0) - 1.0;
    }
    EXPECT(o.struct_size == sizeof o && o.progress == NULL && o.progress_user == NULL);
    EXPECT_OK(tsr_tetmesh_locate(m, q, N, plain));
    EXPECT_OK(tsr_tetmesh_interpolate(m, 0, q, N, -1.0, NULL, plain_values));
    o.progress = keep_going;
    o.progress_user = &last;
    EXPECT_OK(tsr_tetmesh_locate_ex(m, q, N, &o, tets));
    EXPECT(last == 1.0 && increasing && memcmp(tets, plain, sizeof tets) == 0);
    last = -1.0;
    EXPECT_OK(tsr_tetmesh_interpolate_ex(m, 0, q, N, -1.0, &o, tets, values));
    EXPECT(last == 1.0 && increasing && memcmp(values, plain_values, sizeof values) == 0);
    EXPECT_OK(tsr_tetmesh_locate_ex(m, q, N, NULL, tets));
    EXPECT(memcmp(tets, plain, sizeof tets) == 0);

    for (i = 0; i < N; ++i) {
        tets[i] = SENTINEL_U32;
        values[i] = SENTINEL_F64;
    }
    o.progress = cancel_at_third;
    o.progress_user = &calls;
    EXPECT_ERROR(tsr_tetmesh_locate_ex(m, q, N, &o, tets), TSR_ERROR_CANCELLED, "cancelled");
    EXPECT(calls == 3 && all_u32(tets, N, SENTINEL_U32));
    calls = 0;
    EXPECT_ERROR(tsr_tetmesh_interpolate_ex(m, 0, q, N, -1.0, &o, tets, values), TSR_ERROR_CANCELLED,
                 "cancelled");
    EXPECT(calls == 3 && all_u32(tets, N, SENTINEL_U32) && all_f64(values, N, SENTINEL_F64));
    calls = 0;
    EXPECT_ERROR(tsr_tetmesh_interpolate_ex(m, 0, q, N, -1.0, &o, NULL, values), TSR_ERROR_CANCELLED,
                 "cancelled");
    EXPECT(calls == 3 && all_f64(values, N, SENTINEL_F64));
    o.struct_size = 4;
    EXPECT_ERROR(tsr_tetmesh_locate_ex(m, q, N, &o, tets), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    EXPECT_ERROR(tsr_tetmesh_interpolate_ex(m, 0, q, N, -1.0, &o, tets, values), TSR_ERROR_INVALID_ARGUMENT,
                 "struct_size");
    EXPECT(calls == 3 && all_u32(tets, N, SENTINEL_U32) && all_f64(values, N, SENTINEL_F64));
    tsr_tetmesh_free(m);
    tsr_grid_free(g);
}

int main(void)
{
    printf("tet_error_paths: Tessera %s\n", tsr_version_string());
    creation();
    queries();
    progress();
    printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
