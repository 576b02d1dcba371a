/* Progress callbacks shared by the C error-path tests: one counts its calls
 * and cancels at the first, one at the third, one records the last fraction
 * and clears `increasing` when fractions do not increase. */
#ifndef TESSERA_TEST_PROGRESS_CALLBACKS_H
#define TESSERA_TEST_PROGRESS_CALLBACKS_H

#include <stdint.h>

static inline int32_t cancel_at_first(void *user, double fraction)
{
    (void)fraction;
    ++*(int *)user;
    return 0;
}

static inline int32_t cancel_at_third(void *user, double fraction)
{
    (void)fraction;
    return ++*(int *)user < 3;
}

static int increasing = 1;
static inline int32_t keep_going(void *user, double fraction)
{
    if (fraction <= *(double *)user) {
        increasing = 0;
    }
    *(double *)user = fraction;
    return 1;
}

#endif
