/* C interface to Calcium (internal). Calcium 0.4's headers are C that is not
   valid C++ (implicit void* conversions), so the one place that includes
   them is a C file: no -fpermissive, and any C++ compiler works. */
#ifndef SYSTOLE_CALCIUM_BRIDGE_H
#define SYSTOLE_CALCIUM_BRIDGE_H
#include <gmp.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One node of an expression DAG in topological order (children first).
   op: 0 rational (q), 1 add, 2 sub, 3 mul, 4 div, 5 neg, 6 sqrt; a, b index
   earlier nodes. */
typedef struct {
  int op;
  long a, b;
  mpq_srcptr q;
} systole_ca_node;

/* Zero test of the last node: 0 = proven zero, 1 = proven non-zero,
   2 = unknown. */
int systole_calcium_zero_test(const systole_ca_node* nodes, long count);

#ifdef __cplusplus
}
#endif
#endif
