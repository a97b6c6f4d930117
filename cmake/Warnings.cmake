add_library(flexgrip_warnings INTERFACE)
target_compile_options(flexgrip_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wno-restrict)  # GCC 12 false positives on std::string concatenation
add_library(flexgrip::warnings ALIAS flexgrip_warnings)

# A build for this machine's CPU (AVX-512/FMA here; docs/performance.md compares it with the
# portable one). Off by default so that packages and CI binaries run on any x86-64.
option(FLEXGRIP_NATIVE "Compile for the building machine's CPU (-march=native)" OFF)
if(FLEXGRIP_NATIVE)
  add_compile_options(-march=native)
endif()

# Sanitizer build: cmake --preset asan
option(FLEXGRIP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(FLEXGRIP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
