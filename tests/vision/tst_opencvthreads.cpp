// SPDX-License-Identifier: BSD-3-Clause
// Under ThreadSanitizer, OpenCV runs single-threaded (core/vision/opencvthreads.cpp): its TBB
// workers are invisible to TSan, and their hand-off would be reported as races.
#include <opencv2/core/utility.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

TEST(OpenCvThreads, ParallelForStaysOnTheCallingThreadUnderTsan)
{
    constexpr int n = 4096;
    const std::thread::id caller = std::this_thread::get_id();
    std::vector<std::atomic<int>> visits(n);
    std::atomic<int> elsewhere{0};
    // Enough work per element that a multi-threaded OpenCV would hand stripes to its workers.
    cv::parallel_for_(cv::Range(0, n), [&](const cv::Range &r) {
        if (std::this_thread::get_id() != caller)
            elsewhere.fetch_add(r.size());
        for (int i = r.start; i < r.end; ++i) {
            double x = 0;
            for (int k = 0; k < 2000; ++k)
                x += k * 1e-9;
            visits[i].fetch_add(x > 0 ? 1 : 0);
        }
    });
    for (int i = 0; i < n; ++i)
        ASSERT_EQ(visits[i].load(), 1) << "element " << i;
#if defined(__SANITIZE_THREAD__)
    EXPECT_EQ(cv::getNumThreads(), 1);
    EXPECT_EQ(elsewhere.load(), 0) << "elements run on OpenCV's worker threads";
#endif
}
