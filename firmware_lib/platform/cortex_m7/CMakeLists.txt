# keel_platform (Cortex-M7, mps2-an500): startup, linker script, semihosting port, counters.
add_library(keel_platform STATIC startup.c semihosting.c port.c counters.c)
target_include_directories(keel_platform PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Keep the startup copy loops as loops (no memcpy/memset before .data/.bss exist), no FP code.
set_source_files_properties(startup.c PROPERTIES COMPILE_OPTIONS "-fno-tree-loop-distribute-patterns")
target_compile_options(keel_platform PRIVATE -Wall -Wextra -Werror)
set(KEEL_M7_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)
target_link_options(keel_platform INTERFACE -T${KEEL_M7_LINKER_SCRIPT}
  # Startup objects are only referenced from the vector table: keep them when linked from a .a.
  -Wl,--undefined=keel_vector_table)
set_property(TARGET keel_platform APPEND PROPERTY INTERFACE_LINK_DEPENDS ${KEEL_M7_LINKER_SCRIPT})
add_library(keel::platform ALIAS keel_platform)
