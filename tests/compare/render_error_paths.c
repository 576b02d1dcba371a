/*
 * render_error_paths: every documented failure of the rendering C ABI
 * (tsr_renderer_create, tsr_render_volume, tsr_render_volume_rgba8,
 * tsr_render_mesh, tsr_render_volume_over_mesh, tsr_render_slice,
 * tsr_camera_fit_box) gives its exact status and a fresh message naming the
 * fault and leaves every output untouched: NULL handles and buffers, zero
 * image sizes, a camera whose eye equals its target, NaN parameters,
 * transfer-function tables of fewer than 2 entries or with NaN entries,
 * capacities too small or sizes that overflow, steps that would take more
 * than 2^17 samples per ray. Requesting the GPU backend
 * gives TSR_OK or TSR_ERROR_NO_DEVICE (with a message). Plain C11.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <tessera.h>

#include "expect.h"
#include "progress_callbacks.h"

enum { W = 8, H = 6, FLOATS = W * H * 4 };

static float rgba[FLOATS + 1];
static float depth[W * H];
static uint8_t bytes[FLOATS];

static void fill(void)
{
    size_t i;
    for (i = 0; i < FLOATS + 1; ++i) rgba[i] = 7.0f;
    for (i = 0; i < W * H; ++i) depth[i] = 7.0f;
    for (i = 0; i < FLOATS; ++i) bytes[i] = 9;
}

static int untouched(void)
{
    size_t i;
    for (i = 0; i < FLOATS + 1; ++i) if (rgba[i] != 7.0f) return 0;
    for (i = 0; i < W * H; ++i) if (depth[i] != 7.0f) return 0;
    for (i = 0; i < FLOATS; ++i) if (bytes[i] != 9) return 0;
    return 1;
}

static tsr_volume_render_options small(void)
{
    tsr_volume_render_options o = tsr_volume_render_options_default();
    o.width = W;
    o.height = H;
    o.background[3] = 0.0f;
    return o;
}

/* A progress callback that counts and cancels at its `at`-th call (the
 * others are in progress_callbacks.h). */
struct cancel {
    int calls, at;
};
static int32_t cancel_at(void *user, double fraction)
{
    struct cancel *c = (struct cancel *)user;
    (void)fraction;
    return ++c->calls < c->at;
}

/* The progress fields of the render options on `renderer` (the CPU reports
 * rows, a GPU the end of the frame): reported up to 1, cancelled with
 * every output untouched, ignored in structs from before the fields. */
static void progress(tsr_renderer *renderer, const tsr_grid *grid, const tsr_surface *mesh)
{
    const double point[3] = {0, 0, 0}, normal[3] = {0, 0, 1};
    const int cpu = !tsr_renderer_is_gpu(renderer);
    tsr_volume_render_options o = small();
    tsr_mesh_render_options m = tsr_mesh_render_options_default();
    struct cancel c = {0, cpu ? 3 : 1};
    double last = -1.0;

    printf("\n-- progress and cancellation on %s\n", tsr_renderer_backend_name(renderer));
    m.width = W;
    m.height = H;
    EXPECT(o.progress == NULL && o.progress_user == NULL && m.progress == NULL && m.progress_user == NULL);
    o.progress = m.progress = keep_going;
    o.progress_user = m.progress_user = &last;
#define REPORTS_TO_ONE(call)                                                                       \
    do {                                                                                           \
        last = -1.0;                                                                               \
        EXPECT_OK(call);                                                                           \
        EXPECT(last == 1.0 && increasing);                                                         \
    } while (0)
    REPORTS_TO_ONE(tsr_render_volume(renderer, grid, &o, rgba, FLOATS));
    REPORTS_TO_ONE(tsr_render_volume_rgba8(renderer, grid, &o, bytes, FLOATS));
    REPORTS_TO_ONE(tsr_render_mesh(renderer, mesh, &m, rgba, FLOATS, depth, W * H));
    REPORTS_TO_ONE(tsr_render_volume_over_mesh(renderer, grid, &o, mesh, NULL, rgba, FLOATS));
    REPORTS_TO_ONE(tsr_render_slice(renderer, grid, &o, point, normal, rgba, FLOATS));
#undef REPORTS_TO_ONE

    fill();
    o.progress = m.progress = cancel_at;
    o.progress_user = m.progress_user = &c;
#define CANCELS(call)                                                                              \
    do {                                                                                           \
        c.calls = 0;                                                                               \
        EXPECT_ERROR(call, TSR_ERROR_CANCELLED, "cancelled");                                      \
        EXPECT(c.calls == c.at && untouched());                                                    \
    } while (0)
    CANCELS(tsr_render_volume(renderer, grid, &o, rgba, FLOATS));
    CANCELS(tsr_render_volume_rgba8(renderer, grid, &o, bytes, FLOATS));
    c.at = 1; /* a mesh frame of fewer than 8 rows is one band: one report */
    CANCELS(tsr_render_mesh(renderer, mesh, &m, rgba, FLOATS, depth, W * H));
    c.at = cpu ? 3 : 1;
    CANCELS(tsr_render_volume_over_mesh(renderer, grid, &o, mesh, NULL, rgba, FLOATS));
    CANCELS(tsr_render_slice(renderer, grid, &o, point, normal, rgba, FLOATS));
#undef CANCELS
    /* The mesh options' callback is not the one a volume over a mesh calls. */
    o.progress = NULL;
    c.calls = 0;
    EXPECT_OK(tsr_render_volume_over_mesh(renderer, grid, &o, mesh, &m, rgba, FLOATS));
    EXPECT(c.calls == 0);

    /* Structs from before the progress fields: no progress. */
    fill();
    o.progress = cancel_at;
    o.struct_size = (uint32_t)offsetof(tsr_volume_render_options, progress);
    m.struct_size = (uint32_t)offsetof(tsr_mesh_render_options, progress);
    EXPECT_OK(tsr_render_volume(renderer, grid, &o, rgba, FLOATS));
    EXPECT_OK(tsr_render_mesh(renderer, mesh, &m, rgba, FLOATS, depth, W * H));
    EXPECT_OK(tsr_render_slice(renderer, grid, &o, point, normal, rgba, FLOATS));
    EXPECT(c.calls == 0);
    o.struct_size = (uint32_t)offsetof(tsr_volume_render_options, progress) - 4;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
}

int main(void)
{
    tsr_renderer *renderer = NULL, *out = (tsr_renderer *)(uintptr_t)0x40;
    tsr_render_device_options device = tsr_render_device_options_default();
    tsr_grid *grid = NULL;
    tsr_surface *mesh = NULL;
    tsr_volume_render_options o;
    tsr_mesh_render_options m = tsr_mesh_render_options_default();
    const double square[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const uint32_t tris[6] = {0, 1, 2, 0, 2, 3};
    const double point[3] = {0, 0, 0}, normal[3] = {0, 0, 1}, zero[3] = {0, 0, 0};
    const float one_entry[4] = {1, 1, 1, 1};
    const float nan_table[8] = {0, 0, 0, 0, 1, NAN, 1, 1};
    tsr_status s;

    EXPECT_OK(tsr_grid_create_marschner_lobb(9, &grid));
    EXPECT_OK(tsr_surface_create_triangles(square, 4, tris, 2, &mesh));
    m.width = W;
    m.height = H;

    /* Backends: CPU always works; GPU is a device or TSR_ERROR_NO_DEVICE;
     * unknown values and bad struct sizes are errors. */
    device.backend = TSR_RENDER_BACKEND_GPU;
    prime();
    s = tsr_renderer_create(&device, &renderer);
    if (s == TSR_OK) {
        const char *api = tsr_renderer_backend_api(renderer);
        EXPECT(tsr_renderer_is_gpu(renderer) == 1);
        EXPECT(strcmp(api, "vulkan") == 0 || strcmp(api, "gl") == 0);
        tsr_renderer_free(renderer);
    } else {
        expect_error(s, TSR_ERROR_NO_DEVICE, "GPU", "tsr_renderer_create(GPU)", __LINE__);
    }
    device.backend = 99;
    EXPECT_ERROR(tsr_renderer_create(&device, &out), TSR_ERROR_INVALID_ARGUMENT, "backend");
    device.backend = TSR_RENDER_BACKEND_CPU;
    device.struct_size = 1;
    EXPECT_ERROR(tsr_renderer_create(&device, &out), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    EXPECT_ERROR(tsr_renderer_create(NULL, NULL), TSR_ERROR_NULL_ARGUMENT, "out");
    EXPECT(out == (tsr_renderer *)(uintptr_t)0x40);
    EXPECT_OK(tsr_renderer_create(NULL, &renderer));
    EXPECT(tsr_renderer_backend_name(renderer)[0] != '\0');
    if (!tsr_renderer_is_gpu(renderer)) {
        EXPECT(strstr(tsr_renderer_notice(renderer), "CPU") != NULL);
    }
    EXPECT(tsr_renderer_backend_name(NULL)[0] == '\0' && tsr_renderer_notice(NULL)[0] == '\0');
    EXPECT(tsr_renderer_backend_api(NULL)[0] == '\0');
    tsr_renderer_free(renderer);
    tsr_renderer_free(NULL);
    device = tsr_render_device_options_default();
    device.backend = TSR_RENDER_BACKEND_CPU;
    EXPECT_OK(tsr_renderer_create(&device, &renderer));
    EXPECT(strcmp(tsr_renderer_backend_name(renderer), "cpu reference") == 0);
    EXPECT(strcmp(tsr_renderer_backend_api(renderer), "cpu") == 0);
    EXPECT(tsr_renderer_notice(renderer)[0] == '\0');

    fill();
    o = small();
    /* NULL handles and buffers. */
    EXPECT_ERROR(tsr_render_volume(NULL, grid, &o, rgba, FLOATS), TSR_ERROR_NULL_ARGUMENT, "renderer");
    EXPECT_ERROR(tsr_render_volume(renderer, NULL, &o, rgba, FLOATS), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, NULL, FLOATS), TSR_ERROR_NULL_ARGUMENT, "rgba_out");
    EXPECT_ERROR(tsr_render_mesh(renderer, NULL, &m, rgba, FLOATS, NULL, 0), TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_render_volume_over_mesh(renderer, grid, &o, NULL, &m, rgba, FLOATS),
                 TSR_ERROR_NULL_ARGUMENT, "mesh");
    EXPECT_ERROR(tsr_render_slice(renderer, grid, &o, NULL, normal, rgba, FLOATS), TSR_ERROR_NULL_ARGUMENT,
                 "plane_point");
    {
        tsr_camera cam = o.camera;
        EXPECT_ERROR(tsr_camera_fit_box(NULL, point, &cam), TSR_ERROR_NULL_ARGUMENT, "lo");
        EXPECT_ERROR(tsr_camera_fit_box(normal, point, &cam), TSR_ERROR_INVALID_ARGUMENT, "box");
    }

    /* Zero sizes. */
    o.width = 0;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "0 x 6");
    o = small();
    m.height = 0;
    EXPECT_ERROR(tsr_render_mesh(renderer, mesh, &m, rgba, FLOATS, NULL, 0), TSR_ERROR_INVALID_ARGUMENT,
                 "8 x 0");
    m.height = H;

    /* A camera looking nowhere, a NaN field of view, up along the view. */
    o.camera.target[0] = o.camera.eye[0];
    o.camera.target[1] = o.camera.eye[1];
    o.camera.target[2] = o.camera.eye[2];
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "nowhere");
    m.camera = o.camera;
    EXPECT_ERROR(tsr_render_mesh(renderer, mesh, &m, rgba, FLOATS, NULL, 0), TSR_ERROR_INVALID_ARGUMENT,
                 "nowhere");
    m = tsr_mesh_render_options_default();
    m.width = W;
    m.height = H;
    o = small();
    o.camera.fov_y_degrees = NAN;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "projection");
    o = small();
    o.camera.up[0] = o.camera.target[0] - o.camera.eye[0];
    o.camera.up[1] = o.camera.target[1] - o.camera.eye[1];
    o.camera.up[2] = o.camera.target[2] - o.camera.eye[2];
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "parallel");

    /* NaN parameters. */
    o = small();
    o.step = NAN;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "step");
    /* Steps that would take more than 2^17 samples per ray (the 9^3 grid's
     * diagonal is 8*sqrt(3) = 13.86 voxels: at least 1.057e-4) are refused
     * at once, naming the smallest step; that step itself renders. */
    o = small();
    o.step = 1e-30f;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT,
                 "at most 131072");
    o.step = 1e-7f;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT,
                 "at least 1.057e-4");
    EXPECT_ERROR(tsr_render_volume_rgba8(renderer, grid, &o, bytes, FLOATS), TSR_ERROR_INVALID_ARGUMENT,
                 "samples per ray");
    EXPECT_ERROR(tsr_render_volume_over_mesh(renderer, grid, &o, mesh, NULL, rgba, FLOATS),
                 TSR_ERROR_INVALID_ARGUMENT, "samples per ray");
    EXPECT(untouched());
    o.step = 1.06e-4f;
    EXPECT_OK(tsr_render_volume(renderer, grid, &o, rgba, FLOATS));
    fill();
    o = small();
    o.mode = TSR_RENDER_MODE_ISO;
    o.isovalue = NAN;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "isovalue");
    o = small();
    o.diffuse = NAN;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "shading");
    o = small();
    o.shading = 0;
    o.shininess = -1.0f; /* documented >= 0: refused even with shading off */
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT,
                 "options.shininess is -1, must be >= 0");
    o = small();
    o.early_termination = NAN;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT,
                 "early termination");
    o = small();
    o.background[0] = NAN;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "colours");
    o = small();
    o.filter = 42;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "filter");
    o = small();
    EXPECT_ERROR(tsr_render_slice(renderer, grid, &o, point, zero, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT,
                 "normal");

    /* Transfer functions: one entry, NaN entries, a NaN range, a count
     * without a table. */
    o = small();
    o.tf_rgba = one_entry;
    o.tf_count = 1;
    o.tf_range[1] = 1.0f;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "at least 2");
    o.tf_rgba = nan_table;
    o.tf_count = 2;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "entry 1");
    o.tf_range[0] = NAN;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "tf_range");
    o = small();
    o.tf_count = 4;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_NULL_ARGUMENT, "tf_rgba");

    /* Capacities too small (the message names the size needed), sizes that
     * overflow. */
    o = small();
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS - 1), TSR_ERROR_INVALID_ARGUMENT,
                 "needs 192 floats");
    EXPECT_ERROR(tsr_render_volume_rgba8(renderer, grid, &o, bytes, FLOATS - 1), TSR_ERROR_INVALID_ARGUMENT,
                 "needs 192 bytes");
    EXPECT_ERROR(tsr_render_mesh(renderer, mesh, &m, rgba, FLOATS, depth, W * H - 1),
                 TSR_ERROR_INVALID_ARGUMENT, "depth_out");
    EXPECT_ERROR(tsr_render_slice(renderer, grid, &o, point, normal, rgba, 3), TSR_ERROR_INVALID_ARGUMENT,
                 "needs 192");
    o.width = SIZE_MAX / 2;
    o.height = 3;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "overflows");
    o = small();
    o.struct_size = 2;
    EXPECT_ERROR(tsr_render_volume(renderer, grid, &o, rgba, FLOATS), TSR_ERROR_INVALID_ARGUMENT, "struct_size");
    EXPECT(untouched());

    /* The successful calls write exactly width * height * 4 values. */
    o = small();
    EXPECT_OK(tsr_render_volume(renderer, grid, &o, rgba, FLOATS + 1));
    EXPECT(rgba[FLOATS] == 7.0f && rgba[3] == 0.0f && rgba[4 * (3 * W + 4) + 3] > 0.0f);
    EXPECT_OK(tsr_render_volume_rgba8(renderer, grid, &o, bytes, FLOATS));
    EXPECT_OK(tsr_render_mesh(renderer, mesh, &m, rgba, FLOATS, depth, W * H));
    EXPECT(isinf(depth[0]) && depth[3 * W + 4] > 0.0f && rgba[4 * (3 * W + 4) + 3] == 1.0f);
    EXPECT_OK(tsr_render_volume_over_mesh(renderer, grid, &o, mesh, NULL, rgba, FLOATS));
    EXPECT_OK(tsr_render_slice(renderer, grid, &o, point, normal, rgba, FLOATS));

    progress(renderer, grid, mesh);
    if (tsr_renderer_is_gpu(renderer)) {
        tsr_renderer *cpu = NULL;
        tsr_render_device_options d = tsr_render_device_options_default();
        d.backend = TSR_RENDER_BACKEND_CPU;
        EXPECT_OK(tsr_renderer_create(&d, &cpu));
        progress(cpu, grid, mesh);
        tsr_renderer_free(cpu);
    }

    tsr_renderer_free(renderer);
    tsr_surface_free(mesh);
    tsr_grid_free(grid);
    printf("%d checks, %d failures\n", checks, failures);
    return failures ? 1 : 0;
}
