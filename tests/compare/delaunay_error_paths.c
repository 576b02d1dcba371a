/*
 * delaunay_error_paths: every documented failure of tsr_delaunay and
 * tsr_tetmesh_duplicates gives its exact status, a fresh message naming the
 * fault (a key word is checked) and leaves the out-arguments untouched (each
 * is pre-set to a sentinel and compared afterwards); and two successes that
 * stress the arithmetic: coordinates spanning 1e-12 .. 1e12 in mixed clusters
 * give a valid mesh (orientation checked with an error-bounded long double
 * determinant, links, hull closed and filled), and duplicates are reported
 * with the lowest index kept. Plain C11.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tessera.h>

#include "expect.h"
#include "progress_callbacks.h"

#define SENTINEL_MESH ((tsr_tetmesh *)(uintptr_t)0x5e47)
#define SENTINEL_SIZE ((size_t)123456789)
#define SENTINEL_PAIRS ((const uint32_t *)(uintptr_t)0x9a1f)

/* xorshift64 in [0, 1): the same points on every platform. */
static uint64_t rng_state = 0x2545F4914F6CDD1Dull;
static double rnd(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) / 9007199254740992.0; /* 2^53 */
}

/* The sign of det[b-a, c-a, d-a] when the long double evaluation decides it:
 * 1 or -1, or 0 when |det| is within the forward error bound (Shewchuk's
 * orient3d bound is 7u.permanent, u the unit roundoff; 16u is used). */
static int orient_based(const double *a, const double *b, const double *c, const double *d)
{
    long double u[3], v[3], w[3], m0, m1, m2, det, perm;
    int k;
    for (k = 0; k < 3; ++k) {
        u[k] = (long double)b[k] - a[k];
        v[k] = (long double)c[k] - a[k];
        w[k] = (long double)d[k] - a[k];
    }
    m0 = v[1] * w[2] - v[2] * w[1];
    m1 = v[0] * w[2] - v[2] * w[0];
    m2 = v[0] * w[1] - v[1] * w[0];
    det = u[0] * m0 - u[1] * m1 + u[2] * m2;
    perm = fabsl(u[0]) * (fabsl(v[1] * w[2]) + fabsl(v[2] * w[1])) +
           fabsl(u[1]) * (fabsl(v[0] * w[2]) + fabsl(v[2] * w[0])) +
           fabsl(u[2]) * (fabsl(v[0] * w[1]) + fabsl(v[1] * w[0]));
    if (det > 8 * LDBL_EPSILON * perm) {
        return 1;
    }
    if (-det > 8 * LDBL_EPSILON * perm) {
        return -1;
    }
    return 0;
}

/* The orientation of (a, b, c, d), evaluated with each vertex in turn as the
 * base (even permutations keep the sign) until one decides it: with points
 * 1e-12 and 1 apart, only a base among the small ones keeps their
 * differences exact. 0 when no base decides. */
static int orient_ld(const double *a, const double *b, const double *c, const double *d)
{
    int s = orient_based(a, b, c, d);
    if (s == 0) {
        s = orient_based(b, a, d, c);
    }
    if (s == 0) {
        s = orient_based(c, d, a, b);
    }
    if (s == 0) {
        s = orient_based(d, c, b, a);
    }
    return s;
}

/* Six times the signed volume of (a, b, c, d) in long double. */
static long double det_ld(const double *a, const double *b, const double *c, const double *d)
{
    long double u[3], v[3], w[3];
    int k;
    for (k = 0; k < 3; ++k) {
        u[k] = (long double)b[k] - a[k];
        v[k] = (long double)c[k] - a[k];
        w[k] = (long double)d[k] - a[k];
    }
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0]);
}

/* Each failure leaves *out at the sentinel. */
static void failures_(void)
{
    tsr_tetmesh *out = SENTINEL_MESH;
    static double p[1000 * 3];
    static const double tet4[4 * 3] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    int i;

    printf("\n-- tsr_delaunay: arguments\n");
    EXPECT_ERROR(tsr_delaunay(NULL, 4, &out), TSR_ERROR_NULL_ARGUMENT, "points");
    EXPECT_ERROR(tsr_delaunay(tet4, 4, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_delaunay(tet4, SIZE_MAX / 2, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");
    EXPECT(out == SENTINEL_MESH);

    printf("\n-- tsr_delaunay: too few points\n");
    EXPECT_ERROR(tsr_delaunay(NULL, 0, &out), TSR_ERROR_DEGENERATE, "0 points");
    EXPECT_ERROR(tsr_delaunay(tet4, 0, &out), TSR_ERROR_DEGENERATE, "0 points");
    EXPECT_ERROR(tsr_delaunay(tet4, 1, &out), TSR_ERROR_DEGENERATE, "1 points");
    EXPECT_ERROR(tsr_delaunay(tet4, 2, &out), TSR_ERROR_DEGENERATE, "2 points");
    EXPECT_ERROR(tsr_delaunay(tet4, 3, &out), TSR_ERROR_DEGENERATE, "3 points");
    EXPECT(out == SENTINEL_MESH);

    printf("\n-- tsr_delaunay: no tetrahedralization exists\n");
    {
        /* 4 coplanar points: a unit square. */
        static const double sq[4 * 3] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
        EXPECT_ERROR(tsr_delaunay(sq, 4, &out), TSR_ERROR_DEGENERATE, "coplanar");
    }
    /* 1000 points exactly on the tilted plane z = x + 2y - 3 (dyadic, so the
     * plane equation holds exactly in double). */
    for (i = 0; i < 1000; ++i) {
        p[3 * i + 0] = (double)(i % 37) * 0.125;
        p[3 * i + 1] = (double)((i * 7) % 41) * 0.25;
        p[3 * i + 2] = p[3 * i + 0] + 2 * p[3 * i + 1] - 3;
    }
    EXPECT_ERROR(tsr_delaunay(p, 1000, &out), TSR_ERROR_DEGENERATE, "coplanar");
    /* Collinear: (t, 2t, -3t). */
    for (i = 0; i < 20; ++i) {
        p[3 * i + 0] = i;
        p[3 * i + 1] = 2.0 * i;
        p[3 * i + 2] = -3.0 * i;
    }
    EXPECT_ERROR(tsr_delaunay(p, 20, &out), TSR_ERROR_DEGENERATE, "collinear");
    /* All equal. */
    for (i = 0; i < 30; ++i) {
        p[3 * i + 0] = 0.1;
        p[3 * i + 1] = -7.0;
        p[3 * i + 2] = 1e5;
    }
    EXPECT_ERROR(tsr_delaunay(p, 30, &out), TSR_ERROR_DEGENERATE, "equal");
    /* Four points but only three distinct. */
    {
        static const double three[4 * 3] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0};
        EXPECT_ERROR(tsr_delaunay(three, 4, &out), TSR_ERROR_DEGENERATE, "no tetrahedralization");
    }
    EXPECT(out == SENTINEL_MESH);

    printf("\n-- tsr_delaunay: coordinates\n");
    {
        static const double eight[8 * 3] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1,
                                            0.3, 0.3, 0.3, 1, 1, 1, 0.5, 2, 0, -1, 0.25, 3};
        memcpy(p, eight, sizeof eight);
    }
    p[3 * 2 + 1] = NAN;
    EXPECT_ERROR(tsr_delaunay(p, 8, &out), TSR_ERROR_INVALID_ARGUMENT, "point 2");
    p[3 * 2 + 1] = 1.0;
    p[3 * 6 + 0] = INFINITY;
    EXPECT_ERROR(tsr_delaunay(p, 8, &out), TSR_ERROR_INVALID_ARGUMENT, "point 6");
    p[3 * 6 + 0] = -INFINITY;
    EXPECT_ERROR(tsr_delaunay(p, 8, &out), TSR_ERROR_INVALID_ARGUMENT, "not finite");
    p[3 * 6 + 0] = 0.5;
    p[3 * 7 + 2] = 1.1e307;
    EXPECT_ERROR(tsr_delaunay(p, 8, &out), TSR_ERROR_INVALID_ARGUMENT, "point 7");
    EXPECT_ERROR(tsr_delaunay(p, 8, &out), TSR_ERROR_INVALID_ARGUMENT, "exceeds 1e307");
    p[3 * 7 + 2] = -1.0000001e307;
    EXPECT_ERROR(tsr_delaunay(p, 8, &out), TSR_ERROR_INVALID_ARGUMENT, "exceeds");
    EXPECT(out == SENTINEL_MESH);
    /* The limit itself is accepted. */
    {
        static const double far[4 * 3] = {-1e307, -1e307, -1e307, 1e307, -1e307, -1e307,
                                          -1e307, 1e307,  -1e307, -1e307, -1e307, 1e307};
        tsr_tetmesh *m = NULL;
        size_t nt = 0;
        EXPECT_OK(tsr_delaunay(far, 4, &m));
        EXPECT_OK(tsr_tetmesh_counts(m, NULL, &nt, NULL));
        EXPECT(nt == 1);
        tsr_tetmesh_free(m);
    }
}

/* Checks the mesh of `n` points is valid; returns the number of tets. */
static size_t check_mesh(const tsr_tetmesh *m, const double *p, size_t n, size_t n_unused)
{
    size_t np = 0, nt = 0, t, h, nb = 0, n_used = 0, hull_vertices = 0;
    const uint32_t *tets = NULL, *opp = NULL;
    size_t positive = 0, negative = 0, undecided = 0, bad_links = 0;
    unsigned char *used = calloc(n, 1), *on_hull = calloc(n, 1);
    uint32_t *tris = NULL;
    size_t n_tris = 0;
    long double volume = 0, enclosed = 0;
    tsr_tet_quality *q = NULL;
    size_t q_nonpositive = 0;

    EXPECT_OK(tsr_tetmesh_counts(m, &np, &nt, NULL));
    EXPECT_OK(tsr_tetmesh_arrays(m, NULL, &tets, &opp));
    EXPECT(np == n && nt > 0 && tets != NULL && opp != NULL && used != NULL && on_hull != NULL);
    if (tets == NULL || opp == NULL || used == NULL || on_hull == NULL) {
        free(used);
        free(on_hull);
        return 0;
    }
    for (t = 0; t < nt; ++t) {
        const uint32_t *v = tets + 4 * t;
        int s = orient_ld(p + 3 * v[0], p + 3 * v[1], p + 3 * v[2], p + 3 * v[3]);
        positive += s > 0;
        negative += s < 0;
        undecided += s == 0;
        volume += det_ld(p + 3 * v[0], p + 3 * v[1], p + 3 * v[2], p + 3 * v[3]) / 6;
        for (h = 0; h < 4; ++h) {
            n_used += !used[v[h]];
            used[v[h]] = 1;
        }
    }
    for (h = 0; h < 4 * nt; ++h) {
        if (opp[h] == TSR_BOUNDARY) {
            ++nb;
        } else if (opp[h] >= 4 * nt || opp[opp[h]] != h) {
            ++bad_links;
        }
    }
    printf("   %zu tets: %zu positive, %zu negative, %zu undecided in long double; %zu boundary faces\n",
           nt, positive, negative, undecided, nb);
    EXPECT(positive == nt && negative == 0 && undecided == 0);
    EXPECT(bad_links == 0);
    EXPECT(n_used == n - n_unused);

    /* The hull: closed, genus 0 (V - E + F = 2), enclosing the tets' volume. */
    EXPECT_OK(tsr_tetmesh_boundary_triangles(m, NULL, 0, &n_tris));
    tris = malloc(3 * n_tris * sizeof *tris);
    EXPECT(tris != NULL && n_tris == nb && n_tris % 2 == 0);
    if (tris != NULL) {
        EXPECT_OK(tsr_tetmesh_boundary_triangles(m, tris, n_tris, &n_tris));
        for (t = 0; t < n_tris; ++t) {
            const double zero[3] = {0, 0, 0};
            const uint32_t *f = tris + 3 * t;
            enclosed += det_ld(zero, p + 3 * f[0], p + 3 * f[1], p + 3 * f[2]) / 6;
            for (h = 0; h < 3; ++h) {
                hull_vertices += !on_hull[f[h]];
                on_hull[f[h]] = 1;
            }
        }
        printf("   hull: %zu vertices, %zu triangles; volume %.17Lg, enclosed %.17Lg\n", hull_vertices,
               n_tris, volume, enclosed);
        EXPECT((long)hull_vertices - (long)(3 * n_tris / 2) + (long)n_tris == 2);
        EXPECT(fabsl(volume - enclosed) <= 1e-12L * enclosed);
    }
    /* The library's own volumes come from the exact orientation predicate's
     * value, so they are positive for every tet, also where points 1e-12
     * apart meet points at distance 1 (a plain double determinant gives
     * zero or negative volumes there). */
    q = malloc(nt * sizeof *q);
    EXPECT(q != NULL);
    if (q != NULL) {
        EXPECT_OK(tsr_tetmesh_quality(m, q));
        for (t = 0; t < nt; ++t) {
            q_nonpositive += !(q[t].volume > 0);
        }
        printf("   tsr_tetmesh_quality: %zu of %zu volumes not positive\n", q_nonpositive, nt);
        EXPECT(q_nonpositive == 0);
    }
    free(q);
    free(tris);
    free(used);
    free(on_hull);
    return nt;
}

/* Clusters of 60 points at scales 1e-12, 1e-6, 1, 1e6 and 1e12 around the
 * origin and off it, plus a cluster of spread 1e-3 around (1e6, 1e6, 1e6). */
static void wide_range(void)
{
    enum { PER = 60, CLUSTERS = 6, N = PER * CLUSTERS };
    static double p[N * 3];
    static const double scale[CLUSTERS] = {1e-12, 1e-6, 1.0, 1e6, 1e12, 1e-3};
    tsr_tetmesh *m = NULL;
    const uint32_t *pairs = SENTINEL_PAIRS;
    size_t count = SENTINEL_SIZE;
    int c, i, k;

    printf("\n-- tsr_delaunay: coordinates spanning 1e-12 .. 1e12\n");
    for (c = 0; c < CLUSTERS; ++c) {
        for (i = 0; i < PER; ++i) {
            for (k = 0; k < 3; ++k) {
                /* Odd clusters sit off the origin by 3 of their own spreads. */
                double centre = c == 5 ? 1e6 : (c % 2 ? 3.0 * scale[c] : 0.0);
                p[3 * (c * PER + i) + k] = centre + scale[c] * (2 * rnd() - 1);
            }
        }
    }
    EXPECT_OK(tsr_delaunay(p, N, &m));
    if (m == NULL) {
        return;
    }
    check_mesh(m, p, N, 0);
    EXPECT_OK(tsr_tetmesh_duplicates(m, &pairs, &count));
    EXPECT(count == 0);
    tsr_tetmesh_free(m);
}

/* The cube's corners and its centre, then copies: 9 = 3, 10 = 0, 11 = 3,
 * 12 = 8; reported sorted by duplicate with the lowest index kept. */
static void duplicates(void)
{
    static const double p[13 * 3] = {
        0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1, /* 0..7 */
        0.5, 0.5, 0.5,                                                          /* 8 */
        1, 1, 0, 0, 0, 0, 1, 1, 0, 0.5, 0.5, 0.5,                               /* 9..12 */
    };
    static const uint32_t want[8] = {9, 3, 10, 0, 11, 3, 12, 8};
    tsr_tetmesh *m = NULL, *created = NULL;
    const uint32_t *pairs = SENTINEL_PAIRS;
    const uint32_t *tets = NULL;
    size_t count = SENTINEL_SIZE, nt = 0, t;
    int uses_duplicate = 0;

    printf("\n-- tsr_tetmesh_duplicates\n");
    EXPECT_OK(tsr_delaunay(p, 13, &m));
    if (m == NULL) {
        return;
    }
    EXPECT_ERROR(tsr_tetmesh_duplicates(NULL, &pairs, &count), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_tetmesh_duplicates(m, &pairs, NULL), TSR_ERROR_NULL_ARGUMENT, "count");
    EXPECT(pairs == SENTINEL_PAIRS && count == SENTINEL_SIZE);
    EXPECT_OK(tsr_tetmesh_duplicates(m, NULL, &count)); /* the count alone */
    EXPECT(count == 4);
    count = SENTINEL_SIZE;
    EXPECT_OK(tsr_tetmesh_duplicates(m, &pairs, &count));
    EXPECT(count == 4 && pairs != NULL && pairs != SENTINEL_PAIRS && memcmp(pairs, want, sizeof want) == 0);
    EXPECT(check_mesh(m, p, 13, 4) == 12); /* the centre joined to the 12 hull triangles */
    EXPECT_OK(tsr_tetmesh_arrays(m, NULL, &tets, NULL));
    EXPECT_OK(tsr_tetmesh_counts(m, NULL, &nt, NULL));
    for (t = 0; tets != NULL && t < 4 * nt; ++t) {
        uses_duplicate |= tets[t] >= 9;
    }
    EXPECT(!uses_duplicate);

    /* A mesh not made by tsr_delaunay has none. */
    {
        static const uint32_t one[4] = {0, 1, 2, 4};
        count = SENTINEL_SIZE;
        EXPECT_OK(tsr_tetmesh_create(p, 5, one, 1, NULL, &created));
        EXPECT_OK(tsr_tetmesh_duplicates(created, &pairs, &count));
        EXPECT(count == 0);
        tsr_tetmesh_free(created);
    }
    tsr_tetmesh_free(m);
}

static void progress(void)
{
    enum { N = 20000 };
    static double p[N * 3];
    tsr_delaunay_options o = tsr_delaunay_options_default();
    tsr_tetmesh *out = SENTINEL_MESH, *m = NULL;
    double last = -1.0;
    int calls = 0, i;

    printf("\n-- tsr_delaunay_ex: progress and cancellation\n");
    for (i = 0; i < N * 3; ++i) {
        p[i] = rnd();
    }
    EXPECT(o.struct_size == sizeof o && o.progress == NULL && o.progress_user == NULL);
    o.progress = keep_going;
    o.progress_user = &last;
    EXPECT_OK(tsr_delaunay_ex(p, N, &o, &m));
    EXPECT(m != NULL && last == 1.0 && increasing);
    if (m != NULL) {
        size_t np = 0, nt = 0, nt0 = 0;
        tsr_tetmesh *plain = NULL;
        EXPECT_OK(tsr_tetmesh_counts(m, &np, &nt, NULL));
        EXPECT_OK(tsr_delaunay_ex(p, N, NULL, &plain));
        EXPECT_OK(tsr_tetmesh_counts(plain, &np, &nt0, NULL));
        EXPECT(nt == nt0 && nt > 5 * N);
        tsr_tetmesh_free(plain);
    }
    tsr_tetmesh_free(m);
    o.progress = cancel_at_third;
    o.progress_user = &calls;
    EXPECT_ERROR(tsr_delaunay_ex(p, N, &o, &out), TSR_ERROR_CANCELLED, "cancelled");
    EXPECT(calls == 3 && out == SENTINEL_MESH);
    o.struct_size = 4;
    EXPECT_ERROR(tsr_delaunay_ex(p, N, &o, &out), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    EXPECT(calls == 3 && out == SENTINEL_MESH);
    EXPECT_ERROR(tsr_delaunay_ex(NULL, N, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "points");
    EXPECT(out == SENTINEL_MESH);
}

int main(void)
{
    printf("delaunay_error_paths: Tessera %s\n", tsr_version_string());
    failures_();
    wide_range();
    duplicates();
    progress();
    printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
