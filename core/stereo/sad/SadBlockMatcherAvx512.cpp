// SadBlockMatcher's vector kernel built for AVX-512 (512-bit universal intrinsics: F, BW, DQ, VL
// and CD, OpenCV's AVX512_SKX level), whatever the project's compiler flags, as
// SadBlockMatcherAvx2.cpp does for AVX2: 64 disparities per vector. SadBlockMatcher calls this
// only where cv::checkHardwareSupport(CV_CPU_AVX512_SKX) says the CPU has it.
//
// As there, every header with code shared by other files comes before the target switch.
#include "core/stereo/sad/SadBlockBand.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <type_traits>
#include <vector>

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX512BW__)
#define STEREOAVOID_SAD_AVX512 1
#pragma GCC push_options
// GCC 12 takes the deliberately undefined start value of some AVX-512 intrinsics
// (_mm512_undefined_epi32) for an uninitialised variable.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC target("avx512f,avx512bw,avx512dq,avx512vl,avx512cd,avx2,fma,f16c,popcnt,bmi,bmi2,lzcnt")
#include <immintrin.h>
// The target pragma defines none of the macros simd_intrinsics.hpp looks for: say them here.
#undef CV_AVX2
#define CV_AVX2 1
#undef CV_AVX_512F
#define CV_AVX_512F 1
#undef CV_AVX512_SKX
#define CV_AVX512_SKX 1
#undef CV_AVX_512BW
#define CV_AVX_512BW 1
#undef CV_AVX_512DQ
#define CV_AVX_512DQ 1
#undef CV_AVX_512VL
#define CV_AVX_512VL 1
#undef CV_AVX_512CD
#define CV_AVX_512CD 1
#define CV_CPU_DISPATCH_MODE AVX512_SKX
#include <opencv2/core/simd_intrinsics.hpp>
#include "core/stereo/sad/SadBlockKernel.h"

namespace stereoavoid {

static_assert(VectorKernel::kChunk == 64, "the AVX-512 kernel works on 64-byte vectors");

void matchSadBandAvx512(const SadBlockBand &band) { matchBand<VectorKernel>(band); }

} // namespace stereoavoid
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif

namespace stereoavoid {

#ifdef STEREOAVOID_SAD_AVX512
bool sadAvx512Built() { return true; }
#else
// Not x86-64 with GCC, or the whole build is AVX-512 already (then the baseline kernel is it).
bool sadAvx512Built() { return false; }
void matchSadBandAvx512(const SadBlockBand &band) { matchSadBandBaseline(band); }
#endif

} // namespace stereoavoid
