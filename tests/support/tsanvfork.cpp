// SPDX-License-Identifier: BSD-3-Clause
// Linked into the tests that start the coilpilot executable with QProcess while other threads
// run (the device emulators, the console's control thread). Under ThreadSanitizer only; an
// empty file otherwise.
//
// Why: Qt 6.4's QProcess starts its child with clone(CLONE_VM | CLONE_VFORK), a vfork: the
// child borrows the parent's memory and thread until it execs a moment later. GCC 12's
// ThreadSanitizer intercepts clone() and treats every call as a fork(): in the child it runs
// its after-fork step, which, in memory the parent shares, marks the parent's other threads
// dead and sets its "forked while multi-threaded" flag. The parent's next pthread_create then
// dies ("starting new threads after multi-threaded fork is not supported"), and with
// die_after_fork=0 it would go on with its main thread ignored, checking nothing.
//
// What this does: a vfork-like clone (CLONE_VM and CLONE_VFORK, not a thread) goes straight to
// glibc's clone, past TSan's interceptor; every other clone goes on to the interceptor as
// before. That is what a vfork is: the parent thread is suspended, so for TSan the child's few
// calls before exec are the parent thread's own, in its own memory.
#if defined(__SANITIZE_THREAD__)
#include <dlfcn.h>
#include <sched.h>
#include <sys/types.h>

#include <cstdarg>

namespace {

using Clone = int (*)(int (*)(void *), void *, int, void *, ...);

Clone glibcClone()
{
    void *libc = dlopen("libc.so.6", RTLD_NOW | RTLD_NOLOAD);
    return libc ? reinterpret_cast<Clone>(dlsym(libc, "clone")) : nullptr;
}

const Clone viaGlibc = glibcClone();
const Clone viaTsan = reinterpret_cast<Clone>(dlsym(RTLD_NEXT, "clone"));

} // namespace

extern "C" int clone(int (*fn)(void *), void *stack, int flags, void *arg, ...)
{
    // glibc's clone takes three more arguments, used only as the flags say.
    va_list more;
    va_start(more, arg);
    pid_t *parentTid = va_arg(more, pid_t *);
    void *tls = va_arg(more, void *);
    pid_t *childTid = va_arg(more, pid_t *);
    va_end(more);
    const bool vfork = (flags & (CLONE_VM | CLONE_VFORK)) == (CLONE_VM | CLONE_VFORK) && !(flags & CLONE_THREAD);
    const Clone target = vfork && viaGlibc ? viaGlibc : viaTsan;
    return target(fn, stack, flags, arg, parentTid, tls, childTid);
}
#endif
