/*
 * curve_error_paths: every documented failure of tsr_subdivide_curve,
 * tsr_curve_bspline_limit and tsr_subdivide_butterfly gives its exact status
 * and a fresh message naming the fault and leaves the outputs untouched --
 * NULL pointers, components 0, too few points, NaN, bad closed / scheme /
 * tension values, levels whose output would overflow 32-bit counts (refused
 * before allocating), a capacity below the count; quads, non-manifold edges,
 * inconsistent orientation, bow-tie vertices, valence-2 interior vertices --
 * and the successful calls give the counts and values the rules imply.
 * Plain C11.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include <tessera.h>

#include "expect.h"

#define SENTINEL ((tsr_surface *)(uintptr_t)0x5e47)

static double seen[8];
static int n_seen = 0;

static int record(void *user, double fraction)
{
    (void)user;
    if (n_seen < 8) {
        seen[n_seen] = fraction;
    }
    ++n_seen;
    return 1;
}

static int cancel(void *user, double fraction)
{
    (void)fraction;
    ++*(int *)user;
    return 0;
}

int main(void)
{
    const double line[8] = {1.0, 0.0, 2.0, 0.0, 4.0, 0.0, 8.0, 0.0}; /* 4 points in 2D */
    double nan_line[4] = {0.0, 0.0, 1.0, 0.0};
    double out[64];
    size_t n_out = 12345, i;
    const double tri_p[12] = {0, 0, 0, 16, 0, 0, 0, 16, 0, 16, 16, 0};
    const uint32_t tri[3] = {0, 1, 2};
    const uint32_t three_on_edge[9] = {0, 1, 2, 1, 0, 3, 1, 0, 2};
    const uint32_t same_way[6] = {0, 1, 2, 0, 1, 3};
    const double bow_p[15] = {0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0};
    const uint32_t bow[6] = {0, 1, 2, 0, 3, 4};
    const uint32_t pillow[6] = {0, 1, 2, 0, 2, 1};
    const uint32_t out_of_range[3] = {0, 1, 7};
    double bad_p[12];
    tsr_surface *mesh = SENTINEL;
    size_t nv = 0, nf = 0;
    const double *pos = NULL;

    nan_line[3] = NAN;
    for (i = 0; i < 64; ++i) {
        out[i] = -7.0;
    }

    /* Curves: NULL arguments. */
    EXPECT_ERROR(tsr_subdivide_curve(NULL, 4, 2, 0, TSR_CURVE_BSPLINE, 0.0, 1, out, 32, &n_out),
                 TSR_ERROR_NULL_ARGUMENT, "points");
    EXPECT_ERROR(tsr_subdivide_curve(line, 4, 2, 0, TSR_CURVE_BSPLINE, 0.0, 1, out, 32, NULL),
                 TSR_ERROR_NULL_ARGUMENT, "n_out");
    EXPECT_ERROR(tsr_curve_bspline_limit(line, 4, 2, 0, NULL), TSR_ERROR_NULL_ARGUMENT, "out");

    /* Curves: bad values. */
    EXPECT_ERROR(tsr_subdivide_curve(line, 4, 0, 0, TSR_CURVE_BSPLINE, 0.0, 1, out, 32, &n_out),
                 TSR_ERROR_INVALID_ARGUMENT, "components is 0");
    EXPECT_ERROR(tsr_subdivide_curve(line, 1, 2, 0, TSR_CURVE_BSPLINE, 0.0, 1, out, 32, &n_out),
                 TSR_ERROR_INVALID_ARGUMENT, "at least 2");
    EXPECT_ERROR(tsr_subdivide_curve(line, 2, 2, 1, TSR_CURVE_FOUR_POINT, TSR_FOUR_POINT_TENSION, 1, out, 32,
                                     &n_out),
                 TSR_ERROR_INVALID_ARGUMENT, "at least 3");
    EXPECT_ERROR(tsr_subdivide_curve(nan_line, 2, 2, 0, TSR_CURVE_BSPLINE, 0.0, 1, out, 32, &n_out),
                 TSR_ERROR_INVALID_ARGUMENT, "non-finite");
    EXPECT_ERROR(tsr_subdivide_curve(line, 4, 2, 2, TSR_CURVE_BSPLINE, 0.0, 1, out, 32, &n_out),
                 TSR_ERROR_INVALID_ARGUMENT, "closed is 2");
    EXPECT_ERROR(tsr_subdivide_curve(line, 4, 2, 0, 2, 0.0, 1, out, 32, &n_out), TSR_ERROR_INVALID_ARGUMENT,
                 "scheme is 2");
    EXPECT_ERROR(tsr_subdivide_curve(line, 4, 2, 0, TSR_CURVE_FOUR_POINT, 0.3, 1, out, 32, &n_out),
                 TSR_ERROR_INVALID_ARGUMENT, "tension");
    EXPECT_ERROR(tsr_subdivide_curve(line, 4, 2, 0, TSR_CURVE_FOUR_POINT, NAN, 1, out, 32, &n_out),
                 TSR_ERROR_INVALID_ARGUMENT, "tension");
    EXPECT_ERROR(tsr_subdivide_curve(line, 4, 2, 1, TSR_CURVE_BSPLINE, 0.0, 31, NULL, 0, &n_out),
                 TSR_ERROR_INVALID_ARGUMENT, "2^32 - 1");
    EXPECT_ERROR(tsr_subdivide_curve(line, 4, 2, 1, TSR_CURVE_BSPLINE, 0.0, 0xFFFFFFFFu, NULL, 0, &n_out),
                 TSR_ERROR_INVALID_ARGUMENT, "2^32 - 1");
    EXPECT_ERROR(tsr_subdivide_curve(line, 4, 2, 0, TSR_CURVE_BSPLINE, 0.0, 1, out, 6, &n_out),
                 TSR_ERROR_INVALID_ARGUMENT, "capacity 6");
    EXPECT_ERROR(tsr_curve_bspline_limit(line, 2, 2, 1, out), TSR_ERROR_INVALID_ARGUMENT, "at least 3");
    EXPECT(n_out == 12345);
    for (i = 0; i < 64 && out[i] == -7.0; ++i) {
    }
    EXPECT(i == 64);

    /* Curves: the count query, then the values. Open 4 points -> 7 -> 13. */
    EXPECT_OK(tsr_subdivide_curve(line, 4, 2, 0, TSR_CURVE_FOUR_POINT, TSR_FOUR_POINT_TENSION, 2, NULL, 0, &n_out));
    EXPECT(n_out == 13);
    EXPECT_OK(tsr_subdivide_curve(line, 4, 2, 0, TSR_CURVE_FOUR_POINT, TSR_FOUR_POINT_TENSION, 1, out, 32, &n_out));
    /* End rule (5 p0 + 15 p1 - 5 p2 + p3)/16 and the interior (-1, 9, 9, -1)/16. */
    EXPECT(n_out == 7 && out[2] == (5.0 + 30.0 - 20.0 + 8.0) / 16.0 && out[3] == 0.0 &&
           out[6] == (-1.0 + 18.0 + 36.0 - 8.0) / 16.0 && out[12] == 8.0);
    EXPECT_OK(tsr_subdivide_curve(line, 4, 2, 1, TSR_CURVE_BSPLINE, 0.0, 1, out, 32, &n_out));
    /* Closed B-spline: (p3 + 6 p0 + p1)/8, then the midpoint. */
    EXPECT(n_out == 8 && out[0] == (8.0 + 6.0 + 2.0) / 8.0 && out[2] == 1.5);
    EXPECT_OK(tsr_curve_bspline_limit(line, 4, 2, 0, out));
    EXPECT(out[0] == 1.0 && out[2] == (1.0 + 8.0 + 4.0) / 6.0 && out[6] == 8.0);

    /* Butterfly: NULL arguments. */
    EXPECT_ERROR(tsr_subdivide_butterfly(NULL, 3, tri, 1, 1, &mesh), TSR_ERROR_NULL_ARGUMENT, "positions");
    EXPECT_ERROR(tsr_subdivide_butterfly(tri_p, 3, NULL, 1, 1, &mesh), TSR_ERROR_NULL_ARGUMENT, "triangles");
    EXPECT_ERROR(tsr_subdivide_butterfly(tri_p, 3, tri, 1, 1, NULL), TSR_ERROR_NULL_ARGUMENT, "out");

    /* Butterfly: bad meshes. */
    EXPECT_ERROR(tsr_subdivide_butterfly(tri_p, 3, out_of_range, 1, 1, &mesh), TSR_ERROR_INVALID_ARGUMENT,
                 "vertex 7");
    for (i = 0; i < 12; ++i) {
        bad_p[i] = tri_p[i];
    }
    bad_p[4] = INFINITY;
    EXPECT_ERROR(tsr_subdivide_butterfly(bad_p, 3, tri, 1, 1, &mesh), TSR_ERROR_INVALID_ARGUMENT,
                 "non-finite");
    EXPECT_ERROR(tsr_subdivide_butterfly(tri_p, 4, three_on_edge, 3, 1, &mesh), TSR_ERROR_INVALID_ARGUMENT,
                 "three faces");
    EXPECT_ERROR(tsr_subdivide_butterfly(tri_p, 4, same_way, 2, 1, &mesh), TSR_ERROR_INVALID_ARGUMENT,
                 "consistently oriented");
    EXPECT_ERROR(tsr_subdivide_butterfly(bow_p, 5, bow, 2, 1, &mesh), TSR_ERROR_INVALID_ARGUMENT,
                 "vertex 0 is non-manifold");
    EXPECT_ERROR(tsr_subdivide_butterfly(tri_p, 3, pillow, 2, 1, &mesh), TSR_ERROR_INVALID_ARGUMENT,
                 "valence 2");
    EXPECT_ERROR(tsr_subdivide_butterfly(tri_p, 3, tri, 1, 16, &mesh), TSR_ERROR_INVALID_ARGUMENT, "32-bit");
    EXPECT(mesh == SENTINEL);

    /* Success: one triangle, two levels: 3 + 3 = 6, then 6 + 9 = 15 vertices;
     * 16 triangles. The first new vertex (edge (2, 0)) is (9 (p2 + p0) - 2 p1)/16. */
    EXPECT_OK(tsr_subdivide_butterfly(tri_p, 3, tri, 1, 2, &mesh));
    EXPECT(tsr_surface_counts(mesh, &nv, &nf, NULL) == TSR_OK && nv == 15 && nf == 16);
    EXPECT(tsr_surface_arrays(mesh, &pos, NULL, NULL, NULL) == TSR_OK && pos[9] == -2.0 && pos[10] == 9.0 &&
           pos[11] == 0.0);
    tsr_surface_free(mesh);

    /* Progress: one call per level, the last at 1; a callback returning 0
     * cancels and nothing is written; NULL options and a struct from before
     * the progress fields (struct_size 12) work without progress. */
    {
        tsr_subdiv_options options = tsr_subdiv_options_default();
        int calls = 0;
        options.progress = record;
        EXPECT_OK(tsr_subdivide_butterfly_ex(tri_p, 3, tri, 1, 2, &options, &mesh));
        EXPECT(n_seen == 2 && seen[0] == 0.5 && seen[1] == 1.0);
        tsr_surface_free(mesh);
        mesh = SENTINEL;
        options.progress = cancel;
        options.progress_user = &calls;
        EXPECT_ERROR(tsr_subdivide_butterfly_ex(tri_p, 3, tri, 1, 2, &options, &mesh), TSR_ERROR_CANCELLED,
                     "cancelled");
        EXPECT(calls == 1 && mesh == SENTINEL);
        options.struct_size = 12;
        EXPECT_OK(tsr_subdivide_butterfly_ex(tri_p, 3, tri, 1, 2, &options, &mesh));
        EXPECT(calls == 1);
        tsr_surface_free(mesh);
        EXPECT_OK(tsr_subdivide_butterfly_ex(tri_p, 3, tri, 1, 2, NULL, &mesh));
        tsr_surface_free(mesh);
    }

    printf("%d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}
