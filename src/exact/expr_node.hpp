// Internal layout of an expression-graph node. Only src/exact/ sees this.
#pragma once
#include <gmpxx.h>

#include <cstdint>
#include <vector>

#include "systole/exact/expr.hpp"

namespace systole::exact::detail {

enum class Op : std::uint8_t { kRational, kAdd, kSub, kMul, kDiv, kNeg, kSqrt };

struct ArbCache;  // defined in expr_arb.cpp (keeps arb.h out of this header)

struct Node {
  mutable std::uint32_t refs = 0;
  Op op = Op::kRational;
  bool interned = true;  // in the hash-consing table
  std::uint32_t depth = 0;
  const Node* a = nullptr;
  const Node* b = nullptr;
  Rational* q = nullptr;  // kRational only (owned): interior nodes carry no GMP allocation
  std::uint64_t hash = 0;
  std::uint64_t serial = 0;
  double lo = 0, hi = 0;  // double enclosure
  mutable ArbCache* arb = nullptr;

  // Nodes are small and made by the million: a per-thread free list avoids
  // most of malloc's cost.
  static void* operator new(std::size_t size);
  static void operator delete(void* p) noexcept;
};

void retain(const Node* n);
void release(const Node* n);
void free_arb_cache(ArbCache* c);

// Post-order list of the distinct nodes reachable from root (children first).
std::vector<const Node*> topological_order(const Node* root);

}  // namespace systole::exact::detail
