"""C source that evaluates a CasADi SX function on `LANES` samples at once, one vector operation per
instruction.

CasADi's own code for `Function.map` runs the per-sample code once per sample. Here every work
variable is a vector of `LANES` doubles (GCC's vector extension), so each instruction of the
function's algorithm handles `LANES` samples in one 4-wide operation: about a third of the time of
the mapped CasADi code on TULip's analysis functions. The operations are the same IEEE operations
in the same order (sin and cos are the same libm calls, lane by lane), so the results are bit for
bit those of the CasADi code; compile with `-ffp-contract=off` so that nothing fuses.

The generated function is

    int NAME(const double **arg, const long *stride, double **res, const long *rows, long n)

Input i of sample s is read from `arg[i] + s * stride[i]` (stride 0: one input shared by all
samples). Output o of sample s is written to `res[o] + rows[s] * size` (rows NULL: s), laid out
row-major as numpy holds an (N, size1, size2) array, where size is the output's size1 * size2. A
last block of fewer than `LANES` samples repeats its last sample in the spare lanes, which write
the same values to the same place.
"""

from __future__ import annotations

import casadi as ca

LANES = 4
"""Samples evaluated side by side (4 doubles: one AVX2 register)."""
MAX_WORK_BYTES = 1 << 20
"""Functions with a larger work array (on the stack) are left to CasADi's code."""

_BINARY = {ca.OP_ADD: "+", ca.OP_SUB: "-", ca.OP_MUL: "*", ca.OP_DIV: "/"}
_UNARY = {
    ca.OP_NEG: "-{0}",
    ca.OP_SQ: "{0}*{0}",
    ca.OP_TWICE: "2.*{0}",
    ca.OP_INV: "1./{0}",
    ca.OP_ASSIGN: "{0}",
}
"""As CasADi's code generator writes them (casadi_sq(x) is x*x)."""
_PER_LANE = {ca.OP_SIN: "sin", ca.OP_COS: "cos", ca.OP_SQRT: "sqrt", ca.OP_FABS: "fabs"}
"""Library calls, one per lane."""


def lane_source(function: ca.Function, name: str) -> str | None:
    """The C source of `function` on `LANES` samples at once (module docstring), or None when it is
    not an SX function with dense inputs and outputs made of the operations above."""
    if not function.is_a("SXFunction"):
        return None
    if not all(function.sparsity_in(i).is_dense() for i in range(function.n_in())):
        return None
    if not all(function.sparsity_out(i).is_dense() for i in range(function.n_out())):
        return None
    if function.sz_w() * LANES * 8 > MAX_WORK_BYTES:
        return None
    lanes = range(LANES)
    lines = []
    for k in range(function.n_instructions()):
        op = function.instruction_id(k)
        inputs, outputs = function.instruction_input(k), function.instruction_output(k)
        if op == ca.OP_INPUT:
            index, nz = inputs
            values = ",".join(f"arg[{index}][at[{j}]*stride[{index}]+{nz}]" for j in lanes)
            lines.append(f"w[{outputs[0]}]=(v){{{values}}};")
        elif op == ca.OP_OUTPUT:
            index, nz = outputs
            rows, columns = function.size1_out(index), function.size2_out(index)
            offset = (nz % rows) * columns + nz // rows  # CasADi's column-major nonzero → row-major
            size = rows * columns
            lines.append(
                " ".join(f"res[{index}][out[{j}]*{size}+{offset}]=w[{inputs[0]}][{j}];" for j in lanes)
            )
        elif op == ca.OP_CONST:
            constant = float(function.instruction_constant(k))
            if constant != constant or abs(constant) == float("inf"):
                return None
            lines.append(f"w[{outputs[0]}]=(v){{{','.join([constant.hex()] * LANES)}}};")
        elif op in _BINARY:
            lines.append(f"w[{outputs[0]}]=w[{inputs[0]}]{_BINARY[op]}w[{inputs[1]}];")
        elif op in _UNARY:
            lines.append(f"w[{outputs[0]}]={_UNARY[op].format(f'w[{inputs[0]}]')};")
        elif op in _PER_LANE:
            values = ",".join(f"{_PER_LANE[op]}(w[{inputs[0]}][{j}])" for j in lanes)
            lines.append(f"w[{outputs[0]}]=(v){{{values}}};")
        else:
            return None
    body = "\n    ".join(lines)
    return f"""#include <math.h>
typedef double v __attribute__((vector_size({8 * LANES})));
int {name}(const double **arg, const long *stride, double **res, const long *rows, long n) {{
  v w[{max(function.sz_w(), 1)}];
  long at[{LANES}], out[{LANES}], s;
  int j;
  for (s = 0; s < n; s += {LANES}) {{
    for (j = 0; j < {LANES}; ++j) {{
      at[j] = s + j < n ? s + j : n - 1;
      out[j] = rows ? rows[at[j]] : at[j];
    }}
    {body}
  }}
  return 0;
}}
"""
