"""C source generated from a CasADi SX function's algorithm: `lane_source` evaluates it on `LANES`
samples at once, one vector operation per instruction; `accumulate_source` runs it step after step
as `Function.mapaccum` does, as one loop.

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

from collections.abc import Callable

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
_CALLS = {
    ca.OP_SIN: "sin",
    ca.OP_COS: "cos",
    ca.OP_SQRT: "sqrt",
    ca.OP_FABS: "fabs",
    ca.OP_FMAX: "fmax",
    ca.OP_FMIN: "fmin",
}
"""Library calls (one per lane), as CasADi's code generator writes them."""


def _expressible(function: ca.Function) -> bool:
    """An SX function with dense inputs and outputs, a work array that fits the stack, and no
    operation but those above."""
    if not function.is_a("SXFunction") or function.sz_w() * LANES * 8 > MAX_WORK_BYTES:
        return False
    if not all(function.sparsity_in(i).is_dense() for i in range(function.n_in())):
        return False
    return all(function.sparsity_out(i).is_dense() for i in range(function.n_out()))


def _statements(
    function: ca.Function,
    lanes: int | None,
    load: Callable[[int, int], str],
    store: Callable[[int, int, str], str],
) -> list[str] | None:
    """The function's algorithm as C statements on the work array `w` (of vectors of `lanes` doubles,
    or of doubles when `lanes` is None): `load(input, nz)` is the value of a nonzero of an input,
    `store(output, nz, value)` the statement that writes one. None for an operation not above."""
    each = range(lanes or 1)

    def broadcast(value: str) -> str:
        return value if lanes is None else f"(v){{{','.join([value] * lanes)}}}"

    def call(name: str, arguments: list[int]) -> str:
        if lanes is None:
            return f"{name}({','.join(f'w[{a}]' for a in arguments)})"
        return (
            f"(v){{{','.join(name + '(' + ','.join(f'w[{a}][{j}]' for a in arguments) + ')' for j in each)}}}"
        )

    lines = []
    for k in range(function.n_instructions()):
        op = function.instruction_id(k)
        inputs, outputs = function.instruction_input(k), function.instruction_output(k)
        if op == ca.OP_INPUT:
            lines.append(f"w[{outputs[0]}]={load(inputs[0], inputs[1])};")
        elif op == ca.OP_OUTPUT:
            lines.append(store(outputs[0], outputs[1], f"w[{inputs[0]}]"))
        elif op == ca.OP_CONST:
            constant = float(function.instruction_constant(k))
            if constant != constant or abs(constant) == float("inf"):
                return None
            lines.append(f"w[{outputs[0]}]={broadcast(constant.hex())};")
        elif op in _BINARY:
            lines.append(f"w[{outputs[0]}]=w[{inputs[0]}]{_BINARY[op]}w[{inputs[1]}];")
        elif op in _UNARY:
            lines.append(f"w[{outputs[0]}]={_UNARY[op].format(f'w[{inputs[0]}]')};")
        elif op in _CALLS:
            arity = 2 if op in (ca.OP_FMAX, ca.OP_FMIN) else 1
            lines.append(f"w[{outputs[0]}]={call(_CALLS[op], list(inputs[:arity]))};")
        else:
            return None
    return lines


def lane_source(function: ca.Function, name: str) -> str | None:
    """The C source of `function` on `LANES` samples at once (module docstring), or None when it is
    not an SX function with dense inputs and outputs made of the operations above."""
    if not _expressible(function):
        return None

    def load(index: int, nz: int) -> str:
        return f"(v){{{','.join(f'arg[{index}][at[{j}]*stride[{index}]+{nz}]' for j in range(LANES))}}}"

    def store(index: int, nz: int, value: str) -> str:
        rows, columns = function.size1_out(index), function.size2_out(index)
        offset = (nz % rows) * columns + nz // rows  # CasADi's column-major nonzero → row-major
        return " ".join(
            f"res[{index}][out[{j}]*{rows * columns}+{offset}]={value}[{j}];" for j in range(LANES)
        )

    lines = _statements(function, LANES, load, store)
    if lines is None:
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


def accumulate_source(function: ca.Function, name: str) -> str | None:
    """The C source of `function` run as `Function.mapaccum` runs it, one sample after the other with
    output 0 of each step fed back as input 0 of the next, as one loop (without CasADi's per-step
    calls and copies: 0.9 against 1.6 µs per step of TULip's CLIK, bit for bit the same); None as
    `lane_source`. Output 0 must have input 0's size.

        int NAME(const double *state, const double **arg, double **res, long n)

    `state` is input 0 of the first step; input i > 0 of step k is read from `arg[i] + k * size_i`,
    output o of step k written to `res[o] + k * size_o` (row-major, as for `lane_source`)."""
    if not _expressible(function) or function.numel_out(0) != function.numel_in(0):
        return None

    def load(index: int, nz: int) -> str:
        return f"carried[{nz}]" if index == 0 else f"arg[{index}][k*{function.numel_in(index)}+{nz}]"

    def store(index: int, nz: int, value: str) -> str:
        rows, columns = function.size1_out(index), function.size2_out(index)
        offset = (nz % rows) * columns + nz // rows
        return f"res[{index}][k*{rows * columns}+{offset}]={value};"

    lines = _statements(function, None, load, store)
    if lines is None:
        return None
    body = "\n    ".join(lines)
    size = function.numel_in(0)
    return f"""#include <math.h>
#include <string.h>
int {name}(const double *state, const double **arg, double **res, long n) {{
  double w[{max(function.sz_w(), 1)}], carried[{size}];
  const double *next;
  long k;
  memcpy(carried, state, sizeof carried);
  for (k = 0; k < n; ++k) {{
    {body}
    next = res[0] + k * {size};
    memcpy(carried, next, sizeof carried);
  }}
  return 0;
}}
"""
