/*
 * surface_error_paths: every documented failure of the surface-mesh C ABI
 * (tsr_surface_*) gives its exact status, a fresh non-empty message from
 * tsr_last_error_message() that names the fault (a key word is checked), and
 * leaves every out-argument untouched (each is pre-set to a sentinel and
 * compared afterwards). Plain C11. argv[1]: a scratch directory.
 *
 * The valid mesh: the unit square pyramid, a square base (0,1,2,3) facing
 * down and four triangles up to the apex 4 (closed, oriented, V - E + F =
 * 5 - 8 + 5 = 2).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tessera.h>

#include "expect.h"

#define SENTINEL_MESH ((tsr_surface *)(uintptr_t)0x5e47)
#define SENTINEL_U32 0xA5A5A5A5u
#define SENTINEL_SIZE ((size_t)123456789)
#define SENTINEL_F64 (-777.25)

static const double pts[5 * 3] = {
    0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, /* base */
    0.5, 0.5, 1,                        /* apex */
};
/* Base clockwise from above (outward is -z), sides counter-clockwise from outside. */
static const size_t offs[6] = {0, 4, 7, 10, 13, 16};
static const uint32_t idx[16] = {0, 3, 2, 1, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
static const uint32_t tris[6] = {0, 1, 4, 1, 2, 4};

static char dir[400];

static const char *path_in(const char *name)
{
    static char buf[4][512];
    static int k = 0;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

static void write_text(const char *name, const char *text)
{
    FILE *f = fopen(path_in(name), "wb");
    if (!f) {
        printf("cannot write %s\n", path_in(name));
        exit(2);
    }
    fputs(text, f);
    fclose(f);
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

/* tsr_surface_create and _create_triangles: NULLs, sizes, offsets, indices,
 * coordinates. *out must stay the sentinel. */
static void creation(void)
{
    tsr_surface *out = SENTINEL_MESH;
    double p[5 * 3];

    printf("\n-- tsr_surface_create\n");
    EXPECT_ERROR(tsr_surface_create(NULL, 5, offs, idx, 5, &out), TSR_ERROR_NULL_ARGUMENT, "positions");
    EXPECT_ERROR(tsr_surface_create(pts, 5, NULL, idx, 5, &out), TSR_ERROR_NULL_ARGUMENT, "face_offsets");
    EXPECT_ERROR(tsr_surface_create(pts, 5, offs, NULL, 5, &out), TSR_ERROR_NULL_ARGUMENT, "indices");
    EXPECT_ERROR(tsr_surface_create(pts, 5, offs, idx, 5, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_surface_create(pts, SIZE_MAX / 2, offs, idx, 5, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");
    EXPECT_ERROR(tsr_surface_create(pts, 5, offs, idx, SIZE_MAX, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");
    EXPECT_ERROR(tsr_surface_create(pts, 5, offs, idx, SIZE_MAX / 4, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");

    /* Bad offsets: not starting at 0, decreasing, a face of two vertices. */
    {
        const size_t start1[3] = {1, 4, 7};
        const size_t down[3] = {0, 4, 3};
        const size_t two[3] = {0, 4, 6};
        EXPECT_ERROR(tsr_surface_create(pts, 5, start1, idx, 2, &out), TSR_ERROR_INVALID_ARGUMENT, "face_offsets[0] is 1");
        EXPECT_ERROR(tsr_surface_create(pts, 5, down, idx, 2, &out), TSR_ERROR_INVALID_ARGUMENT, "face 1");
        EXPECT_ERROR(tsr_surface_create(pts, 5, two, idx, 2, &out), TSR_ERROR_INVALID_ARGUMENT, "at least 3");
    }

    /* Index out of range, repeated vertex: named by face. */
    {
        uint32_t bad[16];
        memcpy(bad, idx, sizeof bad);
        bad[9] = 5;
        EXPECT_ERROR(tsr_surface_create(pts, 5, offs, bad, 5, &out), TSR_ERROR_INVALID_ARGUMENT, "face 2");
        EXPECT_ERROR(tsr_surface_create(pts, 5, offs, bad, 5, &out), TSR_ERROR_INVALID_ARGUMENT, "vertex 5");
        memcpy(bad, idx, sizeof bad);
        bad[6] = 0;
        EXPECT_ERROR(tsr_surface_create(pts, 5, offs, bad, 5, &out), TSR_ERROR_INVALID_ARGUMENT, "repeats vertex 0");
    }

    /* Non-finite coordinates name the vertex. */
    memcpy(p, pts, sizeof p);
    p[3 * 2 + 1] = NAN;
    EXPECT_ERROR(tsr_surface_create(p, 5, offs, idx, 5, &out), TSR_ERROR_INVALID_ARGUMENT, "vertex 2");
    memcpy(p, pts, sizeof p);
    p[3 * 4 + 2] = INFINITY;
    EXPECT_ERROR(tsr_surface_create(p, 5, offs, idx, 5, &out), TSR_ERROR_INVALID_ARGUMENT, "non-finite");
    EXPECT(out == SENTINEL_MESH);

    printf("\n-- tsr_surface_create_triangles\n");
    EXPECT_ERROR(tsr_surface_create_triangles(NULL, 5, tris, 2, &out), TSR_ERROR_NULL_ARGUMENT, "positions");
    EXPECT_ERROR(tsr_surface_create_triangles(pts, 5, NULL, 2, &out), TSR_ERROR_NULL_ARGUMENT, "triangles");
    EXPECT_ERROR(tsr_surface_create_triangles(pts, 5, tris, 2, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_surface_create_triangles(pts, 5, tris, SIZE_MAX / 2, &out), TSR_ERROR_INVALID_ARGUMENT, "overflow");
    EXPECT_ERROR(tsr_surface_create_triangles(pts, 4, tris, 2, &out), TSR_ERROR_INVALID_ARGUMENT, "vertex 4");
    EXPECT_ERROR(tsr_surface_create_triangles(p, 5, tris, 2, &out), TSR_ERROR_INVALID_ARGUMENT, "vertex 4");
    EXPECT(out == SENTINEL_MESH);

    /* The empty mesh is valid, with NULL arrays. */
    {
        tsr_surface *e = NULL;
        size_t nv = SENTINEL_SIZE, nf = SENTINEL_SIZE, ni = SENTINEL_SIZE;
        double b[6] = {SENTINEL_F64, SENTINEL_F64, SENTINEL_F64, SENTINEL_F64, SENTINEL_F64, SENTINEL_F64};
        double area = SENTINEL_F64;
        EXPECT_OK(tsr_surface_create(NULL, 0, NULL, NULL, 0, &e));
        EXPECT_OK(tsr_surface_counts(e, &nv, &nf, &ni));
        EXPECT(nv == 0 && nf == 0 && ni == 0);
        EXPECT_OK(tsr_surface_area(e, &area));
        EXPECT(area == 0.0);
        EXPECT_ERROR(tsr_surface_bounds(e, b), TSR_ERROR_DEGENERATE, "no vertices");
        EXPECT(all_f64(b, 6, SENTINEL_F64));
        tsr_surface_free(e);
        e = NULL;
        EXPECT_OK(tsr_surface_create_triangles(NULL, 0, NULL, 0, &e));
        tsr_surface_free(e);
    }
}

/* Queries on a valid mesh: NULL handles, NULL out-pointers, attributes, normals. */
static void queries(void)
{
    tsr_surface *m = NULL;
    size_t nv = SENTINEL_SIZE, nf = SENTINEL_SIZE, ni = SENTINEL_SIZE;
    uint32_t u = SENTINEL_U32;
    double v = SENTINEL_F64, b[6];
    const double *pp = NULL, *np = NULL, *vals = NULL;
    const size_t *op = NULL;
    const uint32_t *ip = NULL;
    const char *name = NULL;
    tsr_topology t;
    int i;

    printf("\n-- queries\n");
    EXPECT_OK(tsr_surface_create(pts, 5, offs, idx, 5, &m));
    EXPECT_ERROR(tsr_surface_counts(NULL, &nv, &nf, &ni), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT(nv == SENTINEL_SIZE && nf == SENTINEL_SIZE && ni == SENTINEL_SIZE);
    EXPECT_OK(tsr_surface_counts(m, NULL, &nf, NULL));
    EXPECT(nf == 5 && nv == SENTINEL_SIZE);
    EXPECT_OK(tsr_surface_counts(m, &nv, NULL, &ni));
    EXPECT(nv == 5 && ni == 16);

    EXPECT_ERROR(tsr_surface_arrays(NULL, &pp, &op, &ip, &np), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT(pp == NULL && op == NULL && ip == NULL && np == NULL);
    np = pts; /* must become NULL: no normals */
    EXPECT_OK(tsr_surface_arrays(m, &pp, &op, &ip, &np));
    EXPECT(pp != NULL && pp[12] == 0.5 && op[5] == 16 && ip[15] == 4 && np == NULL);
    EXPECT_OK(tsr_surface_arrays(m, NULL, NULL, NULL, NULL));

    memset(&t, 0xA5, sizeof t);
    EXPECT_ERROR(tsr_surface_topology(NULL, &t), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_surface_topology(m, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT(t.vertices == (size_t)0xA5A5A5A5A5A5A5A5ull);
    EXPECT_OK(tsr_surface_topology(m, &t));
    EXPECT(t.vertices == 5 && t.edges == 8 && t.faces == 5 && t.boundary_edges == 0);
    EXPECT(t.euler_characteristic == 2 && t.closed == 1 && t.oriented == 1 && t.edge_manifold == 1);

    EXPECT_ERROR(tsr_surface_area(NULL, &v), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_surface_area(m, NULL), TSR_ERROR_NULL_ARGUMENT, "area");
    EXPECT_ERROR(tsr_surface_volume(NULL, &v), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_surface_volume(m, NULL), TSR_ERROR_NULL_ARGUMENT, "volume");
    EXPECT(v == SENTINEL_F64);
    EXPECT_OK(tsr_surface_volume(m, &v));
    EXPECT(fabs(v - 1.0 / 3.0) < 1e-15);
    EXPECT_OK(tsr_surface_area(m, &v));
    EXPECT(fabs(v - (1.0 + sqrt(5.0))) < 1e-14); /* base 1 + four triangles of height sqrt(5)/2 */
    for (i = 0; i < 6; ++i) b[i] = SENTINEL_F64;
    EXPECT_ERROR(tsr_surface_bounds(NULL, b), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_surface_bounds(m, NULL), TSR_ERROR_NULL_ARGUMENT, "bounds");
    EXPECT(all_f64(b, 6, SENTINEL_F64));
    EXPECT_OK(tsr_surface_bounds(m, b));
    EXPECT(b[0] == 0 && b[1] == 0 && b[2] == 0 && b[3] == 1 && b[4] == 1 && b[5] == 1);

    printf("\n-- normals\n");
    {
        double n[15];
        memcpy(n, pts, sizeof n);
        EXPECT_ERROR(tsr_surface_set_normals(NULL, n, 5), TSR_ERROR_NULL_ARGUMENT, "mesh");
        EXPECT_ERROR(tsr_surface_set_normals(m, NULL, 5), TSR_ERROR_NULL_ARGUMENT, "normals");
        EXPECT_ERROR(tsr_surface_set_normals(m, n, 4), TSR_ERROR_INVALID_ARGUMENT, "4 values for 5 vertices");
        n[7] = NAN;
        EXPECT_ERROR(tsr_surface_set_normals(m, n, 5), TSR_ERROR_INVALID_ARGUMENT, "normal 2");
        EXPECT_OK(tsr_surface_arrays(m, NULL, NULL, NULL, &np));
        EXPECT(np == NULL);
        n[7] = 1.0;
        EXPECT_OK(tsr_surface_set_normals(m, n, 5));
        EXPECT_OK(tsr_surface_arrays(m, NULL, NULL, NULL, &np));
        EXPECT(np != NULL && np[7] == 1.0 && np[14] == 1.0);
        EXPECT_OK(tsr_surface_set_normals(m, NULL, 0));
        EXPECT_OK(tsr_surface_arrays(m, NULL, NULL, NULL, &np));
        EXPECT(np == NULL);
    }

    printf("\n-- attributes\n");
    {
        const double h[5] = {0, 0, 0, 0, 1};
        EXPECT_ERROR(tsr_surface_add_attribute(NULL, "h", h, 5, &u), TSR_ERROR_NULL_ARGUMENT, "mesh");
        EXPECT_ERROR(tsr_surface_add_attribute(m, NULL, h, 5, &u), TSR_ERROR_NULL_ARGUMENT, "name");
        EXPECT_ERROR(tsr_surface_add_attribute(m, "h", NULL, 5, &u), TSR_ERROR_NULL_ARGUMENT, "values");
        EXPECT_ERROR(tsr_surface_add_attribute(m, "h", h, 4, &u), TSR_ERROR_INVALID_ARGUMENT, "4 values for 5 vertices");
        EXPECT_ERROR(tsr_surface_add_attribute(m, "\xff", h, 5, &u), TSR_ERROR_INVALID_ARGUMENT, "UTF-8");
        EXPECT(u == SENTINEL_U32);
        EXPECT_OK(tsr_surface_add_attribute(m, "height", h, 5, &u));
        EXPECT(u == 0);
        u = SENTINEL_U32;
        EXPECT_ERROR(tsr_surface_add_attribute(m, "height", h, 5, &u), TSR_ERROR_INVALID_ARGUMENT, "already has");
        EXPECT(u == SENTINEL_U32);
        EXPECT_ERROR(tsr_surface_num_attributes(NULL, &u), TSR_ERROR_NULL_ARGUMENT, "mesh");
        EXPECT_ERROR(tsr_surface_num_attributes(m, NULL), TSR_ERROR_NULL_ARGUMENT, "count");
        EXPECT(u == SENTINEL_U32);
        EXPECT_OK(tsr_surface_num_attributes(m, &u));
        EXPECT(u == 1);
        EXPECT_ERROR(tsr_surface_attribute(NULL, 0, &name, &vals), TSR_ERROR_NULL_ARGUMENT, "mesh");
        EXPECT_ERROR(tsr_surface_attribute(m, 1, &name, &vals), TSR_ERROR_INVALID_ARGUMENT, "out of range");
        EXPECT(name == NULL && vals == NULL);
        EXPECT_OK(tsr_surface_attribute(m, 0, &name, &vals));
        EXPECT(name != NULL && strcmp(name, "height") == 0 && vals[4] == 1.0);
        u = SENTINEL_U32;
        EXPECT_ERROR(tsr_surface_attribute_index(NULL, "height", &u), TSR_ERROR_NULL_ARGUMENT, "mesh");
        EXPECT_ERROR(tsr_surface_attribute_index(m, NULL, &u), TSR_ERROR_NULL_ARGUMENT, "name");
        EXPECT_ERROR(tsr_surface_attribute_index(m, "height", NULL), TSR_ERROR_NULL_ARGUMENT, "index");
        EXPECT_ERROR(tsr_surface_attribute_index(m, "depth", &u), TSR_ERROR_INVALID_ARGUMENT, "height");
        EXPECT(u == SENTINEL_U32);
        EXPECT_OK(tsr_surface_attribute_index(m, "height", &u));
        EXPECT(u == 0);
    }

    printf("\n-- triangulate\n");
    {
        tsr_surface *tri = SENTINEL_MESH;
        EXPECT_ERROR(tsr_surface_triangulate(NULL, &tri), TSR_ERROR_NULL_ARGUMENT, "mesh");
        EXPECT_ERROR(tsr_surface_triangulate(m, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
        EXPECT(tri == SENTINEL_MESH);
        tri = NULL;
        EXPECT_OK(tsr_surface_triangulate(m, &tri));
        EXPECT_OK(tsr_surface_counts(tri, &nv, &nf, &ni));
        EXPECT(nv == 5 && nf == 6 && ni == 18);
        EXPECT_OK(tsr_surface_num_attributes(tri, &u));
        EXPECT(u == 1);
        tsr_surface_free(tri);
    }
    tsr_surface_free(m);
    tsr_surface_free(NULL); /* harmless */
}

/* Files: NULL and empty paths, unknown extensions, missing and malformed files. */
static void files(void)
{
    tsr_surface *m = NULL, *out = SENTINEL_MESH;

    printf("\n-- load and save\n");
    EXPECT_OK(tsr_surface_create(pts, 5, offs, idx, 5, &m));
    EXPECT_ERROR(tsr_surface_load(NULL, &out), TSR_ERROR_NULL_ARGUMENT, "path");
    EXPECT_ERROR(tsr_surface_load(path_in("p.ply"), NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(tsr_surface_load("", &out), TSR_ERROR_INVALID_ARGUMENT, "empty");
    EXPECT_ERROR(tsr_surface_load(path_in("p.3ds"), &out), TSR_ERROR_INVALID_ARGUMENT, "unknown surface mesh format");
    EXPECT_ERROR(tsr_surface_load(path_in("missing.obj"), &out), TSR_ERROR_IO, "missing.obj");
    EXPECT_ERROR(tsr_surface_save(NULL, path_in("p.ply")), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_surface_save(m, NULL), TSR_ERROR_NULL_ARGUMENT, "path");
    EXPECT_ERROR(tsr_surface_save(m, path_in("p.3ds")), TSR_ERROR_INVALID_ARGUMENT, "unknown surface mesh format");
    EXPECT_ERROR(tsr_surface_save(m, path_in("no/such/dir/p.ply")), TSR_ERROR_IO, "p.ply");
    {
        const double h[5] = {0, 1, 2, 3, 4};
        tsr_surface *named = NULL;
        EXPECT_OK(tsr_surface_create(pts, 5, offs, idx, 5, &named));
        EXPECT_OK(tsr_surface_add_attribute(named, "two words", h, 5, NULL));
        EXPECT_ERROR(tsr_surface_save(named, path_in("named.ply")), TSR_ERROR_INVALID_ARGUMENT, "two words");
        EXPECT_ERROR(tsr_surface_save(named, path_in("named.vtk")), TSR_ERROR_INVALID_ARGUMENT, "two words");
        tsr_surface_free(named);
    }

    /* Malformed files: parse errors naming the line. */
    write_text("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
    EXPECT_ERROR(tsr_surface_load(path_in("range.obj"), &out), TSR_ERROR_PARSE, "line 4");
    write_text("nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
    EXPECT_ERROR(tsr_surface_load(path_in("nan.off"), &out), TSR_ERROR_PARSE, "line 4");
    write_text("c.off", "COFF\n3 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n");
    EXPECT_ERROR(tsr_surface_load(path_in("c.off"), &out), TSR_ERROR_PARSE, "COFF");
    write_text("cut.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                          "end_header\n0 0 0\n1 0 0\n");
    EXPECT_ERROR(tsr_surface_load(path_in("cut.ply"), &out), TSR_ERROR_PARSE, "the file ends");
    write_text("bad.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n"
                          "0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 7\n");
    EXPECT_ERROR(tsr_surface_load(path_in("bad.vtk"), &out), TSR_ERROR_PARSE, "vertex index 7 is out of range");
    write_text("grid.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\n");
    EXPECT_ERROR(tsr_surface_load(path_in("grid.vtk"), &out), TSR_ERROR_PARSE, "structured_points");
    write_text("empty.stl", "");
    EXPECT_ERROR(tsr_surface_load(path_in("empty.stl"), &out), TSR_ERROR_PARSE, "empty.stl");
    EXPECT(out == SENTINEL_MESH);

    /* A round trip succeeds. */
    {
        tsr_surface *r = NULL;
        size_t nv = 0, nf = 0;
        EXPECT_OK(tsr_surface_save(m, path_in("p.ply")));
        EXPECT_OK(tsr_surface_load(path_in("p.ply"), &r));
        EXPECT_OK(tsr_surface_counts(r, &nv, &nf, NULL));
        EXPECT(nv == 5 && nf == 5);
        tsr_surface_free(r);
    }
    tsr_surface_free(m);
}

int main(int argc, char **argv)
{
    snprintf(dir, sizeof dir, "%s", argc > 1 ? argv[1] : ".");
    printf("surface_error_paths: Tessera %s\n", tsr_version_string());
    creation();
    queries();
    files();
    printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
