cmake_minimum_required(VERSION 3.22)
# cmake -DINSTANCES=<wbc*.bin> -DREFS=<wbc*_ref.bin> -DCOUNT=<k> -DNAME=<c identifier>
#       -DOUT=<file.cpp> -P embed_qp_fixtures.cmake
# Build-time host tool: copies the header and the first COUNT records of a WBC QP instance file
# (magic WBCQP02) and of its reference file (WBCREF1), byte for byte, into C arrays so a firmware
# image can solve them without a file system (../shared/qp/FORMAT.md §2-3). Nothing large is
# committed: the arrays are generated into the build tree. Written in CMake so that it runs in
# cross builds, where no host compiler is configured.

# Little-endian int32 at byte offset off of file f.
function(_keel_read_i32 f off out)
  file(READ "${f}" hex OFFSET ${off} LIMIT 4 HEX)
  string(LENGTH "${hex}" len)
  if(NOT len EQUAL 8)
    message(FATAL_ERROR "${f}: short read at offset ${off}")
  endif()
  string(SUBSTRING "${hex}" 6 2 b3)
  string(SUBSTRING "${hex}" 4 2 b2)
  string(SUBSTRING "${hex}" 2 2 b1)
  string(SUBSTRING "${hex}" 0 2 b0)
  math(EXPR v "0x${b3}${b2}${b1}${b0}")
  if(v GREATER 2147483647)
    math(EXPR v "${v} - 4294967296")
  endif()
  set(${out} ${v} PARENT_SCOPE)
endfunction()

# Byte length of a CSR block of r rows starting at off: rowptr[r+1], col[nnz], val[nnz].
function(_keel_csr_bytes f off r out)
  math(EXPR p "${off} + 4 * ${r}")
  _keel_read_i32("${f}" ${p} nnz)
  if(nnz LESS 0)
    message(FATAL_ERROR "${f}: negative nnz at ${p}")
  endif()
  math(EXPR b "4 * (${r} + 1) + 12 * ${nnz}")
  set(${out} ${b} PARENT_SCOPE)
endfunction()

function(_keel_emit_array f bytes name out_var)
  file(READ "${f}" hex LIMIT ${bytes} HEX)
  string(LENGTH "${hex}" len)
  math(EXPR want "2 * ${bytes}")
  if(NOT len EQUAL want)
    message(FATAL_ERROR "${f}: expected ${bytes} bytes, read ${len} hex digits")
  endif()
  # 32 bytes per line (CMake regexes have no {n} quantifier: build the pattern).
  string(REPEAT "[0-9a-f]" 64 line_pat)
  string(REGEX REPLACE "(${line_pat})" "\\1\n    " hex "${hex}")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," body "${hex}")
  set(${out_var} "alignas(8) extern const unsigned char ${name}[${bytes}] = {\n    ${body}\n};\n"
      PARENT_SCOPE)
endfunction()

foreach(v INSTANCES REFS COUNT NAME OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "embed_qp_fixtures: -D${v}= is required")
  endif()
endforeach()

file(READ "${INSTANCES}" magic LIMIT 8 HEX)
if(NOT magic STREQUAL "5742435150303200")  # "WBCQP02\0"
  message(FATAL_ERROR "${INSTANCES}: not a WBCQP02 file")
endif()
_keel_read_i32("${INSTANCES}" 8 n)
_keel_read_i32("${INSTANCES}" 12 neq)
_keel_read_i32("${INSTANCES}" 16 nin)
_keel_read_i32("${INSTANCES}" 20 ninst)
if(COUNT GREATER ninst)
  message(FATAL_ERROR "${INSTANCES} has ${ninst} instances, ${COUNT} requested")
endif()

# Walk COUNT records: CSR(H) g, CSR(Aeq) beq, CSR(C) l u lb ub.
set(off 40)
foreach(k RANGE 1 ${COUNT})
  _keel_csr_bytes("${INSTANCES}" ${off} ${n} b)
  math(EXPR off "${off} + ${b} + 8 * ${n}")
  _keel_csr_bytes("${INSTANCES}" ${off} ${neq} b)
  math(EXPR off "${off} + ${b} + 8 * ${neq}")
  _keel_csr_bytes("${INSTANCES}" ${off} ${nin} b)
  math(EXPR off "${off} + ${b} + 16 * ${nin} + 16 * ${n}")
endforeach()
set(inst_bytes ${off})

file(READ "${REFS}" rmagic LIMIT 8 HEX)
if(NOT rmagic STREQUAL "5742435245463100")  # "WBCREF1\0"
  message(FATAL_ERROR "${REFS}: not a WBCREF1 file")
endif()
math(EXPR ref_bytes "24 + ${COUNT} * 8 * (2 * ${n} + ${neq} + ${nin} + 5)")

_keel_emit_array("${INSTANCES}" ${inst_bytes} ${NAME}_instances inst_array)
_keel_emit_array("${REFS}" ${ref_bytes} ${NAME}_refs ref_array)
get_filename_component(iname "${INSTANCES}" NAME)
get_filename_component(rname "${REFS}" NAME)
file(WRITE "${OUT}.tmp"
"// GENERATED at build time by cmake/scripts/embed_qp_fixtures.cmake: do not edit, do not commit.
// ${iname} (n=${n}, n_eq=${neq}, n_in=${nin}) header + records 0..${COUNT}-1, and ${rname}.
#include <cstdint>
namespace keel::firmware::fixtures {
extern const int ${NAME}_count = ${COUNT};
extern const std::uint32_t ${NAME}_instances_size = ${inst_bytes};
${inst_array}${ref_array}}  // namespace keel::firmware::fixtures
")
file(RENAME "${OUT}.tmp" "${OUT}")
message(STATUS "embedded ${COUNT} of ${ninst} instances of ${iname}: ${inst_bytes} + ${ref_bytes} bytes")
