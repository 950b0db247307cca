# Negative tests: each shows that one of the firmware checks can fail.
#
# The two images below are EXCLUDE_FROM_ALL; their tests build them in a nested
# `cmake --build` and pass only if the link fails for the expected reason. RESOURCE_LOCK keeps
# the nested builds from running concurrently in the same tree.
foreach(what malloc operator_new)
  set(exe keel-negative-${what})
  add_executable(${exe} EXCLUDE_FROM_ALL calls_${what}.cpp)
  target_link_libraries(${exe} PRIVATE keel::platform keel::firmware_flags)
  keel_forbid_heap(${exe})
  add_test(NAME keel.firmware.negative.${what}_fails_to_link
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${exe})
  set_tests_properties(keel.firmware.negative.${what}_fails_to_link PROPERTIES
    LABELS "firmware;no_heap" RESOURCE_LOCK keel_nested_build
    PASS_REGULAR_EXPRESSION "undefined reference to `__wrap_(malloc|_Znw[jm])'")
endforeach()

add_library(keel_negative_rtti OBJECT has_rtti_and_throw.cpp)
target_compile_options(keel_negative_rtti PRIVATE -fexceptions -frtti)
# The check must report exactly these symbols on this object (not merely fail).
keel_add_symbol_check(keel.firmware.negative.symbol_check_finds_rtti_and_throw
  FILES $<TARGET_OBJECTS:keel_negative_rtti> EXPECT_FORBIDDEN "__cxa_throw;_ZTI16KeelNegativeBase;_ZTS16KeelNegativeBase")
