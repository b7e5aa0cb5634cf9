# Project-wide compiler flags as INTERFACE targets: every target of ours links
# asymov::warnings; third-party headers are included as SYSTEM so they never trip them.
add_library(asymov_warnings INTERFACE)
add_library(asymov::warnings ALIAS asymov_warnings)
target_compile_options(asymov_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual -Wimplicit-fallthrough)
if(ASYMOV_WERROR)
  target_compile_options(asymov_warnings INTERFACE -Werror)
endif()

if(ASYMOV_SANITIZE)
  target_compile_options(asymov_warnings INTERFACE -fsanitize=${ASYMOV_SANITIZE}
                         -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(asymov_warnings INTERFACE -fsanitize=${ASYMOV_SANITIZE})
endif()
