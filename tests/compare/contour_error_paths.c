/*
 * contour_error_paths: every documented failure of the slice-contour C ABI
 * (tsr_slice_contours, tsr_grid_slices, tsr_polygon_stack_*) gives its exact
 * status, a fresh non-empty message naming the fault, and leaves every
 * out-argument untouched (pre-set to a sentinel, compared afterwards); then
 * a save/load round trip through the C ABI is exact. Plain C11.
 *
 *   contour_error_paths <scratch directory>
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tessera.h>

#include "expect.h"
#include "progress_callbacks.h"

#define SENTINEL_STACK ((tsr_polygon_stack *)(uintptr_t)0x5e47)
#define SENTINEL_U32 0xA5A5A5A5u
#define SENTINEL_SIZE ((size_t)123456789)
#define SENTINEL_F64 (-777.25)

static const char *dir = ".";

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (f == NULL) {
        printf("cannot write %s\n", path);
        exit(1);
    }
    fputs(text, f);
    fclose(f);
}

static void contouring(const tsr_grid *g)
{
    tsr_polygon_stack *out = SENTINEL_STACK;
    printf("\n-- tsr_slice_contours, tsr_grid_slices\n");
    EXPECT_ERROR(tsr_slice_contours(NULL, 2, 0, 0.5, &out), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_ERROR(tsr_slice_contours(g, 2, 0, 0.5, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_slice_contours(g, 3, 0, 0.5, &out), TSR_ERROR_INVALID_ARGUMENT, "axis 3");
    EXPECT_ERROR(tsr_slice_contours(g, 0xFFFFFFFFu, 0, 0.5, &out), TSR_ERROR_INVALID_ARGUMENT, "axis");
    EXPECT_ERROR(tsr_slice_contours(g, 1, 9, 0.5, &out), TSR_ERROR_INVALID_ARGUMENT, "slice index 9");
    EXPECT_ERROR(tsr_slice_contours(g, 1, SIZE_MAX, 0.5, &out), TSR_ERROR_INVALID_ARGUMENT, "out of range");
    EXPECT_ERROR(tsr_slice_contours(g, 2, 0, NAN, &out), TSR_ERROR_INVALID_ARGUMENT, "not finite");
    EXPECT_ERROR(tsr_slice_contours(g, 2, 0, INFINITY, &out), TSR_ERROR_INVALID_ARGUMENT, "not finite");
    EXPECT_ERROR(tsr_grid_slices(NULL, 2, 0.5, &out), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_ERROR(tsr_grid_slices(g, 2, 0.5, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_grid_slices(g, 7, 0.5, &out), TSR_ERROR_INVALID_ARGUMENT, "axis 7");
    EXPECT_ERROR(tsr_grid_slices(g, 0, -INFINITY, &out), TSR_ERROR_INVALID_ARGUMENT, "not finite");
    EXPECT(out == SENTINEL_STACK);

    /* An iso-value outside the range: every slice, no contours (not an error). */
    {
        tsr_polygon_stack *s = NULL;
        size_t ns = SENTINEL_SIZE, nc = SENTINEL_SIZE, no = SENTINEL_SIZE, np = SENTINEL_SIZE;
        EXPECT_OK(tsr_grid_slices(g, 0, 5.0, &s));
        EXPECT_OK(tsr_polygon_stack_counts(s, &ns, &nc, &no, &np));
        EXPECT(ns == 9 && nc == 0 && no == 0 && np == 0);
        tsr_polygon_stack_free(s);
    }
}

static void accessors(const tsr_grid *g)
{
    tsr_polygon_stack *s = NULL;
    uint32_t axis = SENTINEL_U32, closed = SENTINEL_U32;
    size_t n = SENTINEL_SIZE, np = SENTINEL_SIZE;
    double pos = SENTINEL_F64;
    const double *pts = (const double *)(uintptr_t)0x10;
    printf("\n-- accessors\n");
    EXPECT_OK(tsr_slice_contours(g, 1, 4, 0.5, &s));
    EXPECT_ERROR(tsr_polygon_stack_axis(NULL, &axis), TSR_ERROR_NULL_ARGUMENT, "stack");
    EXPECT_ERROR(tsr_polygon_stack_axis(s, NULL), TSR_ERROR_NULL_ARGUMENT, "axis");
    EXPECT_ERROR(tsr_polygon_stack_counts(NULL, &n, NULL, NULL, NULL), TSR_ERROR_NULL_ARGUMENT, "stack");
    EXPECT_ERROR(tsr_polygon_stack_slice(NULL, 0, &pos, &n), TSR_ERROR_NULL_ARGUMENT, "stack");
    EXPECT_ERROR(tsr_polygon_stack_slice(s, 1, &pos, &n), TSR_ERROR_INVALID_ARGUMENT, "slice 1");
    EXPECT_ERROR(tsr_polygon_stack_contour(NULL, 0, 0, &closed, &np, &pts), TSR_ERROR_NULL_ARGUMENT, "stack");
    EXPECT_ERROR(tsr_polygon_stack_contour(s, 1, 0, &closed, &np, &pts), TSR_ERROR_INVALID_ARGUMENT, "slice 1");
    EXPECT_ERROR(tsr_polygon_stack_contour(s, 0, 99, &closed, &np, &pts), TSR_ERROR_INVALID_ARGUMENT,
                 "contour 99");
    EXPECT(axis == SENTINEL_U32 && n == SENTINEL_SIZE && pos == SENTINEL_F64 && closed == SENTINEL_U32 &&
           np == SENTINEL_SIZE && pts == (const double *)(uintptr_t)0x10);

    EXPECT_OK(tsr_polygon_stack_axis(s, &axis));
    EXPECT(axis == 1);
    EXPECT_OK(tsr_polygon_stack_counts(s, &n, NULL, NULL, NULL));
    EXPECT(n == 1);
    EXPECT_OK(tsr_polygon_stack_slice(s, 0, &pos, &n));
    EXPECT(pos == 0.0 && n >= 1); /* slice 4 of 9 on [-1, 1] is y = 0 */
    EXPECT_OK(tsr_polygon_stack_contour(s, 0, 0, &closed, &np, &pts));
    EXPECT((closed == 0 && np >= 2) || (closed == 1 && np >= 3));
    EXPECT(pts != NULL && isfinite(pts[0]) && isfinite(pts[2 * np - 1]));
    EXPECT_OK(tsr_polygon_stack_contour(s, 0, 0, NULL, NULL, NULL));
    tsr_polygon_stack_free(s);
    tsr_polygon_stack_free(NULL); /* harmless */
}

static int same_stack(const tsr_polygon_stack *a, const tsr_polygon_stack *b)
{
    size_t na = 0, nb = 0, s, c;
    uint32_t aa = 0, ab = 1;
    if (tsr_polygon_stack_axis(a, &aa) || tsr_polygon_stack_axis(b, &ab) || aa != ab) return 0;
    if (tsr_polygon_stack_counts(a, &na, NULL, NULL, NULL) || tsr_polygon_stack_counts(b, &nb, NULL, NULL, NULL) ||
        na != nb)
        return 0;
    for (s = 0; s < na; ++s) {
        double pa = 0, pb = 1;
        size_t ca = 0, cb = 1;
        tsr_polygon_stack_slice(a, s, &pa, &ca);
        tsr_polygon_stack_slice(b, s, &pb, &cb);
        if (pa != pb || ca != cb) return 0;
        for (c = 0; c < ca; ++c) {
            uint32_t ka = 0, kb = 2;
            size_t ma = 0, mb = 1;
            const double *xa = NULL, *xb = NULL;
            tsr_polygon_stack_contour(a, s, c, &ka, &ma, &xa);
            tsr_polygon_stack_contour(b, s, c, &kb, &mb, &xb);
            if (ka != kb || ma != mb || memcmp(xa, xb, 2 * ma * sizeof(double)) != 0) return 0;
        }
    }
    return 1;
}

static void files(const tsr_grid *g)
{
    char path[1024];
    tsr_polygon_stack *out = SENTINEL_STACK, *s = NULL;
    printf("\n-- tsr_polygon_stack_save, tsr_polygon_stack_load\n");
    EXPECT_OK(tsr_grid_slices(g, 2, 0.5, &s));
    snprintf(path, sizeof path, "%s/stack.txt", dir);
    EXPECT_ERROR(tsr_polygon_stack_save(NULL, path), TSR_ERROR_NULL_ARGUMENT, "stack");
    EXPECT_ERROR(tsr_polygon_stack_save(s, NULL), TSR_ERROR_NULL_ARGUMENT, "path");
    EXPECT_ERROR(tsr_polygon_stack_save(s, ""), TSR_ERROR_INVALID_ARGUMENT, "empty path");
    EXPECT_ERROR(tsr_polygon_stack_save(s, "/nonexistent-dir/x.txt"), TSR_ERROR_IO, "nonexistent-dir");
    EXPECT_OK(tsr_polygon_stack_save(s, path));
    {
        tsr_polygon_stack *back = NULL;
        EXPECT_OK(tsr_polygon_stack_load(path, &back));
        EXPECT(same_stack(s, back));
        tsr_polygon_stack_free(back);
    }
    EXPECT_ERROR(tsr_polygon_stack_load(NULL, &out), TSR_ERROR_NULL_ARGUMENT, "path");
    EXPECT_ERROR(tsr_polygon_stack_load(path, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    snprintf(path, sizeof path, "%s/missing.txt", dir);
    EXPECT_ERROR(tsr_polygon_stack_load(path, &out), TSR_ERROR_IO, "missing.txt");
    snprintf(path, sizeof path, "%s/bad.txt", dir);
    write_file(path, "tessera-polygon-stack 1\naxis z\nslices 1\nslice 0 1\ncontour open 2\n0 1\n2 x\n");
    EXPECT_ERROR(tsr_polygon_stack_load(path, &out), TSR_ERROR_PARSE, "line 7");
    write_file(path, "tessera-polygon-stack 1\naxis q\n");
    EXPECT_ERROR(tsr_polygon_stack_load(path, &out), TSR_ERROR_PARSE, "line 2: axis is 'q'");
    write_file(path, "tessera-polygon-stack 1\naxis z\nslices 2\nslice 0 0\n");
    EXPECT_ERROR(tsr_polygon_stack_load(path, &out), TSR_ERROR_PARSE, "line 5: the file ends");
    write_file(path, "PLY\n");
    EXPECT_ERROR(tsr_polygon_stack_load(path, &out), TSR_ERROR_PARSE, "bad.txt: line 1");
    EXPECT(out == SENTINEL_STACK);
    tsr_polygon_stack_free(s);
}

/* tsr_grid_slices_ex: one unit per slice, reported up to 1; a callback
 * returning 0 cancels with *out untouched; NULL options are the defaults. */
static void progress(const tsr_grid *g)
{
    tsr_slice_options o = tsr_slice_options_default();
    tsr_polygon_stack *out = SENTINEL_STACK, *s = NULL, *plain = NULL;
    double last = -1.0;
    int calls = 0;
    printf("\n-- tsr_grid_slices_ex: progress and cancellation\n");
    EXPECT(o.struct_size == sizeof o && o.progress == NULL && o.progress_user == NULL);
    o.progress = keep_going;
    o.progress_user = &last;
    EXPECT_OK(tsr_grid_slices_ex(g, 2, 0.5, &o, &s));
    EXPECT(s != NULL && last == 1.0 && increasing);
    EXPECT_OK(tsr_grid_slices(g, 2, 0.5, &plain));
    EXPECT(same_stack(s, plain));
    tsr_polygon_stack_free(s);
    EXPECT_OK(tsr_grid_slices_ex(g, 2, 0.5, NULL, &s));
    EXPECT(same_stack(s, plain));
    tsr_polygon_stack_free(s);
    tsr_polygon_stack_free(plain);
    o.progress = cancel_at_third;
    o.progress_user = &calls;
    EXPECT_ERROR(tsr_grid_slices_ex(g, 2, 0.5, &o, &out), TSR_ERROR_CANCELLED, "cancelled");
    EXPECT(calls == 3 && out == SENTINEL_STACK);
    o.struct_size = 4;
    EXPECT_ERROR(tsr_grid_slices_ex(g, 2, 0.5, &o, &out), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    EXPECT_ERROR(tsr_grid_slices_ex(NULL, 2, 0.5, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT(calls == 3 && out == SENTINEL_STACK);
}

/* tsr_polygon_stack_from_label, tsr_tile and tsr_tile_check: a label cube
   of 4³ samples in an 8³ u8 volume tiles into a closed box, a label that
   forks (one bar below, two above) into a closed branching solid; bad
   arguments and open contours give a status, and *out stays untouched. */
static void tiling(const tsr_grid *ml)
{
    unsigned char labels[512] = {0};
    for (int k = 2; k < 6; k++)
        for (int j = 2; j < 6; j++)
            for (int i = 2; i < 6; i++) labels[i + 8 * (j + 8 * k)] = 9;
    const size_t dims[3] = {8, 8, 8};
    const double origin[3] = {0, 0, 0}, spacing[3] = {1, 1, 1};
    tsr_grid *g = NULL;
    tsr_polygon_stack *stack = SENTINEL_STACK;
    tsr_surface *surface = NULL, *kept = (tsr_surface *)0x10;
    printf("\n-- tsr_polygon_stack_from_label, tsr_tile\n");
    EXPECT_OK(tsr_grid_create(dims, origin, spacing, TSR_SCALAR_U8, labels, 512, &g));
    EXPECT_ERROR(tsr_polygon_stack_from_label(NULL, 9, 2, 1, &stack), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_ERROR(tsr_polygon_stack_from_label(g, 9, 2, 1, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_polygon_stack_from_label(g, 4, 2, 1, &stack), TSR_ERROR_INVALID_ARGUMENT, "absent");
    EXPECT_ERROR(tsr_polygon_stack_from_label(g, 9.5, 2, 1, &stack), TSR_ERROR_INVALID_ARGUMENT, "integer");
    EXPECT_ERROR(tsr_polygon_stack_from_label(g, 9, 2, 0, &stack), TSR_ERROR_INVALID_ARGUMENT, "every");
    EXPECT_ERROR(tsr_polygon_stack_from_label(g, 9, 3, 1, &stack), TSR_ERROR_INVALID_ARGUMENT, "axis");
    EXPECT(stack == SENTINEL_STACK);
    EXPECT_OK(tsr_polygon_stack_from_label(g, 9, 2, 1, &stack));
    tsr_tile_options o = tsr_tile_options_default();
    EXPECT(o.struct_size == sizeof o && o.orientation == TSR_TILE_ORIENTATION_CHECKED);
    EXPECT_ERROR(tsr_tile(NULL, NULL, &kept), TSR_ERROR_NULL_ARGUMENT, "stack");
    EXPECT_ERROR(tsr_tile(stack, NULL, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    o.orientation = 5;
    EXPECT_ERROR(tsr_tile(stack, &o, &kept), TSR_ERROR_INVALID_ARGUMENT, "orientation");
    o = tsr_tile_options_default();
    o.struct_size = 4;
    EXPECT_ERROR(tsr_tile(stack, &o, &kept), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    o = tsr_tile_options_default();
    EXPECT(o.end_roof == 0.0);
    o.end_roof = -1;
    EXPECT_ERROR(tsr_tile(stack, &o, &kept), TSR_ERROR_INVALID_ARGUMENT, "end_roof");
    o.end_roof = NAN;
    EXPECT_ERROR(tsr_tile(stack, &o, &kept), TSR_ERROR_INVALID_ARGUMENT, "end_roof");
    o = tsr_tile_options_default();
    int calls = 0;
    o.progress = cancel_at_first;
    o.progress_user = &calls;
    EXPECT_ERROR(tsr_tile(stack, &o, &kept), TSR_ERROR_CANCELLED, "");
    EXPECT(kept == (tsr_surface *)0x10 && calls == 1);
    EXPECT_OK(tsr_tile(stack, NULL, &surface));
    tsr_topology t;
    double volume = 0;
    EXPECT_OK(tsr_surface_topology(surface, &t));
    EXPECT_OK(tsr_surface_volume(surface, &volume));
    EXPECT(t.closed && t.oriented && t.euler_characteristic == 2);
    /* The contours run half-way to the unlabelled samples with the corners
       cut: 4 x 4 squares less 4 corner triangles of 1/8, the same on the 4
       slices, so the tiles are a prism of height 3: 3 * 15.5. */
    EXPECT(fabs(volume - 46.5) < 1e-12);
    tsr_tile_checks c;
    memset(&c, 0xff, sizeof c);
    tsr_tile_checks unchanged = c;
    EXPECT_ERROR(tsr_tile_check(NULL, stack, TSR_TILE_ORIENTATION_CHECKED, &c), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_tile_check(surface, NULL, TSR_TILE_ORIENTATION_CHECKED, &c), TSR_ERROR_NULL_ARGUMENT, "stack");
    EXPECT_ERROR(tsr_tile_check(surface, stack, TSR_TILE_ORIENTATION_CHECKED, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_tile_check(surface, stack, 9, &c), TSR_ERROR_INVALID_ARGUMENT, "orientation");
    EXPECT(memcmp(&c, &unchanged, sizeof c) == 0);
    EXPECT_OK(tsr_tile_check(surface, stack, TSR_TILE_ORIENTATION_CHECKED, &c));
    EXPECT(c.passed == 1 && c.closed == 1 && c.oriented == 1 && c.self_intersections == 0);
    EXPECT(c.missing_contour_edges == 0 && c.crossing_triangles == 0 && c.euler_characteristic == 2);
    EXPECT(fabs(c.volume - 46.5) < 1e-12);

    /* tsr_tile_tets and tsr_tile_tet_check: the prism filled, bounded by the
       surface itself; a surface that is not the stack's tiling is refused. */
    tsr_tetmesh *tets = (tsr_tetmesh *)0x10;
    EXPECT_ERROR(tsr_tile_tets(NULL, surface, NULL, &tets), TSR_ERROR_NULL_ARGUMENT, "stack");
    EXPECT_ERROR(tsr_tile_tets(stack, NULL, NULL, &tets), TSR_ERROR_NULL_ARGUMENT, "surface");
    EXPECT_ERROR(tsr_tile_tets(stack, surface, NULL, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    calls = 0;
    EXPECT_ERROR(tsr_tile_tets(stack, surface, &o, &tets), TSR_ERROR_CANCELLED, "");
    EXPECT(tets == (tsr_tetmesh *)0x10 && calls == 1);
    const double box[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    const uint32_t quads[24] = {0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7};
    const size_t quad_offsets[7] = {0, 4, 8, 12, 16, 20, 24};
    tsr_surface *cube = NULL;
    EXPECT_OK(tsr_surface_create(box, 8, quad_offsets, quads, 6, &cube));
    EXPECT_ERROR(tsr_tile_tets(stack, cube, NULL, &tets), TSR_ERROR_INVALID_ARGUMENT, "not the tiling");
    EXPECT(tets == (tsr_tetmesh *)0x10);
    tsr_surface_free(cube);
    EXPECT_OK(tsr_tile_tets(stack, surface, NULL, &tets));
    tsr_tile_tet_checks tc;
    memset(&tc, 0xff, sizeof tc);
    tsr_tile_tet_checks tc_unchanged = tc;
    EXPECT_ERROR(tsr_tile_tet_check(NULL, tets, &tc), TSR_ERROR_NULL_ARGUMENT, "surface");
    EXPECT_ERROR(tsr_tile_tet_check(surface, NULL, &tc), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_tile_tet_check(surface, tets, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT(memcmp(&tc, &tc_unchanged, sizeof tc) == 0);
    EXPECT_OK(tsr_tile_tet_check(surface, tets, &tc));
    EXPECT(tc.passed == 1 && tc.inverted == 0 && tc.boundary_is_surface == 1);
    EXPECT(fabs(tc.volume - 46.5) < 1e-9 && tc.vertices == c.vertices + tc.steiner_points);
    printf("    tsr_tile_tets: %zu tets, %zu Steiner points, dihedral %.2f..%.2f degrees\n", tc.tets,
           tc.steiner_points, tc.min_dihedral, tc.max_dihedral);
    tsr_tetmesh_free(tets);
    tsr_surface_free(surface);
    tsr_polygon_stack_free(stack);
    tsr_grid_free(g);

    /* The fork: label 2 is the bar 2 <= i < 10, 2 <= j < 5 on slices 1..4
       and the two bars 2 <= i < 5 and 7 <= i < 10 on slices 5..8 of a 12³
       volume: each slab between slice 4 and 5 joins one contour to two. */
    unsigned char fork[1728] = {0};
    for (int k = 1; k < 9; k++)
        for (int j = 2; j < 5; j++)
            for (int i = 2; i < 10; i++)
                if (k < 5 || i < 5 || i >= 7) fork[i + 12 * (j + 12 * k)] = 2;
    const size_t fork_dims[3] = {12, 12, 12};
    g = NULL;
    stack = NULL;
    surface = NULL;
    EXPECT_OK(tsr_grid_create(fork_dims, origin, spacing, TSR_SCALAR_U8, fork, 1728, &g));
    EXPECT_OK(tsr_polygon_stack_from_label(g, 2, 2, 1, &stack));
    EXPECT_OK(tsr_tile(stack, NULL, &surface));
    EXPECT_OK(tsr_tile_check(surface, stack, TSR_TILE_ORIENTATION_CHECKED, &c));
    EXPECT(c.passed == 1 && c.euler_characteristic == 2 && c.self_intersections == 0);
    printf("   fork: %zu triangles, volume %.3f\n", c.triangles, c.volume);
    /* Below the fork 3 slabs of the bar (8 x 3 less corners), above 3
       of the two bars (3 x 3 less corners, twice): the slab between
       holds between the two. */
    const double bar = 8.0 * 3.0 - 0.5, two = 2 * (3.0 * 3.0 - 0.5);
    EXPECT(c.volume > 3 * bar + 3 * two + two && c.volume < 3 * bar + 3 * two + bar);
    tsr_surface_free(surface);
    tsr_polygon_stack_free(stack);
    /* The Marschner-Lobb slices have open contours: refused. */
    stack = NULL;
    EXPECT_OK(tsr_grid_slices(ml, 2, 0.5, &stack));
    EXPECT_ERROR(tsr_tile(stack, NULL, &kept), TSR_ERROR_INVALID_ARGUMENT, "open");
    EXPECT(kept == (tsr_surface *)0x10);
    tsr_polygon_stack_free(stack);
    tsr_grid_free(g);
}

/* tsr_polygon_stack_create: two unit squares at z = 0 and 2 (one closed,
   counter-clockwise contour each) tile into a box of volume 2; bad arrays
   give a status naming them, and *out stays untouched. */
static void stack_create(void)
{
    const double positions[2] = {0, 2};
    const size_t slice_offsets[3] = {0, 1, 2}, point_offsets[3] = {0, 4, 8};
    const double points[16] = {0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 0, 1, 1, 0, 1};
    tsr_polygon_stack *stack = SENTINEL_STACK;
    printf("\n-- tsr_polygon_stack_create\n");
    EXPECT_ERROR(tsr_polygon_stack_create(2, 2, positions, slice_offsets, point_offsets, NULL, points, NULL),
                 TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_polygon_stack_create(2, 2, NULL, slice_offsets, point_offsets, NULL, points, &stack),
                 TSR_ERROR_NULL_ARGUMENT, "positions");
    EXPECT_ERROR(tsr_polygon_stack_create(2, 2, positions, slice_offsets, point_offsets, NULL, NULL, &stack),
                 TSR_ERROR_NULL_ARGUMENT, "points");
    EXPECT_ERROR(tsr_polygon_stack_create(3, 2, positions, slice_offsets, point_offsets, NULL, points, &stack),
                 TSR_ERROR_INVALID_ARGUMENT, "axis");
    const size_t down[3] = {0, 2, 1}, late[3] = {1, 1, 2}, short_contour[3] = {0, 2, 8};
    EXPECT_ERROR(tsr_polygon_stack_create(2, 2, positions, down, point_offsets, NULL, points, &stack),
                 TSR_ERROR_INVALID_ARGUMENT, "decrease");
    EXPECT_ERROR(tsr_polygon_stack_create(2, 2, positions, late, point_offsets, NULL, points, &stack),
                 TSR_ERROR_INVALID_ARGUMENT, "expected 0");
    EXPECT_ERROR(tsr_polygon_stack_create(2, 2, positions, slice_offsets, short_contour, NULL, points, &stack),
                 TSR_ERROR_INVALID_ARGUMENT, "slice 0 contour 0");
    double nan_points[16];
    memcpy(nan_points, points, sizeof points);
    nan_points[5] = NAN;
    EXPECT_ERROR(tsr_polygon_stack_create(2, 2, positions, slice_offsets, point_offsets, NULL, nan_points, &stack),
                 TSR_ERROR_INVALID_ARGUMENT, "not finite");
    EXPECT(stack == SENTINEL_STACK);
    const uint32_t open_flags[2] = {1, 0};
    EXPECT_OK(tsr_polygon_stack_create(2, 2, positions, slice_offsets, point_offsets, open_flags, points, &stack));
    uint32_t closed = 1;
    size_t n_points = 0;
    const double *p = NULL;
    EXPECT_OK(tsr_polygon_stack_contour(stack, 1, 0, &closed, &n_points, &p));
    EXPECT(closed == 0 && n_points == 4 && p[2] == 1.0);
    tsr_surface *kept = (tsr_surface *)0x10, *box = NULL;
    EXPECT_ERROR(tsr_tile(stack, NULL, &kept), TSR_ERROR_INVALID_ARGUMENT, "open");
    tsr_polygon_stack_free(stack);
    stack = NULL;
    EXPECT_OK(tsr_polygon_stack_create(2, 2, positions, slice_offsets, point_offsets, NULL, points, &stack));
    EXPECT_OK(tsr_tile(stack, NULL, &box));
    double volume = 0;
    EXPECT_OK(tsr_surface_volume(box, &volume));
    EXPECT(volume == 2.0);
    tsr_surface_free(box);
    tsr_polygon_stack_free(stack);
    stack = NULL;
    EXPECT_OK(tsr_polygon_stack_create(2, 0, NULL, NULL, NULL, NULL, NULL, &stack));
    size_t n_slices = 9;
    EXPECT_OK(tsr_polygon_stack_counts(stack, &n_slices, NULL, NULL, NULL));
    EXPECT(n_slices == 0);
    tsr_polygon_stack_free(stack);
}

/* tsr_polygon_stack_from_rtstruct: bad arguments, a missing file; and
   pydicom's structure set when ./scripts/test fetched it (the "patient" ROI:
   a 400 x 300 mm rectangle on 3 planes 10 mm apart, a box of 2.4e6 mm^3). */
static void rtstruct(void)
{
    tsr_polygon_stack *stack = SENTINEL_STACK;
    printf("\n-- tsr_polygon_stack_from_rtstruct\n");
    EXPECT_ERROR(tsr_polygon_stack_from_rtstruct(NULL, "patient", &stack), TSR_ERROR_NULL_ARGUMENT, "path");
    EXPECT_ERROR(tsr_polygon_stack_from_rtstruct("rs.dcm", NULL, &stack), TSR_ERROR_NULL_ARGUMENT, "roi");
    EXPECT_ERROR(tsr_polygon_stack_from_rtstruct("rs.dcm", "patient", NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_polygon_stack_from_rtstruct("/nonexistent/rs.dcm", "patient", &stack), TSR_ERROR_IO,
                 "/nonexistent/rs.dcm");
    EXPECT(stack == SENTINEL_STACK);
    const char *root = getenv("TSR_REAL_DATA_ROOT");
    if (!root) {
        printf("   skipped pydicom's rtstruct.dcm: TSR_REAL_DATA_ROOT is not set\n");
        return;
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/pydicom/data/test_files/rtstruct.dcm", root);
    EXPECT_ERROR(tsr_polygon_stack_from_rtstruct(path, "Lung", &stack), TSR_ERROR_INVALID_ARGUMENT, "\"patient\"");
    EXPECT_OK(tsr_polygon_stack_from_rtstruct(path, "patient", &stack));
    tsr_tile_options o = tsr_tile_options_default();
    o.orientation = TSR_TILE_ORIENTATION_FROM_NESTING;
    tsr_surface *box = NULL;
    EXPECT_OK(tsr_tile(stack, &o, &box));
    tsr_tile_checks c;
    EXPECT_OK(tsr_tile_check(box, stack, TSR_TILE_ORIENTATION_FROM_NESTING, &c));
    EXPECT(c.passed == 1 && c.volume == 400.0 * 300.0 * 20.0);
    tsr_surface_free(box);
    tsr_polygon_stack_free(stack);
}

int main(int argc, char **argv)
{
    tsr_grid *g = NULL;
    if (argc > 1) dir = argv[1];
    printf("contour_error_paths: Tessera %s\n", tsr_version_string());
    if (tsr_grid_create_marschner_lobb(9, &g) != TSR_OK) {
        printf("tsr_grid_create_marschner_lobb failed: %s\n", tsr_last_error_message());
        return 1;
    }
    contouring(g);
    accessors(g);
    files(g);
    progress(g);
    tiling(g);
    stack_create();
    rtstruct();
    tsr_grid_free(g);
    printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
