/* Exact zero test with Calcium (DESIGN.md, Numbers §4). */
#include "calcium_bridge.h"

#include <calcium/ca.h>
#include <flint/fmpq.h>
#include <stdlib.h>

int systole_calcium_zero_test(const systole_ca_node* nodes, long count) {
  ca_ctx_t ctx;
  ca_ctx_init(ctx);
  ca_struct* v = (ca_struct*)malloc(sizeof(ca_struct) * (size_t)(count > 0 ? count : 1));
  long i;
  for (i = 0; i < count; i++) ca_init(v + i, ctx);
  for (i = 0; i < count; i++) {
    const systole_ca_node* n = nodes + i;
    switch (n->op) {
      case 0: {
        fmpq_t f;
        fmpq_init(f);
        fmpq_set_mpq(f, n->q);
        ca_set_fmpq(v + i, f, ctx);
        fmpq_clear(f);
        break;
      }
      case 1: ca_add(v + i, v + n->a, v + n->b, ctx); break;
      case 2: ca_sub(v + i, v + n->a, v + n->b, ctx); break;
      case 3: ca_mul(v + i, v + n->a, v + n->b, ctx); break;
      case 4: ca_div(v + i, v + n->a, v + n->b, ctx); break;
      case 5: ca_neg(v + i, v + n->a, ctx); break;
      default: ca_sqrt(v + i, v + n->a, ctx); break;
    }
  }
  truth_t t = count > 0 ? ca_check_is_zero(v + count - 1, ctx) : T_TRUE;
  for (i = 0; i < count; i++) ca_clear(v + i, ctx);
  free(v);
  ca_ctx_clear(ctx);
  return t == T_TRUE ? 0 : t == T_FALSE ? 1 : 2;
}
