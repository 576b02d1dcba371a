/*
 * subdiv_error_paths: every documented failure of tsr_subdivide_catmark and
 * the refiner functions gives its exact status and a fresh message naming the
 * fault and leaves *out untouched -- faces with fewer than 3 vertices
 * (a face listing a vertex twice is refined, as OpenSubdiv does), indices
 * out of range, decreasing offsets, creases that are not
 * edges, negative or NaN sharpness, corners and holes out of range, bad
 * options, non-finite positions, levels whose output would overflow 32-bit
 * indices (refused before allocating) -- and the successful calls give the
 * counts Catmull-Clark implies; the same for tsr_subdivide_loop and
 * tsr_subdiv_refine_loop, which also refuse faces that are not triangles and
 * bad loop_weights. Plain C11.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include <tessera.h>

#include "expect.h"

#define SENTINEL ((tsr_surface *)(uintptr_t)0x5e47)

/* Progress callbacks: one records the fractions it sees, one cancels. */
static double seen[8];
static int n_seen = 0;
static int32_t record(void *user, double fraction)
{
    (void)user;
    if (n_seen < 8) {
        seen[n_seen] = fraction;
    }
    ++n_seen;
    return 1;
}
static int32_t cancel(void *user, double fraction)
{
    (void)fraction;
    ++*(int *)user;
    return 0;
}
#define REFINER_SENTINEL ((tsr_subdiv_refiner *)(uintptr_t)0x5e48)

int main(void)
{
    /* The cube [0, 1]^3: vertex x + 2y + 4z. */
    double p[24];
    const size_t offsets[7] = {0, 4, 8, 12, 16, 20, 24};
    const uint32_t cube[24] = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
    uint32_t bad[24];
    const size_t decreasing[7] = {0, 4, 8, 6, 16, 20, 24};
    const size_t two_gon[2] = {0, 2};
    uint32_t pair[2] = {0, 7};
    float sharp = 1.0f;
    uint32_t vertex = 9, face = 6;
    tsr_subdiv_tags tags = {0};
    tsr_subdiv_options options = tsr_subdiv_options_default();
    tsr_surface *out = SENTINEL;
    tsr_subdiv_refiner *refiner = REFINER_SENTINEL;
    size_t i, nv = 0, nf = 0;
    double values[8], refined[98];

    for (i = 0; i < 8; ++i) {
        p[3 * i] = (double)(i & 1);
        p[3 * i + 1] = (double)(i >> 1 & 1);
        p[3 * i + 2] = (double)(i >> 2 & 1);
        values[i] = (double)i;
    }

    /* NULL arguments. */
    EXPECT_ERROR(tsr_subdivide_catmark(NULL, 8, offsets, 6, cube, NULL, NULL, 1, &out), TSR_ERROR_NULL_ARGUMENT,
                 "positions");
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, NULL, 6, cube, NULL, NULL, 1, &out), TSR_ERROR_NULL_ARGUMENT,
                 "offsets");
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, NULL, NULL, NULL, 1, &out), TSR_ERROR_NULL_ARGUMENT,
                 "indices");
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, NULL, NULL, 1, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    tags.n_creases = 1;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, &tags, NULL, 1, &out), TSR_ERROR_NULL_ARGUMENT,
                 "crease_vertices");
    tags.n_creases = 0;
    EXPECT(out == SENTINEL);

    /* Bad faces. */
    for (i = 0; i < 24; ++i) {
        bad[i] = cube[i];
    }
    bad[5] = 8;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, bad, NULL, NULL, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "vertex 8");
    /* A face that lists a vertex twice (4 4 7 6) is refined as OpenSubdiv
     * refines it, not refused: the step 4-4 is an edge of its own and 4-7 a
     * new one, so level 1 has 8 + 6 + 14 vertices and 24 quads. */
    bad[5] = 4;
    EXPECT(tsr_subdivide_catmark(p, 8, offsets, 6, bad, NULL, NULL, 1, &out) == TSR_OK);
    EXPECT(tsr_surface_counts(out, &nv, &nf, NULL) == TSR_OK && nv == 28 && nf == 24);
    tsr_surface_free(out);
    out = SENTINEL;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, two_gon, 1, cube, NULL, NULL, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "fewer than 3");
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, decreasing, 6, cube, NULL, NULL, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "offsets");

    /* Bad tags. */
    tags.n_creases = 1;
    tags.crease_vertices = pair;
    tags.crease_sharpness = &sharp;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, &tags, NULL, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "not an edge");
    pair[1] = 2;
    sharp = -1.0f;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, &tags, NULL, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "sharpness");
    sharp = NAN;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, &tags, NULL, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "sharpness");
    sharp = 2.5f;
    tags.n_corners = 1;
    tags.corner_vertices = &vertex;
    tags.corner_sharpness = &sharp;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, &tags, NULL, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "corner 9");
    vertex = 6;
    tags.n_holes = 1;
    tags.holes = &face;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, &tags, NULL, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "hole 6");
    face = 1;

    /* Bad options, positions and levels. */
    options.boundary = 5;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, NULL, &options, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "boundary");
    options = tsr_subdiv_options_default();
    options.triangles = 2;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, NULL, &options, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "triangles");
    options = tsr_subdiv_options_default();
    options.struct_size = 2;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, NULL, &options, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "struct_size");
    options = tsr_subdiv_options_default();
    p[4] = NAN;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, NULL, NULL, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "not finite");
    p[4] = 0.0;
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, NULL, NULL, 16, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "2^32");
    EXPECT_ERROR(tsr_subdiv_refine_catmark(8, offsets, 6, cube, NULL, NULL, 20, &refiner), TSR_ERROR_INVALID_ARGUMENT,
                 "2^32");
    /* A mesh with no faces refines to itself: more than 15 levels are refused
     * rather than repeated (a million levels once took minutes). */
    EXPECT_ERROR(tsr_subdivide_catmark(p, 1, offsets, 0, cube, NULL, NULL, 1000000, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "at most 15 levels");
    EXPECT_ERROR(tsr_subdivide_butterfly(p, 1, cube, 0, UINT32_MAX, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "at most 15 levels");

    /* Progress: one call per level, the last at 1; a callback returning 0
     * cancels and nothing is written. A struct from before the progress
     * fields (struct_size 20) still works, without progress. */
    {
        const size_t t_offsets_for_progress[5] = {0, 3, 6, 9, 12};
        const uint32_t tet_for_progress[12] = {0, 3, 5, 0, 6, 3, 0, 5, 6, 3, 6, 5};
        int calls = 0;
        options = tsr_subdiv_options_default();
        options.progress = record;
        EXPECT_OK(tsr_subdivide_catmark(p, 8, offsets, 6, cube, NULL, &options, 3, &out));
        EXPECT(n_seen == 3 && seen[0] > 0.3 && seen[0] < 0.34 && seen[2] == 1.0);
        tsr_surface_free(out);
        out = SENTINEL;
        options.progress = cancel;
        options.progress_user = &calls;
        EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, NULL, &options, 3, &out),
                     TSR_ERROR_CANCELLED, "cancelled");
        EXPECT_ERROR(tsr_subdiv_refine_loop(8, t_offsets_for_progress, 4, tet_for_progress, NULL, &options, 2,
                                            &refiner),
                     TSR_ERROR_CANCELLED, "cancelled");
        EXPECT(calls == 2 && out == SENTINEL && refiner == REFINER_SENTINEL);
        options.struct_size = 20;
        EXPECT_OK(tsr_subdivide_catmark(p, 8, offsets, 6, cube, NULL, &options, 1, &out));
        EXPECT(calls == 2);
        tsr_surface_free(out);
        out = SENTINEL;
        options = tsr_subdiv_options_default();
    }
    EXPECT(out == SENTINEL && refiner == REFINER_SENTINEL);

    /* Success: the creased, cornered, holed cube at level 2 has 98 vertices
     * and 96 faces, 16 of them (the hole's) left out of the surface. */
    EXPECT(tsr_subdivide_catmark(p, 8, offsets, 6, cube, &tags, NULL, 2, &out) == TSR_OK);
    EXPECT(tsr_surface_counts(out, &nv, &nf, NULL) == TSR_OK && nv == 98 && nf == 80);
    tsr_surface_free(out);
    EXPECT(tsr_subdiv_refine_catmark(8, offsets, 6, cube, &tags, NULL, 2, &refiner) == TSR_OK);
    EXPECT(tsr_subdiv_level_counts(refiner, 2, &nv, &nf) == TSR_OK && nv == 98 && nf == 96);
    EXPECT_ERROR(tsr_subdiv_level_counts(refiner, 3, &nv, &nf), TSR_ERROR_INVALID_ARGUMENT, "level 3");
    EXPECT_ERROR(tsr_subdiv_interpolate(refiner, values, 0, refined), TSR_ERROR_INVALID_ARGUMENT, "components");
    EXPECT_ERROR(tsr_subdiv_interpolate(refiner, NULL, 1, refined), TSR_ERROR_NULL_ARGUMENT, "base");
    EXPECT(tsr_subdiv_interpolate(refiner, values, 1, refined) == TSR_OK);
    /* Base vertices keep their numbers; every value stays within the base
     * range (convex weights on the closed cube). */
    for (i = 0; i < 98; ++i) {
        if (!(refined[i] >= 0.0 && refined[i] <= 7.0)) {
            break;
        }
    }
    EXPECT(i == 98);
    tsr_subdiv_refiner_free(refiner);
    tsr_subdiv_refiner_free(NULL);

    /* Loop: a tetrahedron (the cube's vertices 0, 3, 5, 6). */
    {
        const size_t t_offsets[5] = {0, 3, 6, 9, 12};
        const uint32_t tet[12] = {0, 3, 5, 0, 6, 3, 0, 5, 6, 3, 6, 5};
        const uint32_t hole = 0;
        double limit[3 * 34], t1[3 * 34], t2[3 * 34];
        tsr_subdiv_tags loop_tags = {0};

        out = SENTINEL;
        refiner = REFINER_SENTINEL;

        EXPECT_ERROR(tsr_subdivide_loop(p, 8, offsets, 6, cube, NULL, NULL, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                     "triangles");
        EXPECT_ERROR(tsr_subdiv_refine_loop(8, offsets, 6, cube, NULL, NULL, 1, &refiner),
                     TSR_ERROR_INVALID_ARGUMENT, "triangles");
        EXPECT_ERROR(tsr_subdivide_loop(NULL, 8, t_offsets, 4, tet, NULL, NULL, 1, &out), TSR_ERROR_NULL_ARGUMENT,
                     "positions");
        EXPECT_ERROR(tsr_subdiv_refine_loop(8, t_offsets, 4, tet, NULL, NULL, 1, NULL), TSR_ERROR_NULL_ARGUMENT,
                     "out");
        options = tsr_subdiv_options_default();
        options.loop_weights = 2;
        EXPECT_ERROR(tsr_subdivide_loop(p, 8, t_offsets, 4, tet, NULL, &options, 1, &out),
                     TSR_ERROR_INVALID_ARGUMENT, "loop_weights");
        options = tsr_subdiv_options_default();
        options.creasing = 3;
        EXPECT_ERROR(tsr_subdiv_refine_loop(8, t_offsets, 4, tet, NULL, &options, 1, &refiner),
                     TSR_ERROR_INVALID_ARGUMENT, "creasing");
        options = tsr_subdiv_options_default();
        pair[0] = 0;
        pair[1] = 1;
        loop_tags.n_creases = 1;
        loop_tags.crease_vertices = pair;
        loop_tags.crease_sharpness = &sharp;
        EXPECT_ERROR(tsr_subdivide_loop(p, 8, t_offsets, 4, tet, &loop_tags, NULL, 1, &out),
                     TSR_ERROR_INVALID_ARGUMENT, "not an edge");
        p[0] = INFINITY;
        EXPECT_ERROR(tsr_subdivide_loop(p, 8, t_offsets, 4, tet, NULL, NULL, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                     "not finite");
        p[0] = 0.0;
        EXPECT_ERROR(tsr_subdivide_loop(p, 8, t_offsets, 4, tet, NULL, NULL, 15, &out), TSR_ERROR_INVALID_ARGUMENT,
                     "2^32");
        EXPECT_ERROR(tsr_subdiv_refine_loop(8, t_offsets, 4, tet, NULL, NULL, 16, &refiner),
                     TSR_ERROR_INVALID_ARGUMENT, "2^32");
        EXPECT(out == SENTINEL && refiner == REFINER_SENTINEL);

        /* Success: level 2 has 8 + 6 + 24 = 38 vertices (the 4 cube vertices
         * the tetrahedron does not use are kept) and 64 faces, 16 of them the
         * hole's. */
        options.triangles = 7; /* ignored by Loop */
        loop_tags.n_creases = 0;
        loop_tags.n_holes = 1;
        loop_tags.holes = &hole;
        EXPECT(tsr_subdivide_loop(p, 8, t_offsets, 4, tet, &loop_tags, &options, 2, &out) == TSR_OK);
        EXPECT(tsr_surface_counts(out, &nv, &nf, NULL) == TSR_OK && nv == 38 && nf == 48);
        tsr_surface_free(out);
        out = SENTINEL;
        EXPECT(tsr_subdiv_refine_loop(8, t_offsets, 4, tet, &loop_tags, NULL, 1, &refiner) == TSR_OK);
        EXPECT(tsr_subdiv_level_counts(refiner, 1, &nv, &nf) == TSR_OK && nv == 14 && nf == 16);
        EXPECT_ERROR(tsr_subdiv_level_counts(refiner, 2, &nv, &nf), TSR_ERROR_INVALID_ARGUMENT, "level 2");
        EXPECT(tsr_subdiv_interpolate(refiner, values, 1, refined) == TSR_OK);
        EXPECT(tsr_subdiv_limit(refiner, 1, p, 3, limit, t1, t2) == TSR_OK);
        tsr_subdiv_refiner_free(refiner);
        refiner = REFINER_SENTINEL;
    }

    printf("%d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}
