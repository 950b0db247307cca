# keel_add_robot(NAME <name> URDF <file> [SPEC <file>])
#
# Generates the dynamics of a robot at build time with keel-codegen (regenerated whenever the
# URDF, the spec or keel-codegen change) and builds the static library keel_<name> (alias
# keel::<name>): namespace keel::<name>, headers <name>_model.hpp and <name>_dynamics.hpp.
# When the command keel_add_robot_parity_test exists (Keel's host tests define it), it also
# registers that robot's Simbody parity test:
#   keel_add_robot_parity_test(NAME <name> URDF <file> TARGET keel_<name>)
# Works from a Keel checkout (add_subdirectory) and from an installed Keel (find_package(keel)).
include_guard(GLOBAL)

# KEEL_DYNAMICS_ARCH_FLAGS: extra instruction-set flags for the generated dynamics libraries only
# (e.g. "-mavx2" on an x86-64 host). Empty by default: portable binaries.
# ABI-safe: keel::deterministic defines EIGEN_DONT_VECTORIZE, which sets Eigen's static alignment
# to 0 whatever the ISA, so Data<S> has the same layout in every TU. On the G1 the VEX (3-operand)
# encoding removes ~20 % of the instructions of the body-local recursions (register copies), and
# -mavx2 gave bitwise the default build's results (every output of update/rnea/crba/nle on 1000
# states). Do NOT use -march=native or -mfma: GCC 12's SLP vectoriser then emits vfmaddsub in the
# G1 code despite -ffp-contract=off, and the results are no longer bitwise.
set(KEEL_DYNAMICS_ARCH_FLAGS "" CACHE STRING "Extra ISA flags for the generated dynamics (e.g. -mavx2); empty = portable")
function(keel_apply_dynamics_arch_flags target)
  if(KEEL_DYNAMICS_ARCH_FLAGS AND NOT CMAKE_CROSSCOMPILING)
    if(DEFINED KEEL_DETERMINISTIC AND NOT KEEL_DETERMINISTIC)
      message(FATAL_ERROR "KEEL_DYNAMICS_ARCH_FLAGS needs KEEL_DETERMINISTIC=ON (EIGEN_DONT_VECTORIZE keeps the ABI)")
    endif()
    separate_arguments(flags NATIVE_COMMAND "${KEEL_DYNAMICS_ARCH_FLAGS}")
    target_compile_options(${target} PRIVATE ${flags})
  endif()
endfunction()

function(keel_add_robot)
  cmake_parse_arguments(R "" "NAME;URDF;SPEC" "" ${ARGN})
  if(NOT R_NAME OR NOT R_URDF)
    message(FATAL_ERROR "keel_add_robot: NAME and URDF are required")
  endif()
  if(NOT R_NAME MATCHES "^[A-Za-z_][A-Za-z0-9_]*$")
    message(FATAL_ERROR "keel_add_robot: NAME '${R_NAME}' must be a C++ identifier")
  endif()
  get_filename_component(urdf "${R_URDF}" ABSOLUTE)
  set(spec_args "")
  set(spec_dep "")
  if(R_SPEC)
    get_filename_component(spec "${R_SPEC}" ABSOLUTE)
    set(spec_args --spec "${spec}")
    set(spec_dep "${spec}")
  endif()
  if(TARGET keel-codegen)
    set(codegen keel-codegen)
  elseif(TARGET keel::codegen)
    set(codegen keel::codegen)
  else()
    message(FATAL_ERROR "keel_add_robot: keel-codegen is not available (build Keel with KEEL_BUILD_CODEGEN=ON)")
  endif()
  set(out "${CMAKE_CURRENT_BINARY_DIR}/keel_generated/${R_NAME}")
  set(files "${out}/${R_NAME}_model.hpp" "${out}/${R_NAME}_dynamics.hpp" "${out}/${R_NAME}_dynamics.cpp")
  add_custom_command(
    OUTPUT ${files}
    COMMAND $<TARGET_FILE:${codegen}> --urdf "${urdf}" ${spec_args} --name ${R_NAME} --out "${out}"
    DEPENDS "${urdf}" ${spec_dep} ${codegen}
    COMMENT "keel-codegen: ${R_NAME} from ${R_URDF}"
    VERBATIM)
  add_library(keel_${R_NAME} STATIC "${out}/${R_NAME}_dynamics.cpp")
  add_library(keel::${R_NAME} ALIAS keel_${R_NAME})
  target_include_directories(keel_${R_NAME} PUBLIC "${out}")
  # keel::deterministic is PUBLIC: EIGEN_DONT_VECTORIZE must be seen by every user of the headers.
  target_link_libraries(keel_${R_NAME} PUBLIC keel::firmware keel::deterministic PRIVATE keel::firmware_flags)
  keel_apply_dynamics_arch_flags(keel_${R_NAME})
  if(COMMAND keel_add_robot_parity_test)
    keel_add_robot_parity_test(NAME ${R_NAME} URDF "${urdf}" TARGET keel_${R_NAME})
  endif()
endfunction()
