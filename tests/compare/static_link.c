/*
 * static_link: one small C program built twice, against Tessera::tessera_shared
 * and Tessera::tessera_static (LINKAGE names which). It checks the version and
 * ABI functions, creates a grid, samples it and reads back an error message,
 * which exercises the Rust runtime (allocation, threads, unwinding guard) in
 * both linkages.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <tessera.h>

#ifndef LINKAGE
#define LINKAGE "unknown"
#endif

int main(void)
{
    tsr_grid *grid = NULL;
    tsr_sample_options opts = tsr_sample_options_default();
    const double points[6] = {0.1, -0.2, 0.3, 1.0, 1.0, 1.0};
    float values[2] = {0.0f, 0.0f};
    size_t n_outside = 99;
    double exact = 0.0;
    tsr_status s;

    printf("static_link (%s): Tessera %s, ABI %u\n", LINKAGE, tsr_version_string(),
           (unsigned)tsr_abi_version());
    if (tsr_abi_version() != TSR_ABI_VERSION || strlen(tsr_version_string()) == 0) {
        fprintf(stderr, "version/ABI mismatch\n");
        return 1;
    }
    s = tsr_grid_create_marschner_lobb(33, &grid);
    if (s != TSR_OK) {
        fprintf(stderr, "tsr_grid_create_marschner_lobb: %s\n", tsr_last_error_message());
        return 1;
    }
    /* Two threads, so the static build runs Tessera's thread pool too. */
    if (tsr_set_num_threads(2) != TSR_OK ||
        tsr_grid_sample_batch(grid, &opts, points, 2, values, NULL, NULL, &n_outside) != TSR_OK) {
        fprintf(stderr, "sampling failed: %s\n", tsr_last_error_message());
        tsr_grid_free(grid);
        return 1;
    }
    if (tsr_marschner_lobb_eval(points, &exact, NULL) != TSR_OK) {
        fprintf(stderr, "tsr_marschner_lobb_eval failed: %s\n", tsr_last_error_message());
        tsr_grid_free(grid);
        return 1;
    }
    printf("value at (0.1, -0.2, 0.3): %.6f (exact %.6f), n_outside %zu\n", values[0], exact, n_outside);
    /* A failing call must report its error through the thread-local message. */
    s = tsr_grid_create_marschner_lobb(1, NULL);
    printf("expected failure: %s: %s\n", tsr_status_string((uint32_t)s), tsr_last_error_message());
    tsr_grid_free(grid);
    if (n_outside != 0 || !(fabs((double)values[0] - exact) < 0.25) || s == TSR_OK ||
        tsr_last_error_message()[0] == '\0') {
        fprintf(stderr, "unexpected results\n");
        return 1;
    }
    return 0;
}
