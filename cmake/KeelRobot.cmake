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

# KEEL_ARCH_FLAGS: extra ISA flags for Keel's compute kernels in native (not cross) builds: the
# generated dynamics libraries, the QP solver (keel_qp) and the host tests' controller
# instantiations (keel_test_controllers: keel-sim, the tick bench, the timing gate). The rest of
# the build (tests, Simbody code, the loop runtime) keeps the project's flags.
#   auto (default)  native x86-64 builds: -mavx2 when the build machine's CPU and OS support AVX2
#                   (a probe is run at configure time, result cached in KEEL_HOST_HAS_AVX2); the
#                   generated dynamics also get GCC's SLP and loop vectorisers off
#                   (-fno-tree-slp-vectorize -fno-tree-loop-vectorize; clang: -fno-slp-vectorize
#                   -fno-vectorize) and, with GCC, temporary expression replacement off
#                   (-fno-tree-ter); the QP solver and the controllers keep all three on.
#                   Cross builds, other CPUs, KEEL_DETERMINISTIC=OFF: nothing.
#   none            nothing: the flags of the rest of the build (portable x86-64 baseline binaries)
#   anything else   used as given (e.g. "-mavx2"), for all three; not applied when cross-compiling.
# Why, generated dynamics (keel_dynamics_bench medians, G1, GCC 12 -O3, pinned, Intel Xeon 2.6 GHz
# VM, 2026-12-15): the straight-line body recursions are long SSA chains with far more live values
# than registers. The VEX (3-operand) encoding of -mavx2 removes the register copies of SSE2's
# destructive 2-operand form (rnea 11.5 k -> 8.9 k instructions, crba 12.9 k -> 9.9 k); the SLP
# vectoriser packs pairs of scalar chains into vectors and pays for it in shuffles: with it on,
# -mavx2 made centerOfMass 6 % and centerOfMassDrift 11 % slower. With both (auto) against none:
# crba 1.59 -> 0.93 us, centerOfMass 0.86 -> 0.68, frameJacobians4 0.93 -> 0.78,
# frameJacobianDrifts4 1.01 -> 0.89, centroidalMap 1.89 -> 1.27, centroidalMomentum 3.14 -> 2.66,
# fused update 4.89 -> 4.34; rnea (1.15) and nonLinearEffects (1.15) unchanged.
# Why, QP solver and controllers (callgrind, 2026-12-17): the solver's loops (four-accumulator
# dots, axpys, the triangular solves) are vectorised by SLP into 4-wide AVX lanes in the same
# fixed order; instructions per solve on ../shared/qp: traj A warm 243 k -> 203 k, switch warm
# 275 k -> 231 k, hard 2.84 M -> 2.28 M (-16...-20 %), solution files byte-identical; the G1 tick
# (tick gate) 448 k -> 387 k instructions in double support, 782 k -> 658 k at a contact switch.
# Why the loop vectoriser is off in the generated dynamics (2026-12-16): their few loops (the
# CRBA's subtree-block walks, Ag's joint columns, the frame Jacobians' runs of joints) exist to
# shrink the code that update() streams per call; GCC vectorised them across columns behind a
# run-time alias check (d vs w), i.e. two copies each: G1 frameJacobians 22.0 kB with the loops
# vectorised vs 10.4 kB without, centroidalMapLocal2 56.0 vs 52.6 kB; fused update 3.73 -> 3.47 us
# (medians of 6 interleaved rounds; +0.3 k instructions). Cross builds: not applied (unmeasured).
# Why -fno-tree-ter in the generated dynamics (2026-12-16; figures and method in codegen/README.md,
# "Eighth step"): TER folds single-use SSA temporaries back into expression trees when GCC leaves
# SSA; on the straight-line passes that stretches live ranges across the whole folded tree, and
# with 16 vector registers the allocator spills. Without it the G1 fused update is 7 % faster and
# A + Adot v 25 %, bitwise the same outputs. Not applied where it was measured to gain nothing:
# SSE2-only builds, the Cortex-M7 (object size unchanged), the QP solver and the controllers
# (tick +0.5 % instructions, no faster).
# Results stay bitwise: no FMA (-mavx2 does not imply -mfma; -ffp-contract=off), no reassociation,
# only the encoding and the vector packing change. host_tests/codegen's reference vectors and the
# aarch64 torque hash (keel_timing_torque_hash_vs_host) compare the host build with the cross
# builds bitwise. ABI-safe: keel::deterministic defines EIGEN_DONT_VECTORIZE, which sets Eigen's
# static alignment to 0 whatever the ISA, so Data<S> has the same layout in every TU.
# Binaries built with auto run on the build machine's CPU class: for host binaries that must run
# on any x86-64 (or an installed keel_qp linked elsewhere), configure with KEEL_ARCH_FLAGS=none.
# Do NOT use -march=native or -mfma: GCC 12's SLP vectoriser then emits vfmaddsub in the G1 code
# despite -ffp-contract=off, and the results are no longer bitwise.
set(KEEL_ARCH_FLAGS "auto" CACHE STRING
    "Extra ISA flags for the generated dynamics, the QP solver and the host controllers: auto (AVX2 if the build machine has it), none, or flags")

# keel_resolve_arch_flags(<out>): the ISA flags of KEEL_ARCH_FLAGS for this build (maybe empty).
function(keel_resolve_arch_flags out)
  set(flags "")
  if(KEEL_ARCH_FLAGS STREQUAL "auto")
    if(NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$"
       AND CMAKE_CXX_COMPILER_ID MATCHES "^(GNU|Clang)$" AND NOT (DEFINED KEEL_DETERMINISTIC AND NOT KEEL_DETERMINISTIC))
      if(NOT DEFINED KEEL_HOST_HAS_AVX2)
        set(probe_dir "${CMAKE_BINARY_DIR}/CMakeFiles/keel_avx2_probe")
        file(WRITE "${probe_dir}/probe.cpp"
             "int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") ? 0 : 1; }\n")
        try_run(run_rc compile_ok "${probe_dir}" "${probe_dir}/probe.cpp" COMPILE_DEFINITIONS -mavx2)
        if(compile_ok AND "${run_rc}" STREQUAL "0")
          set(has ON)
        else()
          set(has OFF)
        endif()
        set(KEEL_HOST_HAS_AVX2 ${has} CACHE BOOL "The build machine's CPU and OS support AVX2 (probed once)")
        message(STATUS "Keel: build machine supports AVX2: ${has}")
      endif()
      if(KEEL_HOST_HAS_AVX2)
        list(APPEND flags -mavx2)
      endif()
    endif()
  elseif(NOT KEEL_ARCH_FLAGS STREQUAL "none" AND KEEL_ARCH_FLAGS AND NOT CMAKE_CROSSCOMPILING)
    if(DEFINED KEEL_DETERMINISTIC AND NOT KEEL_DETERMINISTIC)
      message(FATAL_ERROR "KEEL_ARCH_FLAGS needs KEEL_DETERMINISTIC=ON (EIGEN_DONT_VECTORIZE keeps the ABI)")
    endif()
    separate_arguments(flags NATIVE_COMMAND "${KEEL_ARCH_FLAGS}")
  endif()
  set(${out} "${flags}" PARENT_SCOPE)
endfunction()

# keel_arch_isa(<out>): "avx2" when the resolved flags contain -mavx2, else "baseline" (the key of
# the tick gate's budget column, host_tests/timing/instruction_budgets.txt).
function(keel_arch_isa out)
  keel_resolve_arch_flags(flags)
  if("-mavx2" IN_LIST flags)
    set(${out} avx2 PARENT_SCOPE)
  else()
    set(${out} baseline PARENT_SCOPE)
  endif()
endfunction()

# keel_apply_arch_flags(<target>): KEEL_ARCH_FLAGS on a QP or controller target.
function(keel_apply_arch_flags target)
  keel_resolve_arch_flags(flags)
  if(flags)
    target_compile_options(${target} PRIVATE ${flags})
  endif()
endfunction()

# keel_apply_dynamics_arch_flags(<target>): KEEL_ARCH_FLAGS on a generated dynamics library, with
# the SLP and loop vectorisers off under auto (see above).
function(keel_apply_dynamics_arch_flags target)
  keel_resolve_arch_flags(flags)
  if(flags AND KEEL_ARCH_FLAGS STREQUAL "auto")
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      list(APPEND flags -fno-tree-slp-vectorize -fno-tree-loop-vectorize -fno-tree-ter)
    else()
      list(APPEND flags -fno-slp-vectorize -fno-vectorize)
    endif()
  endif()
  if(flags)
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
