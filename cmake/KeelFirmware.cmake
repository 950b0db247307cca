# Helpers for Keel firmware images (host_tests/firmware/): link-time no-heap proof, exception/RTTI symbol
# check, size and stack reports, and the cross-target replay comparison.
include_guard(GLOBAL)

set(KEEL_CMAKE_SCRIPTS_DIR ${CMAKE_CURRENT_LIST_DIR}/scripts)

# Every allocator entry point. `-Wl,--wrap=SYM` redirects each undefined reference to SYM in the
# linked objects and static archives to __wrap_SYM, which nothing defines: any use fails the link
# ("undefined reference to `__wrap_malloc'") and the linker names the calling function.
#   C / POSIX:           malloc free calloc realloc reallocarray memalign aligned_alloc
#                        posix_memalign valloc pvalloc strdup strndup
#   newlib reentrant:    _malloc_r _free_r _calloc_r _realloc_r _memalign_r
#   break:               sbrk _sbrk _sbrk_r brk
#   operator new/new[]:  size_t is `unsigned int` (j) on Cortex-M, `unsigned long` (m) on 64-bit;
#                        plain, nothrow, align_val_t, align_val_t + nothrow
#   operator delete/[]:  plain, sized, nothrow, aligned, sized + aligned, aligned + nothrow
# On Linux this covers the objects and static archives Keel links; the internals of the shared C
# library are outside it (glibc's own stdio may allocate); on Cortex-M everything is static, so
# newlib is covered too.
set(KEEL_HEAP_SYMBOLS
  malloc free calloc realloc reallocarray memalign aligned_alloc posix_memalign valloc pvalloc
  strdup strndup
  _malloc_r _free_r _calloc_r _realloc_r _memalign_r
  sbrk _sbrk _sbrk_r brk)
foreach(sz j m)
  foreach(op nw na)
    list(APPEND KEEL_HEAP_SYMBOLS
      _Z${op}${sz} _Z${op}${sz}RKSt9nothrow_t
      _Z${op}${sz}St11align_val_t _Z${op}${sz}St11align_val_tRKSt9nothrow_t)
  endforeach()
  foreach(op dl da)
    list(APPEND KEEL_HEAP_SYMBOLS _Z${op}Pv${sz} _Z${op}Pv${sz}St11align_val_t)
  endforeach()
endforeach()
foreach(op dl da)
  list(APPEND KEEL_HEAP_SYMBOLS
    _Z${op}Pv _Z${op}PvRKSt9nothrow_t _Z${op}PvSt11align_val_t _Z${op}PvSt11align_val_tRKSt9nothrow_t)
endforeach()

# keel_forbid_heap(<target>): wrap every symbol above, without definitions.
function(keel_forbid_heap target)
  set(opts)
  foreach(sym IN LISTS KEEL_HEAP_SYMBOLS)
    list(APPEND opts "LINKER:--wrap=${sym}")
  endforeach()
  target_link_options(${target} PRIVATE ${opts})
endfunction()

# Regex (ERE) of symbols that must not appear in a final image: exception runtime, unwinder,
# typeinfo objects and names, and (a second line of defence) the allocators.
set(KEEL_FORBIDDEN_SYMBOLS_REGEX
  "^(__cxa_throw|__cxa_rethrow|__cxa_allocate_exception|__cxa_free_exception|__cxa_begin_catch|__cxa_end_catch|__gxx_personality_v0|__gxx_personality_sj0|_Unwind_.*|__aeabi_unwind_cpp_pr[0-9]|_ZTI.*|_ZTS.*|__wrap_.*|malloc|free|calloc|realloc|_malloc_r|_free_r|_calloc_r|_realloc_r|_sbrk|_sbrk_r|sbrk|_Zn[wa].*|_Zd[la].*)$")

# keel_add_symbol_check(<test-name> FILES <image-or-objects>... [EXPECT_FORBIDDEN <sym>...])
# Without EXPECT_FORBIDDEN the test passes iff no symbol matches; with it (negative tests) the
# test passes iff every listed symbol is reported.
function(keel_add_symbol_check name)
  cmake_parse_arguments(S "" "" "FILES;EXPECT_FORBIDDEN" ${ARGN})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DFILES=${S_FILES}"
            "-DREGEX=${KEEL_FORBIDDEN_SYMBOLS_REGEX}" "-DEXPECT_FORBIDDEN=${S_EXPECT_FORBIDDEN}"
            -P ${KEEL_CMAKE_SCRIPTS_DIR}/check_symbols.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "firmware;no_heap")
endfunction()
