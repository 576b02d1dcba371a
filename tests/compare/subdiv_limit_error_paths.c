/*
 * subdiv_limit_error_paths: the limit-evaluation C functions refuse bad
 * input with the right status and a fresh message, leaving outputs
 * untouched -- NULLs, components 0, a level beyond the refinement, a ptex
 * face out of range, u or v outside [0, 1] or NaN, a non-triangle face for
 * the Loop limit -- and succeed on the cube (its limit corner is half the
 * corner, as worked out by hand). Plain C11.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include <tessera.h>

#include "expect.h"

#define EVAL_SENTINEL ((tsr_subdiv_evaluator *)(uintptr_t)0x5e49)

int main(void)
{
    /* The cube [-1, 1]^3: vertex x + 2y + 4z. */
    double p[24];
    const size_t offsets[7] = {0, 4, 8, 12, 16, 20, 24};
    const uint32_t cube[24] = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
    tsr_subdiv_refiner *refiner = NULL;
    tsr_subdiv_evaluator *ev = EVAL_SENTINEL;
    size_t i, n_ptex = 99;
    double pos[3 * 26], t1[3 * 26], t2[3 * 26];
    uint32_t ptex[2] = {0, 5};
    double uv[4] = {0.0, 0.0, 0.5, 0.5};
    double val[6] = {7, 7, 7, 7, 7, 7}, du[6], dv[6];
    for (i = 0; i < 8; ++i) {
        p[3 * i] = (i & 1) ? 1.0 : -1.0;
        p[3 * i + 1] = (i & 2) ? 1.0 : -1.0;
        p[3 * i + 2] = (i & 4) ? 1.0 : -1.0;
    }
    EXPECT_OK(tsr_subdiv_refine_catmark(8, offsets, 6, cube, NULL, NULL, 1, &refiner));
    EXPECT_ERROR(tsr_subdiv_limit(NULL, 0, p, 3, pos, t1, t2), TSR_ERROR_NULL_ARGUMENT, "refiner");
    EXPECT_ERROR(tsr_subdiv_limit(refiner, 2, p, 3, pos, t1, t2), TSR_ERROR_INVALID_ARGUMENT, "level 2");
    EXPECT_ERROR(tsr_subdiv_limit(refiner, 0, p, 0, pos, t1, t2), TSR_ERROR_INVALID_ARGUMENT, "components");
    EXPECT_ERROR(tsr_subdiv_limit(refiner, 0, p, 3, pos, NULL, t2), TSR_ERROR_NULL_ARGUMENT, "out_tangents1");
    EXPECT_OK(tsr_subdiv_limit(refiner, 0, p, 3, pos, t1, t2));
    EXPECT(fabs(pos[21] - 0.5) < 1e-15 && fabs(pos[0] + 0.5) < 1e-15);
    EXPECT_OK(tsr_subdiv_limit(refiner, 1, p, 3, pos, t1, t2));
    tsr_subdiv_refiner_free(refiner);

    EXPECT_ERROR(tsr_subdiv_evaluator_create(8, offsets, 6, cube, NULL, NULL, p, 0, &ev, &n_ptex),
                 TSR_ERROR_INVALID_ARGUMENT, "components");
    EXPECT_ERROR(tsr_subdiv_evaluator_create(8, offsets, 6, cube, NULL, NULL, NULL, 3, &ev, &n_ptex),
                 TSR_ERROR_NULL_ARGUMENT, "values");
    EXPECT_ERROR(tsr_subdiv_evaluator_create(8, offsets, 6, cube, NULL, NULL, p, 3, NULL, &n_ptex),
                 TSR_ERROR_NULL_ARGUMENT, "out");
    p[5] = NAN;
    EXPECT_ERROR(tsr_subdiv_evaluator_create(8, offsets, 6, cube, NULL, NULL, p, 3, &ev, &n_ptex),
                 TSR_ERROR_INVALID_ARGUMENT, "not finite");
    p[5] = -1.0;
    EXPECT(ev == EVAL_SENTINEL && n_ptex == 99);
    EXPECT_OK(tsr_subdiv_evaluator_create(8, offsets, 6, cube, NULL, NULL, p, 3, &ev, &n_ptex));
    EXPECT(n_ptex == 6);

    ptex[1] = 6;
    EXPECT_ERROR(tsr_subdiv_evaluate(ev, 2, ptex, uv, val, du, dv), TSR_ERROR_INVALID_ARGUMENT, "ptex face 6");
    ptex[1] = 5;
    uv[3] = 1.5;
    EXPECT_ERROR(tsr_subdiv_evaluate(ev, 2, ptex, uv, val, du, dv), TSR_ERROR_INVALID_ARGUMENT, "[0, 1]");
    uv[3] = NAN;
    EXPECT_ERROR(tsr_subdiv_evaluate(ev, 2, ptex, uv, val, du, dv), TSR_ERROR_INVALID_ARGUMENT, "[0, 1]");
    EXPECT(val[0] == 7 && val[5] == 7);
    uv[3] = 0.5;
    EXPECT_ERROR(tsr_subdiv_evaluate(NULL, 2, ptex, uv, val, du, dv), TSR_ERROR_NULL_ARGUMENT, "evaluator");
    EXPECT_ERROR(tsr_subdiv_evaluate(ev, 2, ptex, NULL, val, du, dv), TSR_ERROR_NULL_ARGUMENT, "uv");
    EXPECT_ERROR(tsr_subdiv_evaluate(ev, 2, ptex, uv, NULL, du, dv), TSR_ERROR_NULL_ARGUMENT, "out_values");
    EXPECT_OK(tsr_subdiv_evaluate(ev, 2, ptex, uv, val, NULL, NULL));
    /* Face 0 = (0, 2, 3, 1) at (0, 0): vertex 0's limit, (-1/2)^3. */
    EXPECT(fabs(val[0] + 0.5) < 1e-15 && fabs(val[1] + 0.5) < 1e-15 && fabs(val[2] + 0.5) < 1e-15);
    tsr_subdiv_evaluator_free(ev);
    tsr_subdiv_evaluator_free(NULL);

    EXPECT_ERROR(tsr_subdiv_limit_loop(8, offsets, 6, cube, NULL, NULL, p, 3, pos, t1, t2),
                 TSR_ERROR_INVALID_ARGUMENT, "not 3");

    {
        /* Loop evaluator on a tetrahedron: valence 3 gives each vertex the
           limit 2/5 v + 1/5 (sum of the others) = v / 5 here. */
        const double tp[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
        const size_t toff[5] = {0, 3, 6, 9, 12};
        const uint32_t tet[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3};
        uint32_t tptex[2] = {0, 3};
        double tuv[4] = {0.0, 0.0, 0.25, 0.25};
        ev = EVAL_SENTINEL;
        n_ptex = 99;
        EXPECT_ERROR(tsr_subdiv_evaluator_create_loop(8, offsets, 6, cube, NULL, NULL, p, 3, &ev, &n_ptex),
                     TSR_ERROR_INVALID_ARGUMENT, "triangles");
        EXPECT_ERROR(tsr_subdiv_evaluator_create_loop(4, toff, 4, tet, NULL, NULL, tp, 0, &ev, &n_ptex),
                     TSR_ERROR_INVALID_ARGUMENT, "components");
        EXPECT_ERROR(tsr_subdiv_evaluator_create_loop(4, toff, 4, tet, NULL, NULL, NULL, 3, &ev, &n_ptex),
                     TSR_ERROR_NULL_ARGUMENT, "values");
        EXPECT_ERROR(tsr_subdiv_evaluator_create_loop(4, toff, 4, NULL, NULL, NULL, tp, 3, &ev, &n_ptex),
                     TSR_ERROR_NULL_ARGUMENT, "indices");
        EXPECT_ERROR(tsr_subdiv_evaluator_create_loop(4, toff, 4, tet, NULL, NULL, tp, 3, NULL, &n_ptex),
                     TSR_ERROR_NULL_ARGUMENT, "out");
        EXPECT(ev == EVAL_SENTINEL && n_ptex == 99);
        EXPECT_OK(tsr_subdiv_evaluator_create_loop(4, toff, 4, tet, NULL, NULL, tp, 3, &ev, &n_ptex));
        EXPECT(n_ptex == 4);
        tuv[2] = 0.8;
        val[0] = val[5] = 7;
        EXPECT_ERROR(tsr_subdiv_evaluate(ev, 2, tptex, tuv, val, du, dv), TSR_ERROR_INVALID_ARGUMENT, "u + v > 1");
        tptex[1] = 4;
        tuv[2] = 0.25;
        EXPECT_ERROR(tsr_subdiv_evaluate(ev, 2, tptex, tuv, val, du, dv), TSR_ERROR_INVALID_ARGUMENT, "ptex face 4");
        EXPECT(val[0] == 7 && val[5] == 7);
        tptex[1] = 3;
        EXPECT_OK(tsr_subdiv_evaluate(ev, 2, tptex, tuv, val, du, dv));
        for (i = 0; i < 3; ++i) EXPECT(fabs(val[i] - 0.2) < 1e-15);
        tsr_subdiv_evaluator_free(ev);
    }
    printf("%d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}
