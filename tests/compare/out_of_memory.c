/* Out of memory through the C ABI is TSR_ERROR_OUT_OF_MEMORY with a message,
 * never an abort, a panic or TSR_ERROR_INTERNAL (issue 22, item 1). The test
 * sets the 4 GB address-space limit the reproducers were found under
 * (`ulimit -v 4000000`) itself, so it cannot run under ASan or valgrind, which
 * reserve more address space than that. */
#define _XOPEN_SOURCE 700

#include <stdint.h>
#include <stdio.h>
#include <sys/resource.h>

#include <tessera.h>

#include "expect.h"

#define SENTINEL ((tsr_surface *)(uintptr_t)0x5e47)
#define HEX_SENTINEL ((tsr_hexmesh *)(uintptr_t)0x5e49)

int main(void)
{
    /* The cube [0, 1]^3 (vertex x + 2y + 4z) and the tetrahedron on its
     * corners 0, 3, 5, 6. */
    double p[24];
    const size_t offsets[7] = {0, 4, 8, 12, 16, 20, 24};
    const uint32_t cube[24] = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
    const size_t t_offsets[5] = {0, 3, 6, 9, 12};
    const uint32_t tet[12] = {0, 5, 3, 0, 3, 6, 0, 6, 5, 3, 5, 6};
    const struct rlimit limit = {4096000000u, 4096000000u};
    tsr_surface *out = SENTINEL;
    tsr_hexmesh *block = NULL, *hex = HEX_SENTINEL;
    tsr_status s;
    size_t i;

    for (i = 0; i < 8; ++i) {
        p[3 * i] = (double)(i & 1);
        p[3 * i + 1] = (double)((i >> 1) & 1);
        p[3 * i + 2] = (double)((i >> 2) & 1);
    }
    if (setrlimit(RLIMIT_AS, &limit) != 0) {
        perror("setrlimit");
        return 1;
    }

    /* Refused by the estimate before any work. */
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, NULL, NULL, 11, &out), TSR_ERROR_OUT_OF_MEMORY,
                 "this process can still allocate");
    EXPECT_ERROR(tsr_subdivide_catmark(p, 8, offsets, 6, cube, NULL, NULL, 12, &out), TSR_ERROR_OUT_OF_MEMORY,
                 "this process can still allocate");
    EXPECT_ERROR(tsr_subdivide_loop(p, 8, t_offsets, 4, tet, NULL, NULL, 12, &out), TSR_ERROR_OUT_OF_MEMORY,
                 "this process can still allocate");
    EXPECT_ERROR(tsr_subdivide_butterfly(p, 8, tet, 4, 12, &out), TSR_ERROR_OUT_OF_MEMORY,
                 "this process can still allocate");
    EXPECT(out == SENTINEL);

    EXPECT_OK(tsr_hexmesh_block(2, 2, 2, 1.0, 1.0, 1.0, &block));
    EXPECT_ERROR(tsr_hexmesh_subdivide(block, 8, NULL, NULL, &hex), TSR_ERROR_OUT_OF_MEMORY,
                 "this process can still allocate");
    EXPECT_ERROR(tsr_hexmesh_subdivide(block, UINT32_MAX, NULL, NULL, &hex), TSR_ERROR_OUT_OF_MEMORY,
                 "32-bit indices");
    EXPECT(hex == HEX_SENTINEL);
    tsr_hexmesh_free(block);

    /* 27 million hexes: the block alone (about 1.5 GB) may fit under the
     * limit; it must either succeed or be refused as out of memory. */
    s = tsr_hexmesh_block(300, 300, 300, 1.0, 1.0, 1.0, &hex);
    printf("tsr_hexmesh_block(300, 300, 300): %s %s\n", tsr_status_string((uint32_t)s),
           s == TSR_OK ? "" : tsr_last_error_message());
    EXPECT(s == TSR_OK || s == TSR_ERROR_OUT_OF_MEMORY);
    if (s == TSR_OK) {
        /* Its MLCS level is 8 times as large: refused. */
        tsr_hexmesh *finer = HEX_SENTINEL;
        EXPECT_ERROR(tsr_hexmesh_subdivide(hex, 1, NULL, NULL, &finer), TSR_ERROR_OUT_OF_MEMORY,
                     "this process can still allocate");
        EXPECT(finer == HEX_SENTINEL);
        tsr_hexmesh_free(hex);
    } else {
        EXPECT(hex == HEX_SENTINEL);
    }

    printf("%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
