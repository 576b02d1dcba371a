/* Shared checks for the C error-path tests: every check prints one line,
 * failures are counted, and expected failures are checked for the exact status
 * and a fresh message (a failure is provoked right before each call, so a
 * stale message cannot pass for the new one). */
#ifndef TESSERA_TEST_EXPECT_H
#define TESSERA_TEST_EXPECT_H

#include <stdio.h>
#include <string.h>

#include <tessera.h>

static int checks = 0;
static int failures = 0;

static void report(int ok, int line, const char *what, const char *detail)
{
    ++checks;
    if (!ok) {
        ++failures;
    }
    printf("[%s] line %d: %s%s%s\n", ok ? "ok" : "FAIL", line, what, detail ? " -- " : "",
           detail ? detail : "");
}

#define EXPECT(cond) report((cond) ? 1 : 0, __LINE__, #cond, NULL)

/* The message of a failure provoked right before each expected failure, so a
 * stale message from an earlier call cannot pass for the new one. */
static char primed[512];

static void prime(void)
{
    tsr_status s = tsr_set_num_threads(0xFFFFFFFFu);
    if (s != TSR_ERROR_INVALID_ARGUMENT) {
        printf("prime: tsr_set_num_threads(0xFFFFFFFF) returned %u\n", (unsigned)s);
        ++failures;
    }
    snprintf(primed, sizeof primed, "%s", tsr_last_error_message());
}

/* Checks status == want, a fresh non-empty message containing `needle`. */
static void expect_error(tsr_status got, tsr_status want, const char *needle, const char *expr, int line)
{
    const char *msg = tsr_last_error_message();
    char detail[1024];
    int ok = got == want && msg != NULL && msg[0] != '\0' && strcmp(msg, primed) != 0 &&
             strstr(msg, needle) != NULL;
    snprintf(detail, sizeof detail, "%s (want %s), message \"%s\" (must mention \"%s\")",
             tsr_status_string((uint32_t)got), tsr_status_string((uint32_t)want), msg ? msg : "(null)",
             needle);
    report(ok, line, expr, detail);
}

/* Evaluates `call` after priming the message and checks the failure. */
#define EXPECT_ERROR(call, want, needle)                                                           \
    do {                                                                                           \
        tsr_status got_;                                                                           \
        prime();                                                                                   \
        got_ = (call);                                                                             \
        expect_error(got_, (want), (needle), #call, __LINE__);                                    \
    } while (0)

#define EXPECT_OK(call)                                                                            \
    do {                                                                                           \
        tsr_status got_ = (call);                                                                  \
        report(got_ == TSR_OK, __LINE__, #call,                                                    \
               got_ == TSR_OK ? NULL : tsr_last_error_message());                                  \
    } while (0)

#endif
