#pragma once
/// @file
/// Whether this test binary was built under a sanitizer (scripts/dev test --asan / --tsan,
/// docs/reliability.md), for the few checks whose meaning a sanitizer changes. The ctxsar binary
/// a test drives is built in the same folder, so it is instrumented alike.

// GCC defines __SANITIZE_ADDRESS__ / __SANITIZE_THREAD__; clang answers __has_feature (which
// GCC 12 lacks).
#if defined(__has_feature)
#define CTXSAR_HAS_FEATURE(x) __has_feature(x)
#else
#define CTXSAR_HAS_FEATURE(x) 0
#endif

namespace ctxsar::test {

#if defined(__SANITIZE_ADDRESS__) || CTXSAR_HAS_FEATURE(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif

#if defined(__SANITIZE_THREAD__) || CTXSAR_HAS_FEATURE(thread_sanitizer)
inline constexpr bool kThreadSanitizer = true;
#else
inline constexpr bool kThreadSanitizer = false;
#endif

}  // namespace ctxsar::test

#undef CTXSAR_HAS_FEATURE
