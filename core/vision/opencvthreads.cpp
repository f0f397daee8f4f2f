// SPDX-License-Identifier: BSD-3-Clause
// Under ThreadSanitizer (the tsan preset), OpenCV runs single-threaded. Every executable that
// links the vision library links this object (core/vision/CMakeLists.txt), so it applies
// before main, before any OpenCV call, in the tests, the console and the command line alike.
//
// Why: Debian's OpenCV 4.6 runs parallel_for_ (cvtColor, GaussianBlur, warpPerspective,
// remap...) on Intel TBB, and neither is built with ThreadSanitizer. TBB's hand-off of the
// stripes to its workers and back is invisible to it, so the main thread's reads of a
// Mat that a worker filled (and of its stack, reused after the call) are reported as races.
// They are not: parallel_for_ returns only after every stripe is done.
//
// setNumThreads(1) really makes parallel_for_ serial: OpenCV forks only while its thread
// count is < 0 (the default) or > 1, and otherwise runs the body on the calling thread
// (modules/core/src/parallel.cpp, parallel_for_impl; checked by
// OpenCvThreads.ParallelForStaysOnTheCallingThreadUnderTsan). OPENCV_FOR_THREADS_NUM=1 does
// not: it only sizes TBB's arena and leaves the count at -1, so TBB still forks.
//
// Our code does not rely on OpenCV's threads for correctness, only for speed: results are the
// same with one thread. Builds without ThreadSanitizer are unchanged.

#if defined(__SANITIZE_THREAD__)
#include <opencv2/core/utility.hpp>

namespace {

const bool openCvSingleThreaded = [] {
    cv::setNumThreads(1);
    return true;
}();

} // namespace
#endif
