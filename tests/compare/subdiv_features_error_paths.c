/*
 * subdiv_features_error_paths: every documented failure of
 * tsr_subdiv_tag_features gives its exact status and a fresh message and
 * writes nothing -- NULL arguments, bad faces, non-finite positions,
 * thresholds outside [0, 180] (NaN included), only one output array NULL,
 * capacities below the counts -- and the count query and the fill give the
 * cube's 12 feature edges and 8 corners at 30 degrees. Plain C11.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include <tessera.h>

#include "expect.h"

int main(void)
{
    /* The cube [0, 1]^3: vertex x + 2y + 4z. */
    double p[24];
    const size_t offsets[7] = {0, 4, 8, 12, 16, 20, 24};
    const uint32_t cube[24] = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
    const size_t two_gon[2] = {0, 2};
    uint32_t creases[24], corners[8];
    size_t nc = 99, nk = 99, i;
    int ok;

    for (i = 0; i < 8; ++i) {
        p[3 * i] = (double)(i & 1);
        p[3 * i + 1] = (double)(i >> 1 & 1);
        p[3 * i + 2] = (double)(i >> 2 & 1);
    }
    for (i = 0; i < 24; ++i) {
        creases[i] = 777;
    }

    EXPECT_ERROR(tsr_subdiv_tag_features(NULL, 8, offsets, 6, cube, 30.0, NULL, 0, &nc, NULL, 0, &nk),
                 TSR_ERROR_NULL_ARGUMENT, "positions");
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, NULL, 6, cube, 30.0, NULL, 0, &nc, NULL, 0, &nk),
                 TSR_ERROR_NULL_ARGUMENT, "offsets");
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, offsets, 6, NULL, 30.0, NULL, 0, &nc, NULL, 0, &nk),
                 TSR_ERROR_NULL_ARGUMENT, "indices");
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, 30.0, NULL, 0, NULL, NULL, 0, &nk),
                 TSR_ERROR_NULL_ARGUMENT, "n_creases");
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, 30.0, NULL, 0, &nc, NULL, 0, NULL),
                 TSR_ERROR_NULL_ARGUMENT, "n_corners");
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 7, offsets, 6, cube, 30.0, NULL, 0, &nc, NULL, 0, &nk),
                 TSR_ERROR_INVALID_ARGUMENT, "vertex 7");
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, two_gon, 1, cube, 30.0, NULL, 0, &nc, NULL, 0, &nk),
                 TSR_ERROR_INVALID_ARGUMENT, "at least 3");
    p[4] = NAN;
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, 30.0, NULL, 0, &nc, NULL, 0, &nk),
                 TSR_ERROR_INVALID_ARGUMENT, "non-finite");
    p[4] = 0.0;
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, NAN, NULL, 0, &nc, NULL, 0, &nk),
                 TSR_ERROR_INVALID_ARGUMENT, "[0, 180]");
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, -1.0, NULL, 0, &nc, NULL, 0, &nk),
                 TSR_ERROR_INVALID_ARGUMENT, "[0, 180]");
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, 181.0, NULL, 0, &nc, NULL, 0, &nk),
                 TSR_ERROR_INVALID_ARGUMENT, "[0, 180]");
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, 30.0, creases, 12, &nc, NULL, 0, &nk),
                 TSR_ERROR_INVALID_ARGUMENT, "both be NULL");
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, 30.0, creases, 11, &nc, corners, 8, &nk),
                 TSR_ERROR_INVALID_ARGUMENT, "below the 12 and 8");
    EXPECT_ERROR(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, 30.0, creases, 12, &nc, corners, 7, &nk),
                 TSR_ERROR_INVALID_ARGUMENT, "below the 12 and 8");
    EXPECT(nc == 99 && nk == 99 && creases[0] == 777);

    EXPECT_OK(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, 30.0, NULL, 0, &nc, NULL, 0, &nk));
    EXPECT(nc == 12 && nk == 8);
    EXPECT_OK(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, 30.0, creases, 12, &nc, corners, 8, &nk));
    /* Creases by (smaller, larger) pair: the first is (0, 1), the last (6, 7). */
    EXPECT(creases[0] == 0 && creases[1] == 1 && creases[22] == 6 && creases[23] == 7);
    ok = 1;
    for (i = 0; i < 8; ++i) {
        ok &= corners[i] == (uint32_t)i;
    }
    EXPECT(ok);
    EXPECT_OK(tsr_subdiv_tag_features(p, 8, offsets, 6, cube, 90.0, NULL, 0, &nc, NULL, 0, &nk));
    EXPECT(nc == 0 && nk == 0);

    printf("%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
