/* The CPU's measured double-precision FMA rate on one core, the check on the bench's ceiling
 * (README "Performance", honest books): 16 independent chains of fused multiply-adds, 512-bit
 * (AVX-512) or 256-bit vectors.
 *
 *     gcc -O2 -march=native -o /tmp/fma_peak tools/fma_peak.c && /tmp/fma_peak 512 && /tmp/fma_peak 256
 */
#include <stdlib.h>
#include <immintrin.h>
#include <stdio.h>
#include <time.h>
static double now(){struct timespec t;clock_gettime(CLOCK_MONOTONIC,&t);return t.tv_sec+1e-9*t.tv_nsec;}
int main(int argc,char**argv){
  int width = argc>1 ? atoi(argv[1]) : 512;
  long n=400000000L;
  double t0,t1; double s=0;
  if(width==512){
    __m512d a[16]; __m512d m=_mm512_set1_pd(0.999999), c=_mm512_set1_pd(1e-7);
    for(int i=0;i<16;i++) a[i]=_mm512_set1_pd(i);
    t0=now();
    for(long k=0;k<n/16;k++){
      #pragma GCC unroll 16
      for(int i=0;i<16;i++) a[i]=_mm512_fmadd_pd(a[i],m,c);
    }
    t1=now();
    for(int i=0;i<16;i++) s+=_mm512_reduce_add_pd(a[i]);
    printf("512: %.1f Gflop/s (%.2f flop/cycle at 2.6 GHz) %g\n", n*8*2/(t1-t0)/1e9, n*8*2/(t1-t0)/2.6e9, s);
  } else {
    __m256d a[16]; __m256d m=_mm256_set1_pd(0.999999), c=_mm256_set1_pd(1e-7);
    for(int i=0;i<16;i++) a[i]=_mm256_set1_pd(i);
    t0=now();
    for(long k=0;k<n/16;k++){
      #pragma GCC unroll 16
      for(int i=0;i<16;i++) a[i]=_mm256_fmadd_pd(a[i],m,c);
    }
    t1=now();
    double o[4]; for(int i=0;i<16;i++){_mm256_storeu_pd(o,a[i]); s+=o[0]+o[1]+o[2]+o[3];}
    printf("256: %.1f Gflop/s (%.2f flop/cycle at 2.6 GHz) %g\n", n*4*2/(t1-t0)/1e9, n*4*2/(t1-t0)/2.6e9, s);
  }
}
