/*
 * isosurface_error_paths: every documented failure of tsr_isosurface and
 * tsr_isosurface_samples gives its exact status and a fresh message naming
 * the fault, and leaves *out untouched; and the defined edge cases succeed:
 * an iso-value outside the range and grids too small for a cell give empty
 * meshes, NaN samples skip their cells (a hole, still manifold). Plain C11.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <tessera.h>

#include "expect.h"
#include "progress_callbacks.h"

#define SENTINEL ((tsr_surface *)(uintptr_t)0x5e47)

static size_t faces_of(const tsr_surface *s)
{
    size_t nv = 0, nf = 0;
    if (tsr_surface_counts(s, &nv, &nf, NULL) != TSR_OK) {
        return (size_t)-1;
    }
    return nf;
}

/* The progress fields of tsr_isosurface_options: reported up to 1 by
 * tsr_isosurface, tsr_isosurface_samples and tsr_tetmesh_isosurface_ex; a
 * callback returning 0 cancels with *out untouched; a struct from before
 * the fields (struct_size 8) still works, without progress. */
static void progress(const tsr_grid *grid, const size_t *dims, const double *origin,
                     const double *spacing, const float *values)
{
    tsr_isosurface_options o = tsr_isosurface_options_default();
    tsr_surface *out = SENTINEL, *s = NULL;
    tsr_tetmesh *mesh = NULL;
    double last = -1.0;
    int calls = 0;

    printf("\n-- progress and cancellation\n");
    EXPECT(o.progress == NULL && o.progress_user == NULL);
    o.progress = keep_going;
    o.progress_user = &last;
    EXPECT_OK(tsr_isosurface(grid, -0.7, &o, &s));
    EXPECT(s != NULL && faces_of(s) > 0 && last == 1.0 && increasing);
    tsr_surface_free(s);
    last = -1.0;
    EXPECT_OK(tsr_isosurface_samples(dims, origin, spacing, values, -0.7, 0, NULL, NULL, &o, &s));
    EXPECT(s != NULL && last == 1.0 && increasing);
    tsr_surface_free(s);
    o.progress = cancel_at_third;
    o.progress_user = &calls;
    EXPECT_ERROR(tsr_isosurface(grid, -0.7, &o, &out), TSR_ERROR_CANCELLED, "cancelled");
    EXPECT(calls == 3 && out == SENTINEL);
    calls = 0;
    EXPECT_ERROR(tsr_isosurface_samples(dims, origin, spacing, values, -0.7, 0, NULL, NULL, &o, &out),
                 TSR_ERROR_CANCELLED, "cancelled");
    EXPECT(calls == 3 && out == SENTINEL);
    o.struct_size = 8; /* before the progress fields: no progress */
    EXPECT_OK(tsr_isosurface(grid, -0.7, &o, &s));
    EXPECT(calls == 3 && faces_of(s) > 0);
    tsr_surface_free(s);

    EXPECT_OK(tsr_tetmesh_from_grid(grid, TSR_CELL_SPLIT_SIX, &mesh));
    o = tsr_isosurface_options_default();
    o.progress = keep_going;
    o.progress_user = &last;
    last = -1.0;
    EXPECT_OK(tsr_tetmesh_isosurface_ex(mesh, 0, -0.7, &o, &s));
    EXPECT(s != NULL && faces_of(s) > 0 && last == 1.0 && increasing);
    tsr_surface_free(s);
    o.progress = cancel_at_third;
    o.progress_user = &calls;
    calls = 0;
    EXPECT_ERROR(tsr_tetmesh_isosurface_ex(mesh, 0, -0.7, &o, &out), TSR_ERROR_CANCELLED, "cancelled");
    EXPECT(calls == 3 && out == SENTINEL);
    o.struct_size = 8;
    EXPECT_OK(tsr_tetmesh_isosurface_ex(mesh, 0, -0.7, &o, &s));
    EXPECT(calls == 3 && faces_of(s) > 0);
    tsr_surface_free(s);
    EXPECT_OK(tsr_tetmesh_isosurface_ex(mesh, 0, -0.7, NULL, &s));
    EXPECT(faces_of(s) > 0);
    tsr_surface_free(s);
    o.struct_size = 4;
    EXPECT_ERROR(tsr_tetmesh_isosurface_ex(mesh, 0, -0.7, &o, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "struct_size");
    EXPECT_ERROR(tsr_tetmesh_isosurface_ex(NULL, 0, -0.7, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT(out == SENTINEL);
    tsr_tetmesh_free(mesh);
}

int main(void)
{
    enum { N = 12 };
    static float values[N * N * N];
    const size_t dims[3] = {N, N, N};
    const double origin[3] = {-1, -1, -1}, spacing[3] = {2.0 / (N - 1), 2.0 / (N - 1), 2.0 / (N - 1)};
    size_t i, j, k;
    tsr_grid *grid = NULL;
    tsr_surface *out = SENTINEL;
    tsr_isosurface_options options = tsr_isosurface_options_default();
    const float *fields[2];
    const char *names[2] = {"f", "f"};
    tsr_topology topology;

    for (k = 0; k < N; ++k) {
        for (j = 0; j < N; ++j) {
            for (i = 0; i < N; ++i) {
                const double x = origin[0] + spacing[0] * (double)i, y = origin[1] + spacing[1] * (double)j,
                             z = origin[2] + spacing[2] * (double)k;
                values[i + N * (j + N * k)] = (float)-sqrt(x * x + y * y + z * z);
            }
        }
    }
    EXPECT_OK(tsr_grid_create(dims, origin, spacing, TSR_SCALAR_F32, values, N * N * N, &grid));

    /* NULL arguments. */
    EXPECT_ERROR(tsr_isosurface(NULL, -0.5, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_ERROR(tsr_isosurface(grid, -0.5, NULL, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_isosurface_samples(NULL, origin, spacing, values, -0.5, 0, NULL, NULL, NULL, &out),
                 TSR_ERROR_NULL_ARGUMENT, "dims");
    EXPECT_ERROR(tsr_isosurface_samples(dims, origin, spacing, NULL, -0.5, 0, NULL, NULL, NULL, &out),
                 TSR_ERROR_NULL_ARGUMENT, "values");
    EXPECT_ERROR(tsr_isosurface_samples(dims, origin, spacing, values, -0.5, 1, NULL, names, NULL, &out),
                 TSR_ERROR_NULL_ARGUMENT, "fields");
    EXPECT(out == SENTINEL);

    /* Invalid arguments. */
    EXPECT_ERROR(tsr_isosurface(grid, NAN, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "not finite");
    EXPECT_ERROR(tsr_isosurface(grid, INFINITY, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "not finite");
    options.struct_size = 3;
    EXPECT_ERROR(tsr_isosurface(grid, -0.5, &options, &out), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    options = tsr_isosurface_options_default();
    options.ambiguous_faces = 7;
    EXPECT_ERROR(tsr_isosurface(grid, -0.5, &options, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "ambiguous_faces");
    /* The first value after the last rule (TSR_AMBIGUOUS_VTK) is refused. */
    options.ambiguous_faces = TSR_AMBIGUOUS_VTK + 1;
    EXPECT_ERROR(tsr_isosurface(grid, -0.5, &options, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "ambiguous_faces");
    options = tsr_isosurface_options_default();
    {
        const size_t zero[3] = {0, N, N};
        const double bad_spacing[3] = {0.1, -0.1, 0.1};
        EXPECT_ERROR(tsr_isosurface_samples(zero, origin, spacing, values, -0.5, 0, NULL, NULL, NULL, &out),
                     TSR_ERROR_INVALID_ARGUMENT, "dims");
        EXPECT_ERROR(
            tsr_isosurface_samples(dims, origin, bad_spacing, values, -0.5, 0, NULL, NULL, NULL, &out),
            TSR_ERROR_INVALID_ARGUMENT, "spacing");
    }
    fields[0] = values;
    fields[1] = values;
    EXPECT_ERROR(tsr_isosurface_samples(dims, origin, spacing, values, -0.5, 2, fields, names, NULL, &out),
                 TSR_ERROR_INVALID_ARGUMENT, "twice");
    EXPECT(out == SENTINEL);

    /* A closed sphere with normals; without normals on request. */
    EXPECT_OK(tsr_isosurface(grid, -0.7, NULL, &out));
    EXPECT_OK(tsr_surface_topology(out, &topology));
    EXPECT(topology.closed && topology.edge_manifold && topology.oriented &&
           topology.euler_characteristic == 2);
    {
        const double *pos = NULL, *normals = NULL;
        EXPECT_OK(tsr_surface_arrays(out, &pos, NULL, NULL, &normals));
        EXPECT(normals != NULL);
    }
    tsr_surface_free(out);
    options.normals = 0;
    EXPECT_OK(tsr_isosurface(grid, -0.7, &options, &out));
    {
        const double *normals = (const double *)1;
        EXPECT_OK(tsr_surface_arrays(out, NULL, NULL, NULL, &normals));
        EXPECT(normals == NULL);
    }
    tsr_surface_free(out);

    /* Outside the range: an empty mesh, not an error. */
    EXPECT_OK(tsr_isosurface(grid, 5.0, NULL, &out));
    EXPECT(faces_of(out) == 0);
    tsr_surface_free(out);

    /* A 1x1x1 grid and a 2D image: no cells, empty meshes. */
    {
        const size_t one[3] = {1, 1, 1}, flat[3] = {N, N, 1};
        EXPECT_OK(tsr_isosurface_samples(one, origin, spacing, values, 0.0, 0, NULL, NULL, NULL, &out));
        EXPECT(faces_of(out) == 0);
        tsr_surface_free(out);
        EXPECT_OK(tsr_isosurface_samples(flat, origin, spacing, values, -1.0, 0, NULL, NULL, NULL, &out));
        EXPECT(faces_of(out) == 0);
        tsr_surface_free(out);
    }

    /* NaN samples skip their cells: a hole with open edges, still manifold;
     * a carried field arrives as an attribute. */
    {
        static float holed[N * N * N];
        uint32_t n_attributes = 0;
        size_t full_faces;
        for (i = 0; i < N * N * N; ++i) {
            holed[i] = values[i];
        }
        EXPECT_OK(tsr_isosurface(grid, -0.7, NULL, &out));
        full_faces = faces_of(out);
        tsr_surface_free(out);
        holed[2 + N * (6 + N * 6)] = NAN;
        fields[0] = values;
        EXPECT_OK(tsr_isosurface_samples(dims, origin, spacing, holed, -0.7, 1, fields, names, NULL, &out));
        EXPECT_OK(tsr_surface_topology(out, &topology));
        EXPECT(topology.edge_manifold && topology.oriented && topology.boundary_edges > 0);
        EXPECT(faces_of(out) < full_faces);
        EXPECT_OK(tsr_surface_num_attributes(out, &n_attributes));
        EXPECT(n_attributes == 1);
        tsr_surface_free(out);
    }

    progress(grid, dims, origin, spacing, values);
    tsr_grid_free(grid);
    printf("%d checks, %d failures\n", checks, failures);
    return failures ? 1 : 0;
}
