add_library(flexgrip_warnings INTERFACE)
target_compile_options(flexgrip_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wno-restrict)  # GCC 12 false positives on std::string concatenation
add_library(flexgrip::warnings ALIAS flexgrip_warnings)

# Sanitizer build: cmake --preset asan
option(FLEXGRIP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(FLEXGRIP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
