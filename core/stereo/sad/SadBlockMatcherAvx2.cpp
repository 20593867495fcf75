// SadBlockMatcher's vector kernel built for AVX2 (256-bit universal intrinsics), whatever the
// project's compiler flags: the distribution's OpenCV builds its own user-visible intrinsics for
// SSE2 only, and twice the lanes is what lets a search with no blind band still beat StereoBM.
// SadBlockMatcher calls this only where cv::checkHardwareSupport(CV_CPU_AVX2) says the CPU has it.
//
// Every header with code shared by other files is included before the target switch, so inline
// functions the linker may merge across files are never AVX2 code; only OpenCV's intrinsics
// (in their own hal_AVX2 namespace, OpenCV's dispatch convention) and our kernels, which have
// internal linkage, are compiled for AVX2.
#include "core/stereo/sad/SadBlockBand.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <climits>
#include <cstdlib>
#include <vector>

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX2__)
#define STEREOAVOID_SAD_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2,fma,f16c,popcnt,bmi,bmi2,lzcnt")
#include <immintrin.h>
// The target pragma does not define __AVX2__, which simd_intrinsics.hpp looks for: say it here.
#undef CV_AVX2
#define CV_AVX2 1
#define CV_CPU_DISPATCH_MODE AVX2
#include <opencv2/core/simd_intrinsics.hpp>
#include "core/stereo/sad/SadBlockKernel.h"

namespace stereoavoid {

static_assert(VectorKernel::kChunk == 32, "the AVX2 kernel works on 32-byte vectors");

void matchSadBandAvx2(const SadBlockBand &band) { matchBand<VectorKernel>(band); }

} // namespace stereoavoid
#pragma GCC pop_options
#endif

namespace stereoavoid {

#ifdef STEREOAVOID_SAD_AVX2
bool sadAvx2Built() { return true; }
#else
// Not x86-64 with GCC, or the whole build is AVX2 already (then the baseline kernel is it).
bool sadAvx2Built() { return false; }
void matchSadBandAvx2(const SadBlockBand &band) { matchSadBandBaseline(band); }
#endif

} // namespace stereoavoid
