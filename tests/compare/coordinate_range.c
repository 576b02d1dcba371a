/*
 * coordinate_range: the tet-mesh C ABI at extreme scales (issue 22). The
 * two-tet mesh of tet_error_paths (volumes 1/6 and 1/3, f = x + 2y + 3z)
 * scaled by S from subnormal to 1e300, and Delaunay meshes of points scaled
 * by 1e-300 and 1e-120:
 *  - tsr_tetmesh_locate_point finds the right tet with the scale-1
 *    barycentric coordinates (no 4 GiB location grid, no NaN);
 *  - tsr_tetmesh_interpolate gives f at the centroids; tsr_tetmesh_gradients
 *    (1, 2, 3)/S where that is a normal double, +inf where it overflows;
 *  - tsr_tetmesh_quality_stats gives volumes in world units (0.5 S^3: +inf
 *    beyond doubles, 0 below them, never 1/6 of a unit) and the scale-1
 *    shape measures;
 *  - tsr_tetmesh_isosurface gives a surface whose area (tsr_surface_area)
 *    is the scale-1 area times S^2, or +inf;
 *  - tsr_delaunay on 1e-300 points is no longer "coplanar";
 *  - coordinates beyond 1e307 are TSR_ERROR_INVALID_ARGUMENT naming the
 *    limit, the output untouched.
 * Tolerance 1e-13 relative (each value is a handful of roundings of
 * coordinates that are 0 or exactly S). Plain C11.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <tessera.h>

#include "expect.h"

#define SENTINEL_MESH ((tsr_tetmesh *)(uintptr_t)0x5e47)

static const double unit_pts[5 * 3] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
static const uint32_t two[8] = {0, 1, 2, 3, 1, 2, 3, 4};

/* got == want * s^n in world units: relative 1e-13 where that is a normal
 * double, +inf on overflow, within 4 subnormal ulps on underflow. The
 * expectation is formed from frexp's mantissa and exponent and rounded once
 * by ldexp, so it neither overflows nor underflows on the way. */
static int world(double got, double want, double s, int n)
{
    int e = 0, k;
    double m = frexp(s, &e), mant = want;
    for (k = 0; k < abs(n); ++k) mant = n > 0 ? mant * m : mant / m;
    want = ldexp(mant, n * e);
    if (isinf(want)) return got == want;
    if (fabs(want) < DBL_MIN) return fabs(got - want) <= 4 * DBL_TRUE_MIN;
    return fabs(got - want) <= 1e-13 * fabs(want);
}

/* Agreement expected of scale-free results (weights, values) at scale s:
 * 1e-13, plus the rounding of 0.25 s and 0.5 s where s is subnormal and
 * has fewer than 53 bits (16 subnormal ulps relative to s). */
static double tolerance(double s)
{
    return 1e-13 + 16 * DBL_TRUE_MIN / s;
}

static tsr_tetmesh *scaled_mesh(double s)
{
    double p[5 * 3], f[5];
    tsr_tetmesh *m = NULL;
    uint32_t index = 0;
    int i;
    for (i = 0; i < 15; ++i) p[i] = unit_pts[i] * s;
    for (i = 0; i < 5; ++i) f[i] = unit_pts[3 * i] + 2 * unit_pts[3 * i + 1] + 3 * unit_pts[3 * i + 2];
    EXPECT_OK(tsr_tetmesh_create(p, 5, two, 2, NULL, &m));
    EXPECT_OK(tsr_tetmesh_add_attribute(m, "f", f, 5, &index));
    return m;
}

static void one_scale(double s, const tsr_tet_quality_stats *unit, double unit_area)
{
    tsr_tetmesh *m = scaled_mesh(s);
    tsr_tet_quality_stats q;
    tsr_surface *surface = NULL;
    double c0[3] = {0.25 * s, 0.25 * s, 0.25 * s}, c1[3] = {0.5 * s, 0.5 * s, 0.5 * s};
    double pts[6] = {0.25 * s, 0.25 * s, 0.25 * s, 0.5 * s, 0.5 * s, 0.5 * s};
    double w[4], values[2], g[2 * 3], area = 0, tol = tolerance(s);
    uint32_t tet = 7, tets[2];
    int ok, i;
    printf("scale %g\n", s);
    if (!m) return;
    EXPECT_OK(tsr_tetmesh_locate_point(m, c0, TSR_NO_TET, &tet, w));
    EXPECT(tet == 0 && fabs(w[0] - 0.25) < tol && fabs(w[1] - 0.25) < tol && fabs(w[2] - 0.25) < tol &&
           fabs(w[3] - 0.25) < tol);
    EXPECT_OK(tsr_tetmesh_locate_point(m, c1, TSR_NO_TET, &tet, w));
    EXPECT(tet == 1 && !isnan(w[0]) && fabs(w[0] + w[1] + w[2] + w[3] - 1) < tol);
    EXPECT_OK(tsr_tetmesh_interpolate(m, 0, pts, 2, NAN, tets, values));
    EXPECT(tets[0] == 0 && tets[1] == 1 && fabs(values[0] - 1.5) < 3 * tol && fabs(values[1] - 3) < 6 * tol);
    EXPECT_OK(tsr_tetmesh_gradients(m, 0, 0, g));
    ok = 1;
    for (i = 0; i < 2; ++i) {
        ok = ok && world(g[3 * i], 1, s, -1) && world(g[3 * i + 1], 2, s, -1) && world(g[3 * i + 2], 3, s, -1);
    }
    EXPECT(ok);
    EXPECT_OK(tsr_tetmesh_quality_stats(m, &q));
    EXPECT(world(q.total_volume, 0.5, s, 3) && world(q.volume.min, 1.0 / 6, s, 3) &&
           world(q.volume.max, 1.0 / 3, s, 3));
    EXPECT(fabs(q.radius_ratio.mean - unit->radius_ratio.mean) < 1e-13 &&
           fabs(q.min_dihedral.min - unit->min_dihedral.min) < 1e-11 &&
           fabs(q.max_dihedral.max - unit->max_dihedral.max) < 1e-11);
    EXPECT_OK(tsr_tetmesh_isosurface(m, 0, 2.5, &surface));
    EXPECT_OK(tsr_surface_area(surface, &area));
    EXPECT(world(area, unit_area, s, 2));
    tsr_surface_free(surface);
    tsr_tetmesh_free(m);
}

/* 200 pseudo-random points in [0, 1)^3 times s. */
static void cloud(double s, double *p)
{
    uint64_t state = 0x9e3779b97f4a7c15u;
    int i;
    for (i = 0; i < 600; ++i) {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        p[i] = (double)(state >> 11) / 9007199254740992.0 * s;
    }
}

static void delaunay_at(double s, size_t unit_tets)
{
    static double p[600];
    tsr_tetmesh *m = NULL;
    size_t nt = 0;
    uint32_t tet = TSR_NO_TET;
    double w[4];
    int i, located = 1;
    cloud(s, p);
    printf("delaunay at scale %g\n", s);
    EXPECT_OK(tsr_delaunay(p, 200, &m));
    if (!m) return;
    EXPECT_OK(tsr_tetmesh_counts(m, NULL, &nt, NULL));
    EXPECT(nt == unit_tets);
    for (i = 0; i < 200; i += 9) {
        located = located && tsr_tetmesh_locate_point(m, p + 3 * i, TSR_NO_TET, &tet, w) == TSR_OK &&
                  tet != TSR_NO_TET && !isnan(w[0]);
    }
    EXPECT(located);
    tsr_tetmesh_free(m);
}

int main(void)
{
    static const double scales[] = {1e-320, 1e-310, 1e-300, 1e-120, 1e-110, 1e-105,
                                    1e100,  1e110,  1e154,  1e300};
    tsr_tet_quality_stats unit;
    tsr_surface *surface = NULL;
    tsr_tetmesh *m = scaled_mesh(1.0), *out = SENTINEL_MESH;
    double unit_area = 0, p[5 * 3];
    size_t unit_tets = 0, i;
    EXPECT_OK(tsr_tetmesh_quality_stats(m, &unit));
    EXPECT(fabs(unit.total_volume - 0.5) < 1e-15);
    EXPECT_OK(tsr_tetmesh_isosurface(m, 0, 2.5, &surface));
    EXPECT_OK(tsr_surface_area(surface, &unit_area));
    EXPECT(unit_area > 0.1);
    tsr_surface_free(surface);
    tsr_tetmesh_free(m);
    for (i = 0; i < sizeof scales / sizeof scales[0]; ++i) one_scale(scales[i], &unit, unit_area);

    {
        static double q[600];
        cloud(1.0, q);
        EXPECT_OK(tsr_delaunay(q, 200, &m));
        EXPECT_OK(tsr_tetmesh_counts(m, NULL, &unit_tets, NULL));
        tsr_tetmesh_free(m);
    }
    delaunay_at(1e-300, unit_tets);
    delaunay_at(1e-120, unit_tets);
    delaunay_at(1e300, unit_tets);

    /* Beyond 1e307: a clear error, nothing written. */
    for (i = 0; i < 15; ++i) p[i] = unit_pts[i];
    p[3 * 4 + 2] = 2e307;
    EXPECT_ERROR(tsr_tetmesh_create(p, 5, two, 2, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "1e307");
    EXPECT_ERROR(tsr_delaunay(p, 5, &out), TSR_ERROR_INVALID_ARGUMENT, "1e307");
    EXPECT(out == SENTINEL_MESH);
    printf("%d checks, %d failures\n", checks, failures);
    return failures ? 1 : 0;
}
