/* Timing helpers of the C examples: a monotonic clock in microseconds and the order of doubles
 * for qsort (to take medians and percentiles of per-period times). */
#ifndef CATENARY_EXAMPLES_TIMING_H
#define CATENARY_EXAMPLES_TIMING_H

#include <time.h>

static inline double now_us(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

static inline int compare_doubles(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#endif
