// QUADTUNE_FLATTEN: inline every call inside a function (the GCC/Clang `flatten` attribute),
// for the Jet hot paths: the RK4 step and each law's Jet update, where otherwise each Eigen
// kernel over a Jet's derivative parts is an out-of-line call.
//
// Off without optimisation and under AddressSanitizer: inlining a whole Jet mission into one
// instrumented function takes the compiler tens of minutes and buys nothing there.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define QUADTUNE_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define QUADTUNE_ADDRESS_SANITIZER 1
#endif
#endif

#if defined(__OPTIMIZE__) && !defined(QUADTUNE_ADDRESS_SANITIZER)
#define QUADTUNE_FLATTEN [[gnu::flatten]]
#else
#define QUADTUNE_FLATTEN
#endif
