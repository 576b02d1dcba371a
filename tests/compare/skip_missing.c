/* Stands in for a test whose reference library is missing: prints why and
 * exits 77, which the test's SKIP_RETURN_CODE reports as skipped. */
#include <stdio.h>

int main(int argc, char **argv)
{
    printf("skipped: %s\n", argc > 1 ? argv[1] : "a reference library is missing");
    return 77;
}
