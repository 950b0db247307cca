# keel_platform (hosted Linux): stdio console, exit(), CLOCK_MONOTONIC.
add_library(keel_platform STATIC port.c)
target_include_directories(keel_platform PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_compile_options(keel_platform PRIVATE -Wall -Wextra -Werror)
add_library(keel::platform ALIAS keel_platform)
