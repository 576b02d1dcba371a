/*
 * tet_mesh: loads a tetrahedral mesh (argv[1]: TetGen .ele/.node or VTK
 * .vtk) or splits the Marschner-Lobb volume (17^3 vertices) into 5 tets per
 * cell, then prints its sizes and quality statistics, locates a few points
 * and interpolates the first attribute there. For the generated mesh it
 * checks that a linear field added as an attribute is reproduced exactly
 * (value and gradients, to 1e-12). Exits 1 with the library's message on
 * any failure.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <tessera.h>

static int failed(tsr_status status, const char *what)
{
    if (status == TSR_OK) {
        return 0;
    }
    fprintf(stderr, "tet_mesh: %s failed: %s: %s\n", what, tsr_status_string((uint32_t)status),
            tsr_last_error_message());
    return 1;
}

#define CHECK(call)                                                                                \
    do {                                                                                           \
        if (failed((call), #call)) {                                                               \
            goto fail;                                                                             \
        }                                                                                          \
    } while (0)

static double linear(const double *p) { return 0.5 + 2.0 * p[0] - 3.0 * p[1] + 0.25 * p[2]; }

int main(int argc, char **argv)
{
    tsr_grid *grid = NULL;
    tsr_tetmesh *mesh = NULL;
    double *values = NULL, *grads = NULL;
    int status = 1;
    if (argc > 1) {
        tsr_tetmesh_options o = tsr_tetmesh_options_default();
        o.fix_orientation = 1;
        CHECK(tsr_tetmesh_load(argv[1], &o, &mesh));
    } else {
        CHECK(tsr_grid_create_marschner_lobb(17, &grid));
        CHECK(tsr_tetmesh_from_grid(grid, TSR_CELL_SPLIT_FIVE, &mesh));
    }
    size_t n_points = 0, n_tets = 0, n_boundary = 0;
    CHECK(tsr_tetmesh_counts(mesh, &n_points, &n_tets, NULL));
    CHECK(tsr_tetmesh_boundary_faces(mesh, NULL, 0, &n_boundary));
    tsr_tet_quality_stats q;
    CHECK(tsr_tetmesh_quality_stats(mesh, &q));
    printf("%zu vertices, %zu tets, %zu boundary faces, volume %.9g\n", n_points, n_tets,
           n_boundary, q.total_volume);
    printf("radius ratio %.4f..%.4f, dihedral angles %.2f..%.2f degrees\n", q.radius_ratio.min,
           q.radius_ratio.max, q.min_dihedral.min, q.max_dihedral.max);

    uint32_t n_attributes = 0;
    CHECK(tsr_tetmesh_num_attributes(mesh, &n_attributes));
    const double *points = NULL;
    CHECK(tsr_tetmesh_arrays(mesh, &points, NULL, NULL));
    /* Query the centroid of the first vertices' box and a point far outside. */
    double query[6] = {0, 0, 0, 1e9, 1e9, 1e9};
    for (size_t i = 0; i < n_points && i < 64; i++) {
        for (int a = 0; a < 3; a++) {
            query[a] += points[3 * i + a] / (double)(n_points < 64 ? n_points : 64);
        }
    }
    uint32_t tets[2];
    double found[2];
    if (n_attributes > 0) {
        const char *name = NULL;
        CHECK(tsr_tetmesh_attribute(mesh, 0, &name, NULL));
        CHECK(tsr_tetmesh_interpolate(mesh, 0, query, 2, NAN, tets, found));
        printf("%s at (%.3g, %.3g, %.3g): tet %u value %.9g; far point: %s\n", name, query[0],
               query[1], query[2], tets[0], found[0], tets[1] == TSR_NO_TET ? "outside" : "inside?");
    }
    if (argc < 2) {
        values = malloc(n_points * sizeof *values);
        grads = malloc(3 * n_points * sizeof *grads);
        if (values == NULL || grads == NULL) {
            goto fail;
        }
        for (size_t i = 0; i < n_points; i++) {
            values[i] = linear(points + 3 * i);
        }
        uint32_t a = 0;
        CHECK(tsr_tetmesh_add_attribute(mesh, "linear", values, n_points, &a));
        CHECK(tsr_tetmesh_interpolate(mesh, a, query, 1, NAN, tets, found));
        CHECK(tsr_tetmesh_gradients(mesh, a, 1, grads));
        double worst = fabs(found[0] - linear(query));
        for (size_t i = 0; i < n_points; i++) {
            worst = fmax(worst, fabs(grads[3 * i] - 2.0) + fabs(grads[3 * i + 1] + 3.0) +
                                    fabs(grads[3 * i + 2] - 0.25));
        }
        printf("linear field: worst error %.3g\n", worst);
        if (!(worst < 1e-12) || tets[1] != TSR_NO_TET) {
            fprintf(stderr, "tet_mesh: linear field not reproduced\n");
            goto fail;
        }
    }
    status = 0;
fail:
    free(values);
    free(grads);
    tsr_tetmesh_free(mesh);
    tsr_grid_free(grid);
    return status;
}
