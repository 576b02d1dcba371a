/*
 * hexmesh_error_paths: every documented failure of the tsr_hexmesh_* functions
 * gives its exact status and a fresh message naming the fault and leaves the
 * out-arguments untouched -- NULL arguments, zero and overflowing counts,
 * indices out of range, repeated vertices, an inverted hex, a face shared by
 * three hexes, capacities too small, bad attributes, tags naming vertices,
 * edges or faces the mesh lacks, bad options, levels whose output would
 * overflow 32-bit indices (refused before allocating), bad shape parameters --
 * and the successful calls give the counts, Jacobian and vertex dimensions a
 * 2x2x2 block implies. Plain C11.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include <tessera.h>

#include "expect.h"
#include "progress_callbacks.h"

#define SENTINEL ((tsr_hexmesh *)(uintptr_t)0x5e47)
#define SURFACE_SENTINEL ((tsr_surface *)(uintptr_t)0x5e48)

/* Corner c of the VTK hexahedron [0,1]^2 x [z0, z1]. */
static void unit_hex(double *p, double z0, double z1)
{
    static const int xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    int c;
    for (c = 0; c < 8; ++c) {
        p[3 * c] = xy[c % 4][0];
        p[3 * c + 1] = xy[c % 4][1];
        p[3 * c + 2] = c < 4 ? z0 : z1;
    }
}

int main(int argc, char **argv)
{
    double p[48];
    const uint32_t cube[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    const uint32_t inverted[8] = {4, 5, 6, 7, 0, 1, 2, 3};
    /* Three hexes on the face 4 5 6 7: one below, two above. */
    const uint32_t three[24] = {0, 1, 2, 3, 4, 5, 6, 7, 4, 5, 6, 7, 8, 9, 10, 11, 4, 5, 6, 7, 12, 13, 14, 15};
    uint32_t bad[8];
    tsr_hexmesh *mesh = NULL, *block = NULL, *fine = NULL, *out = SENTINEL;
    tsr_surface *surface = SURFACE_SENTINEL;
    tsr_hex_tags tags = {0};
    tsr_mlcs_options options = tsr_mlcs_options_default();
    const uint32_t diagonal[2] = {0, 6}, not_face[4] = {0, 1, 2, 4}, far_corner = 99;
    double values[27], jac = -1.0, positions[3 * 27];
    uint32_t hexes[8 * 8], index = 77, n_attributes = 0;
    uint8_t dims[27], dim_count[4] = {0, 0, 0, 0};
    size_t i, count = 12345, nv = 0, nh = 0;
    const char *name = NULL;
    const double *attr = NULL;
    char path[1024], bad_tags[1024];
    tsr_hex_tagset *tagset = NULL;
    FILE *f;

    /* Vertices 0..7: the unit cube; 8..11 the top of the second hex (z = 2),
     * 12..15 of the third (z = 3). */
    unit_hex(p, 0.0, 1.0);
    unit_hex(p + 24, 2.0, 3.0);
    for (i = 0; i < 27; ++i) {
        values[i] = (double)i;
    }

    /* NULL arguments and counts. */
    EXPECT_ERROR(tsr_hexmesh_create(NULL, 8, cube, 1, &out), TSR_ERROR_NULL_ARGUMENT, "positions");
    EXPECT_ERROR(tsr_hexmesh_create(p, 8, NULL, 1, &out), TSR_ERROR_NULL_ARGUMENT, "hexes");
    EXPECT_ERROR(tsr_hexmesh_create(p, 8, cube, 1, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_hexmesh_create(p, 8, cube, 0, &out), TSR_ERROR_INVALID_ARGUMENT, "n_hexes is 0");
    EXPECT_ERROR(tsr_hexmesh_create(p, SIZE_MAX, cube, 1, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");
    EXPECT_ERROR(tsr_hexmesh_create(p, 8, cube, SIZE_MAX / 4, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");
    EXPECT_ERROR(tsr_hexmesh_create(p, 8, cube, SIZE_MAX / 16, &out), TSR_ERROR_INVALID_ARGUMENT, "overflows");
    EXPECT_ERROR(tsr_hexmesh_create(p, (size_t)UINT32_MAX, cube, 1, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "at most 4294967294");

    /* Bad hexes. */
    for (i = 0; i < 8; ++i) {
        bad[i] = cube[i];
    }
    bad[6] = 8;
    EXPECT_ERROR(tsr_hexmesh_create(p, 8, bad, 1, &out), TSR_ERROR_INVALID_ARGUMENT, "names vertex 8");
    bad[6] = 0;
    EXPECT_ERROR(tsr_hexmesh_create(p, 8, bad, 1, &out), TSR_ERROR_INVALID_ARGUMENT, "repeats vertex 0");
    EXPECT_ERROR(tsr_hexmesh_create(p, 8, inverted, 1, &out), TSR_ERROR_DEGENERATE, "inverted");
    EXPECT_ERROR(tsr_hexmesh_create(p, 16, three, 3, &out), TSR_ERROR_DEGENERATE, "non-manifold face");
    p[4] = NAN;
    EXPECT_ERROR(tsr_hexmesh_create(p, 8, cube, 1, &out), TSR_ERROR_INVALID_ARGUMENT, "non-finite");
    p[4] = 0.0;
    EXPECT(out == SENTINEL);

    /* A valid cube and its queries. */
    EXPECT_OK(tsr_hexmesh_create(p, 8, cube, 1, &mesh));
    EXPECT_OK(tsr_hexmesh_counts(mesh, &nv, &nh));
    EXPECT(nv == 8 && nh == 1);
    EXPECT_ERROR(tsr_hexmesh_counts(NULL, &nv, &nh), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_OK(tsr_hexmesh_min_jacobian(mesh, &jac));
    EXPECT(jac == 1.0);
    EXPECT_ERROR(tsr_hexmesh_min_jacobian(mesh, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_hexmesh_positions(mesh, positions, 8, NULL), TSR_ERROR_NULL_ARGUMENT, "count");
    EXPECT_ERROR(tsr_hexmesh_positions(mesh, positions, 7, &count), TSR_ERROR_INVALID_ARGUMENT, "capacity 7");
    EXPECT_ERROR(tsr_hexmesh_hexes(mesh, hexes, 0, &count), TSR_ERROR_INVALID_ARGUMENT, "capacity 0");
    EXPECT(count == 12345);
    EXPECT_OK(tsr_hexmesh_positions(mesh, NULL, 0, &count));
    EXPECT(count == 8);
    EXPECT_OK(tsr_hexmesh_positions(mesh, positions, 8, &count));
    EXPECT(positions[3 * 6] == 1.0 && positions[3 * 6 + 1] == 1.0 && positions[3 * 6 + 2] == 1.0);
    EXPECT_OK(tsr_hexmesh_hexes(mesh, hexes, 1, &count));
    EXPECT(count == 1 && hexes[7] == 7);

    /* Attributes. */
    EXPECT_ERROR(tsr_hexmesh_add_attribute(mesh, "t", values, 7, &index), TSR_ERROR_INVALID_ARGUMENT,
                 "7 values for 8 vertices");
    EXPECT_ERROR(tsr_hexmesh_add_attribute(mesh, NULL, values, 8, &index), TSR_ERROR_NULL_ARGUMENT, "name");
    EXPECT_ERROR(tsr_hexmesh_add_attribute(mesh, "t", NULL, 8, &index), TSR_ERROR_NULL_ARGUMENT, "values");
    EXPECT_ERROR(tsr_hexmesh_add_attribute(mesh, "", values, 8, &index), TSR_ERROR_INVALID_ARGUMENT, "empty");
    values[3] = INFINITY;
    EXPECT_ERROR(tsr_hexmesh_add_attribute(mesh, "t", values, 8, &index), TSR_ERROR_INVALID_ARGUMENT,
                 "not finite at vertex 3");
    values[3] = 3.0;
    EXPECT(index == 77);
    EXPECT_OK(tsr_hexmesh_add_attribute(mesh, "t", values, 8, &index));
    EXPECT(index == 0);
    EXPECT_ERROR(tsr_hexmesh_add_attribute(mesh, "t", values, 8, &index), TSR_ERROR_INVALID_ARGUMENT,
                 "already used");
    EXPECT_OK(tsr_hexmesh_num_attributes(mesh, &n_attributes));
    EXPECT(n_attributes == 1);
    EXPECT_ERROR(tsr_hexmesh_attribute(mesh, 1, &name, &attr), TSR_ERROR_INVALID_ARGUMENT, "out of range");
    EXPECT(name == NULL && attr == NULL);
    EXPECT_OK(tsr_hexmesh_attribute(mesh, 0, &name, &attr));
    EXPECT(name != NULL && strcmp(name, "t") == 0 && attr != NULL && attr[5] == 5.0);
    index = 77;
    EXPECT_ERROR(tsr_hexmesh_attribute_index(mesh, "u", &index), TSR_ERROR_INVALID_ARGUMENT, "no attribute `u`");
    EXPECT(index == 77);

    /* Boundary. */
    EXPECT_ERROR(tsr_hexmesh_boundary(NULL, &surface), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_hexmesh_boundary(mesh, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT(surface == SURFACE_SENTINEL);
    EXPECT_OK(tsr_hexmesh_boundary(mesh, &surface));
    EXPECT_OK(tsr_surface_counts(surface, &nv, &nh, NULL));
    EXPECT(nv == 8 && nh == 6);
    tsr_surface_free(surface);

    /* Tags and options. */
    EXPECT_ERROR(tsr_hexmesh_subdivide(NULL, 1, NULL, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_hexmesh_subdivide(mesh, 1, NULL, NULL, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    tags.n_corners = 1;
    EXPECT_ERROR(tsr_hexmesh_subdivide(mesh, 1, &tags, NULL, &out), TSR_ERROR_NULL_ARGUMENT, "tags.corners");
    tags.corners = &far_corner;
    EXPECT_ERROR(tsr_hexmesh_subdivide(mesh, 1, &tags, NULL, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "tagged corner 99 is not a vertex");
    tags.n_corners = 0;
    tags.n_edges = SIZE_MAX / 2 + 1;
    tags.edges = diagonal;
    EXPECT_ERROR(tsr_hexmesh_subdivide(mesh, 1, &tags, NULL, &out), TSR_ERROR_INVALID_ARGUMENT, "overflows");
    tags.n_edges = 1;
    EXPECT_ERROR(tsr_hexmesh_subdivide(mesh, 1, &tags, NULL, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "tagged crease edge [0, 6] is not an edge");
    tags.n_edges = 0;
    tags.n_faces = 1;
    tags.faces = not_face;
    EXPECT_ERROR(tsr_hexmesh_subdivide(mesh, 1, &tags, NULL, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "tagged crease face [0, 1, 2, 4] is not a face");
    EXPECT_ERROR(tsr_hexmesh_vertex_dimensions(mesh, &tags, NULL, dims), TSR_ERROR_INVALID_ARGUMENT,
                 "is not a face");
    tags.n_faces = 0;
    options.feature_angle = 180.0;
    EXPECT_ERROR(tsr_hexmesh_subdivide(mesh, 1, &tags, &options, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "feature angle");
    options.feature_angle = NAN;
    EXPECT_ERROR(tsr_hexmesh_subdivide(mesh, 1, &tags, &options, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "feature angle");
    options.feature_angle = 60.0;
    options.struct_size = 4;
    EXPECT_ERROR(tsr_hexmesh_subdivide(mesh, 1, &tags, &options, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "struct_size is 4");
    options = tsr_mlcs_options_default();
    EXPECT_ERROR(tsr_hexmesh_vertex_dimensions(mesh, NULL, NULL, NULL), TSR_ERROR_NULL_ARGUMENT, "dimensions");
    EXPECT(out == SENTINEL);

    /* Shapes. */
    EXPECT_ERROR(tsr_hexmesh_block(0, 2, 2, 1.0, 1.0, 1.0, &out), TSR_ERROR_INVALID_ARGUMENT, "cell count");
    EXPECT_ERROR(tsr_hexmesh_block(SIZE_MAX, SIZE_MAX, 2, 1.0, 1.0, 1.0, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "cell count");
    EXPECT_ERROR(tsr_hexmesh_block(2, 2, 2, 1.0, -1.0, 1.0, &out), TSR_ERROR_INVALID_ARGUMENT,
                 "finite and positive");
    EXPECT_ERROR(tsr_hexmesh_block(2, 2, 2, 1.0, 1.0, 1.0, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_hexmesh_l_block(3, 3, 1, &out), TSR_ERROR_INVALID_ARGUMENT, "m = 3");
    EXPECT_ERROR(tsr_hexmesh_l_block(3, 1, 0, &out), TSR_ERROR_INVALID_ARGUMENT, "cell count");
    EXPECT_ERROR(tsr_hexmesh_ring(2, 1, &out), TSR_ERROR_INVALID_ARGUMENT, "2 sectors");
    EXPECT(out == SENTINEL);

    /* A 10^3 block: 12 levels would overflow 32-bit indices, refused before allocating. */
    EXPECT_OK(tsr_hexmesh_block(10, 10, 10, 1.0, 1.0, 1.0, &block));
    EXPECT_ERROR(tsr_hexmesh_subdivide(block, 12, NULL, NULL, &out), TSR_ERROR_OUT_OF_MEMORY, "32-bit indices");
    EXPECT(out == SENTINEL);
    {
        /* Progress: a callback returning 0 cancels after the first level. */
        int calls = 0;
        tsr_mlcs_options cancelling = tsr_mlcs_options_default();
        cancelling.progress = cancel_at_first;
        cancelling.progress_user = &calls;
        EXPECT_ERROR(tsr_hexmesh_subdivide(block, 2, NULL, &cancelling, &out), TSR_ERROR_CANCELLED, "cancelled");
        EXPECT(calls == 1 && out == SENTINEL);
    }
    tsr_hexmesh_free(block);
    block = NULL;

    /* A 2x2x2 block: 60 degree feature angle makes its 12 box edges creases. */
    EXPECT_OK(tsr_hexmesh_block(2, 2, 2, 0.5, 0.5, 0.5, &block));
    EXPECT_OK(tsr_hexmesh_counts(block, &nv, &nh));
    EXPECT(nv == 27 && nh == 8);
    EXPECT_OK(tsr_hexmesh_min_jacobian(block, &jac));
    EXPECT(jac == 0.125);
    options.feature_angle = 60.0;
    EXPECT_OK(tsr_hexmesh_vertex_dimensions(block, NULL, &options, dims));
    for (i = 0; i < 27; ++i) {
        if (dims[i] < 4) {
            dim_count[dims[i]]++;
        }
    }
    printf("dimensions: %u corners, %u crease, %u surface, %u interior\n", dim_count[0], dim_count[1],
           dim_count[2], dim_count[3]);
    EXPECT(dim_count[0] == 8 && dim_count[1] == 12 && dim_count[2] == 6 && dim_count[3] == 1);
    EXPECT_OK(tsr_hexmesh_add_attribute(block, "v", values, 27, NULL));
    EXPECT_OK(tsr_hexmesh_subdivide(block, 1, NULL, &options, &fine));
    EXPECT_OK(tsr_hexmesh_counts(fine, &nv, &nh));
    EXPECT(nv == 125 && nh == 64);
    EXPECT_OK(tsr_hexmesh_num_attributes(fine, &n_attributes));
    EXPECT(n_attributes == 1);
    EXPECT_OK(tsr_hexmesh_min_jacobian(fine, &jac));
    printf("min Jacobian after one MLCS level: %.6g\n", jac);
    EXPECT(jac > 0.0);
    EXPECT_OK(tsr_hexmesh_boundary_vertices(fine, NULL, 0, &count));
    EXPECT(count == 98); /* 5^3 - 3^3 */

    /* Files. */
    snprintf(path, sizeof path, "%s/missing.vtk", argc > 1 ? argv[1] : ".");
    EXPECT_ERROR(tsr_hexmesh_read_vtk(NULL, &out), TSR_ERROR_NULL_ARGUMENT, "path");
    EXPECT_ERROR(tsr_hexmesh_read_vtk("", &out), TSR_ERROR_INVALID_ARGUMENT, "empty path");
    EXPECT_ERROR(tsr_hexmesh_read_vtk(path, &out), TSR_ERROR_IO, "missing.vtk");
    EXPECT_ERROR(tsr_hexmesh_write_vtk(NULL, path), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_hexmesh_write_boundary_obj(fine, NULL), TSR_ERROR_NULL_ARGUMENT, "path");
    snprintf(path, sizeof path, "%s/fine.vtk", argc > 1 ? argv[1] : ".");
    EXPECT_OK(tsr_hexmesh_write_vtk(fine, path));
    EXPECT_ERROR(tsr_hexmesh_read_vtk(path, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT(out == SENTINEL);
    EXPECT_OK(tsr_hexmesh_read_vtk(path, &out));
    EXPECT_OK(tsr_hexmesh_counts(out, &nv, &nh));
    EXPECT(nv == 125 && nh == 64);
    tsr_hexmesh_free(out);
    out = SENTINEL;
    snprintf(bad_tags, sizeof bad_tags, "%s/bad_tags.txt", argc > 1 ? argv[1] : ".");
    f = fopen(bad_tags, "w");
    if (f) {
        fputs("corner 1\nedge 1\n", f);
        fclose(f);
    }
    EXPECT_ERROR(tsr_hex_tags_read(bad_tags, &tagset), TSR_ERROR_PARSE, "line 2");
    EXPECT_ERROR(tsr_hex_tags_read(path, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT(tagset == NULL);
    EXPECT_ERROR(tsr_hex_tagset_view(NULL, &tags), TSR_ERROR_NULL_ARGUMENT, "tags");
    tsr_hex_tagset_free(NULL);

    tsr_hexmesh_free(fine);
    tsr_hexmesh_free(block);
    tsr_hexmesh_free(mesh);
    tsr_hexmesh_free(NULL);
    printf("%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
