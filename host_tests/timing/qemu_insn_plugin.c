/* keel_qemu_insn: a QEMU TCG plugin that counts the guest instructions executed between marks,
 * so that a cross build's G1 tick can be counted the way callgrind counts the host's
 * (keel_g1_tick_count measure; target keel_aarch64_tick_count, host_tests/timing/CMakeLists.txt).
 *
 * It is a host shared object loaded by qemu-user:
 *   qemu-aarch64 -L /usr/aarch64-linux-gnu -plugin libkeel_qemu_insn.so,out=marks.txt PROGRAM ...
 *
 * Counting: every translated block adds its instruction count to one 64-bit counter when it is
 * entered (an inline add, no callback per block). That is exact for straight-line compute code;
 * a block left early by a fault or a signal would be over-counted, which the measured code does
 * not do.
 * Marks: the guest executes the architectural no-op HINT #100 (A64 encoding 0xD5032C9F, an
 * unallocated hint: it executes as NOP on hardware and in QEMU). Every time one executes, the
 * plugin writes "mark <ordinal> <count>" to the output file (default: stderr); the guest counts
 * its own marks, so the two sides are joined by ordinal, not by the order of two streams. The
 * count at a mark includes the whole block the mark starts (the marking function is
 * `hint #100; ret`), so two marks around an empty region differ by a constant, which the
 * measuring program calibrates and subtracts.
 *
 * The declarations below are the part of QEMU's plugin API (docs/devel/tcg-plugins.rst, plugin
 * API version 1, QEMU 7.2 as in Debian 12) that this plugin uses, written out here because
 * Debian ships no qemu-plugin.h. qemu refuses a plugin whose qemu_plugin_version it does not
 * support, and a run that finds no mark fails (keel_g1_tick_count report), so an API mismatch
 * cannot pass silently.
 */
#include <inttypes.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void* userdata);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void* userdata);
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb* tb);

extern void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
extern void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void* userdata);
extern size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
extern struct qemu_plugin_insn* qemu_plugin_tb_get_insn(const struct qemu_plugin_tb* tb, size_t idx);
extern const void* qemu_plugin_insn_data(const struct qemu_plugin_insn* insn);
extern size_t qemu_plugin_insn_size(const struct qemu_plugin_insn* insn);
extern void qemu_plugin_register_vcpu_tb_exec_inline(struct qemu_plugin_tb* tb, enum qemu_plugin_op op, void* ptr,
                                                     uint64_t imm);
extern void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn* insn, qemu_plugin_vcpu_udata_cb_t cb,
                                                   enum qemu_plugin_cb_flags flags, void* userdata);

#define KEEL_EXPORT __attribute__((visibility("default")))

KEEL_EXPORT int qemu_plugin_version = 1;

static const uint32_t kMarkInsn = 0xD5032C9Fu; /* HINT #100 */
static uint64_t g_count;                      /* instructions of the blocks entered so far */
static uint64_t g_marks;                      /* marks executed so far */
static FILE* g_out;

static void on_mark(unsigned int vcpu, void* userdata) {
  (void)vcpu;
  (void)userdata;
  fprintf(g_out, "mark %" PRIu64 " %" PRIu64 "\n", g_marks++, g_count);
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  const size_t n = qemu_plugin_tb_n_insns(tb);
  qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &g_count, n);
  for (size_t i = 0; i < n; ++i) {
    struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
    uint32_t word;
    if (qemu_plugin_insn_size(insn) != sizeof word) continue;
    memcpy(&word, qemu_plugin_insn_data(insn), sizeof word);
    if (word == kMarkInsn) qemu_plugin_register_vcpu_insn_exec_cb(insn, on_mark, QEMU_PLUGIN_CB_NO_REGS, NULL);
  }
}

static void on_atexit(qemu_plugin_id_t id, void* userdata) {
  (void)id;
  (void)userdata;
  fprintf(g_out, "total %" PRIu64 " marks %" PRIu64 "\n", g_count, g_marks);
  if (g_out != stderr) fclose(g_out);
}

KEEL_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t* info, int argc, char** argv) {
  (void)info;
  g_out = stderr;
  for (int i = 0; i < argc; ++i) {
    if (strncmp(argv[i], "out=", 4) == 0) {
      g_out = fopen(argv[i] + 4, "w");
      if (!g_out) {
        fprintf(stderr, "keel_qemu_insn: cannot write %s\n", argv[i] + 4);
        return -1;
      }
    } else {
      fprintf(stderr, "keel_qemu_insn: unknown argument '%s' (only out=FILE)\n", argv[i]);
      return -1;
    }
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
  qemu_plugin_register_atexit_cb(id, on_atexit, NULL);
  return 0;
}
