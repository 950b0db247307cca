// Replay harness (see replay.hpp).
#include "replay.hpp"

#include <cstring>

#include "format.hpp"
#include "keel/platform/port.h"

#ifndef KEEL_PLATFORM_NAME
#define KEEL_PLATFORM_NAME "unknown"
#endif

namespace keel::firmware {
namespace {

constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull;  // FNV-1a 64 (Fowler/Noll/Vo)
constexpr std::uint64_t kFnvPrime = 0x100000001b3ull;

void put(const char* s) { keel_port_write(s); }
void putU64(std::uint64_t v) {
  char b[kU64Chars];
  formatU64(b, v);
  put(b);
}

}  // namespace

Replay::Replay(const char* image_name) : name_(image_name), channels_{} {
  put("replay ");
  put(name_);
  put(" " KEEL_PLATFORM_NAME "\n");
}

Replay::Channel* Replay::channel(const char* name, bool compared) {
  for (int i = 0; i < num_channels_; ++i)
    if (std::strcmp(channels_[i].name, name) == 0) return &channels_[i];
  if (num_channels_ == kMaxChannels) {
    overflow_ = true;
    return nullptr;
  }
  channels_[num_channels_] = Channel{name, kFnvOffset, 0u, compared};
  return &channels_[num_channels_++];
}

void Replay::hash(const char* name, const double* x, int n) { mix(channel(name, true), x, n); }

void Replay::info(const char* name, const double* x, int n) { mix(channel(name, false), x, n); }

void Replay::mix(Channel* c, const double* x, int n) {
  if (c == nullptr) return;
  for (int k = 0; k < n; ++k) {
    std::uint64_t b = doubleBits(x[k]);
    for (int i = 0; i < 8; ++i) {
      c->h ^= b & 0xFFu;
      c->h *= kFnvPrime;
      b >>= 8;
    }
  }
  c->count += static_cast<std::uint32_t>(n);
}

void Replay::value(const char* label, double x) { print("value ", label, x); }

void Replay::near(const char* label, double x) { print("near ", label, x); }

void Replay::close(const char* label, double x) { print("close ", label, x); }

void Replay::note(const char* label, double x) { print("note ", label, x); }

void Replay::print(const char* kind, const char* label, double x) {
  char b[kF64Chars];
  put(kind);
  put(label);
  put(" ");
  formatHex64(b, doubleBits(x));
  put(b);
  put(" ");
  formatF64(b, x);
  put(b);
  put("\n");
}

void Replay::tickBegin() {
  cyc0_ = keel_port_cycles();
  t0_ = keel_port_counter();
}

void Replay::tickEnd() {
  const std::uint64_t dt = keel_port_counter() - t0_;
  cycles_ += keel_port_cycles() - cyc0_;
  total_ += dt;
  if (dt > max_) max_ = dt;
  if (dt < min_) min_ = dt;
  if (ticks_ < kMaxTickLog) tick_cost_[ticks_] = dt;
  ++ticks_;
}

int Replay::finish(int status) {
  char b[kHex64Chars];
  for (int i = 0; i < num_channels_; ++i) {
    put(channels_[i].compared ? "hash " : "info ");
    put(channels_[i].name);
    put(" ");
    formatHex64(b, channels_[i].h);
    put(b);
    put(" ");
    putU64(channels_[i].count);
    put("\n");
  }
  put("cost ");
  putU64(static_cast<std::uint64_t>(ticks_));
  put(" total=");
  putU64(total_);
  put(" max=");
  putU64(max_);
  put(" min=");
  putU64(ticks_ > 0 ? min_ : 0u);
  put(" unit=");
  put(keel_port_counter_unit());
  for (int k = 0; k < ticks_ && k < kMaxTickLog; ++k) {
    put("\ntick ");
    putU64(static_cast<std::uint64_t>(k));
    put(" ");
    putU64(tick_cost_[k]);
  }
  put("\ncycles total=");
  putU64(cycles_);
  put("\nstack ");
  putU64(keel_port_stack_high_water());
  put("\n");
  if (overflow_) {
    put("error: more than kMaxChannels hash channels\n");
    if (status == 0) status = 2;
  }
  put("status ");
  char s[kI64Chars];
  formatI64(s, status);
  put(s);
  put("\n");
  return status;
}

}  // namespace keel::firmware
