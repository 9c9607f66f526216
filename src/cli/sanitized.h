#pragma once
// CT_SANITIZED: 1 when a sanitizer owns the heap and checks the process at exit (ASan, TSan,
// MSan). Process-level shortcuts (huge_pages.h, fast_exit.h) stand aside then: the sanitizer's
// allocator ignores glibc's tunables, and its leak check runs only at a normal exit.

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CT_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define CT_SANITIZED 1
#endif
#endif
#ifndef CT_SANITIZED
#define CT_SANITIZED 0
#endif
