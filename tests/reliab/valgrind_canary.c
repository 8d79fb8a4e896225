/* valgrind_canary.c — a deliberate heap overread, to show that test-valgrind's
 * check (valgrind --error-exitcode) does fail on a memory error: the Verilated
 * harnesses run under valgrind rather than ASan (Verilator's runtime is not built
 * with ASan here), so the test must prove valgrind would catch what ASan would. */
#include <stdio.h>
#include <stdlib.h>

int main(void)
{
    volatile int *p = malloc(4 * sizeof *p);
    if (!p)
        return 2;
    for (int i = 0; i < 4; i++)
        p[i] = i;
    int past = p[4]; /* one element past the end */
    printf("canary read %d\n", past);
    free((void *)p);
    return 0;
}
