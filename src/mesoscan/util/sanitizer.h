// LeakSanitizer and third-party device libraries. SDL's video drivers,
// libgphoto2's camera and port modules and OpenCV's video backends keep
// allocations in global state they never free, made from modules they
// dlopen and later unload, so LeakSanitizer reports them as "<unknown
// module>" and no suppression by library name can match them. Their
// initialisation runs inside a ThirdPartyInit scope: what is allocated there
// is not reported. Outside sanitizer builds it does nothing.
#pragma once

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(leak_sanitizer)
#define MESOSCAN_LSAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define MESOSCAN_LSAN 1
#endif

#ifdef MESOSCAN_LSAN
#include <sanitizer/lsan_interface.h>
#endif

namespace mesoscan {

class ThirdPartyInit {
 public:
#ifdef MESOSCAN_LSAN
  ThirdPartyInit() { __lsan_disable(); }
  ~ThirdPartyInit() { __lsan_enable(); }
#else
  ThirdPartyInit() {}
#endif
  ThirdPartyInit(const ThirdPartyInit&) = delete;
  ThirdPartyInit& operator=(const ThirdPartyInit&) = delete;
};

}  // namespace mesoscan
