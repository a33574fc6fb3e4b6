/* The CPU's measured double-precision FMA rate on one core, the check on the bench's ceiling
 * (README "Performance", honest books): 16 independent chains of fused multiply-adds, 512-bit
 * (AVX-512) or 256-bit vectors.
 *
 *     gcc -O2 -march=native -o /tmp/fma_peak tools/fma_peak.c && /tmp/fma_peak 512 && /tmp/fma_peak 256
 */
#include <immintrin.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CHAINS 16
#define FMAS 400000000L /* vector FMAs per run, all chains together */

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* peak_<BITS>(): seconds for FMAS vector FMAs of type VEC (LANES doubles) in CHAINS independent
 * chains; *sum receives the chains' values, so the compiler cannot drop the work. */
#define PEAK(BITS, VEC, LANES, SET1, FMADD, STORE)                          \
    static double peak_##BITS(double *sum) {                                \
        VEC a[CHAINS], m = SET1(0.999999), c = SET1(1e-7);                  \
        for (int i = 0; i < CHAINS; i++) a[i] = SET1(i);                    \
        double t0 = now();                                                  \
        for (long k = 0; k < FMAS / CHAINS; k++) {                          \
            _Pragma("GCC unroll 16")                                        \
            for (int i = 0; i < CHAINS; i++) a[i] = FMADD(a[i], m, c);      \
        }                                                                   \
        double t1 = now(), lanes[LANES];                                    \
        *sum = 0;                                                           \
        for (int i = 0; i < CHAINS; i++) {                                  \
            STORE(lanes, a[i]);                                             \
            for (int l = 0; l < LANES; l++) *sum += lanes[l];               \
        }                                                                   \
        return t1 - t0;                                                     \
    }

PEAK(512, __m512d, 8, _mm512_set1_pd, _mm512_fmadd_pd, _mm512_storeu_pd)
PEAK(256, __m256d, 4, _mm256_set1_pd, _mm256_fmadd_pd, _mm256_storeu_pd)

int main(int argc, char **argv) {
    const char *width = argc > 1 ? argv[1] : "512";
    int lanes = strcmp(width, "512") == 0 ? 8 : strcmp(width, "256") == 0 ? 4 : 0;
    if (!lanes) {
        fprintf(stderr, "fma_peak: width = %s; allowed: 512, 256\n", width);
        return 2;
    }
    double sum, seconds = lanes == 8 ? peak_512(&sum) : peak_256(&sum);
    double flops = 2.0 * lanes * FMAS / seconds;
    printf("%s: %.1f Gflop/s (%.2f flop/cycle at 2.6 GHz) %g\n", width, flops / 1e9, flops / 2.6e9, sum);
    return 0;
}
