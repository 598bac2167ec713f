"""The linear algebra of the implicit integrator's Newton iterations, emitted as LLVM IR:
the Newton matrix S renumbered by reverse Cuthill–McKee into a band, its LU
factorisation without pivoting, and the solves (loops over the envelope, or
straight-line code over the factors' nonzeros for a small model).

Without pivoting: S = M − h·γ·κ·∂f/∂q' − h²·β·κ·∂f/∂q is dominated on its diagonal by
the masses and the passive stiffness and damping (their symmetric part is positive),
so the LU of the renumbered S exists and stays inside the envelope of its symmetric
pattern; a pivot below a floor stops the run with a reason (see
:mod:`railmbs.engines.implicit`). The cost grows as n·b² (b the bandwidth) for the
factorisation, which is kept over many steps, and with the factors' nonzeros for a
solve, not as n³.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from railmbs.engines.ir import (
    CHUNK_INSTRUCTIONS,
    _Chunk,
    _constant,
    _Loops,
    function_ir,
)


# ------------------------------------------------------------- band layout
@dataclass
class BandLayout:
    """Where the entries of S go in its band (rows of width kl + 1 + ku).

    Attributes
    ----------
    perm : ndarray of int (n,)
        Row/column k of the renumbered S is unknown perm[k] (n: the coordinates, then
        the laws' internal states).
    kl, ku : int
        Lower and upper bandwidth of the renumbered S.
    pos : ndarray of int (nnz,)
        Band index of each Jacobian entry (:class:`~railmbs.engines.compiled.JacobianPattern`).
    velocity : ndarray of float (nnz,)
        1 for an entry of ∂f/∂q' or ∂f/∂z, 0 for ∂f/∂q.
    diagonal : ndarray of int (n,)
        Band index of the diagonal entry of coordinate i.
    first : ndarray of int (n,)
        The envelope: the first column of row k of the renumbered S (and, the pattern
        being symmetric, the first row of column k).
    """

    perm: np.ndarray
    kl: int
    ku: int
    pos: np.ndarray
    velocity: np.ndarray
    diagonal: np.ndarray
    first: np.ndarray

    @property
    def width(self) -> int:
        return self.kl + 1 + self.ku


def reverse_cuthill_mckee(adjacency: list[set[int]]) -> np.ndarray:
    """Reverse Cuthill–McKee ordering of a symmetric graph (breadth first from a
    node of least degree, neighbours by increasing degree, reversed).

    Parameters
    ----------
    adjacency : list of set of int
        The neighbours of every node (symmetric, no self loops).

    Returns
    -------
    ndarray of int (n,)
        The nodes in their new order."""
    n = len(adjacency)
    degree = np.array([len(a) for a in adjacency])
    seen = np.zeros(n, dtype=bool)
    order: list[int] = []
    for start in np.argsort(degree, kind="stable"):
        if seen[start]:
            continue
        seen[start] = True
        queue = [int(start)]
        while queue:
            node = queue.pop(0)
            order.append(node)
            for m in sorted((m for m in adjacency[node] if not seen[m]),
                            key=lambda m: (degree[m], m)):
                seen[m] = True
                queue.append(m)
    return np.array(order[::-1], dtype=np.int64)


def band_layout(rows: np.ndarray, cols: np.ndarray, n: int, n_states: int = 0) -> BandLayout:
    """The band of S for a Jacobian pattern.

    The unknowns of S are the accelerations of the n coordinates, then the rates z'
    of the laws' n_states internal states (row and column n + k; z is integrated as
    q' is, so a column of ∂/∂z is a "velocity" column of unknown n + k).

    Parameters
    ----------
    rows, cols : ndarray of int (nnz,)
        The entries of the Jacobian (:class:`~railmbs.engines.compiled.JacobianPattern`):
        row (n + k for z'_k), and column below n for ∂/∂q, n … 2n − 1 for ∂/∂q',
        2n + k for ∂/∂z_k.
    n : int
        Free coordinates.
    n_states : int
        Internal states.

    Returns
    -------
    BandLayout
    """
    c = np.where(cols < n, cols, cols - n)          # the unknown of each column
    velocity = (cols >= n).astype(float)
    n = n + n_states
    adjacency: list[set[int]] = [set() for _ in range(n)]
    for i, j in zip(rows.tolist(), c.tolist()):
        if i != j:
            adjacency[i].add(j)
            adjacency[j].add(i)
    perm = reverse_cuthill_mckee(adjacency)
    where = np.empty(n, dtype=np.int64)
    where[perm] = np.arange(n)
    pi, pj = where[rows], where[c]
    kl = int(max(0, np.max(pi - pj, initial=0)))
    ku = int(max(0, np.max(pj - pi, initial=0)))
    width = kl + 1 + ku
    pos = pi * width + (pj - pi + kl)
    diagonal = where * width + kl
    first = np.arange(n, dtype=np.int64)
    np.minimum.at(first, np.concatenate([pi, pj]), np.concatenate([pj, pi]))
    return BandLayout(perm, kl, ku, pos.astype(np.int64), velocity,
                      diagonal.astype(np.int64), first)


# ------------------------------------------------------------- the IR
def _band_ir() -> list[str]:
    """``band_factor(ab, kl, ku, n, floor)``: LU without pivoting of a band matrix in
    place (row i holds columns i − kl … i + ku); returns 0, or k + 1 if pivot k is not
    above ``floor`` in magnitude. ``band_solve(ab, kl, ku, n, b, first)``: b ← S⁻¹·b,
    the loops over the envelope only (row i of L and column i of U start at
    ``first[i]``; LU without pivoting keeps the envelope of a matrix with a symmetric
    one)."""
    out: list[str] = []
    L = _Loops()
    L.emit("%ab = inttoptr i64 %ab.a to ptr", "%w.1 = add i64 %kl, %ku", "%w = add i64 %w.1, 1")

    def at(i: str, j: str) -> str:
        d = L.op(f"sub i64 {j}, {i}")
        e = L.op(f"add i64 {d}, %kl")
        r = L.op(f"mul i64 {i}, %w")
        return L.op(f"add i64 {r}, {e}")

    bad = L.slot("bad", "i64")
    L.emit(f"store i64 0, ptr {bad}")

    def column(k: str) -> None:
        piv = L.get("%ab", at(k, k))
        mag = L.op(f"call double @llvm.fabs.f64(double {piv})")
        small = L.op(f"fcmp ule double {mag}, %floor")
        k1 = L.op(f"add i64 {k}, 1")
        old = L.op(f"load i64, ptr {bad}")
        none = L.op(f"icmp eq i64 {old}, 0")
        flag = L.op(f"and i1 {small}, {none}")
        new = L.op(f"select i1 {flag}, i64 {k1}, i64 {old}")
        L.emit(f"store i64 {new}, ptr {bad}")
        inv = L.op(f"fdiv double {_constant(1.0)}, {piv}")
        ie = L.op(f"add i64 {k1}, %kl")
        ilt = L.op(f"icmp slt i64 {ie}, %n")
        iend = L.op(f"select i1 {ilt}, i64 {ie}, i64 %n")
        je = L.op(f"add i64 {k1}, %ku")
        jlt = L.op(f"icmp slt i64 {je}, %n")
        jend = L.op(f"select i1 {jlt}, i64 {je}, i64 %n")

        def row(i: str) -> None:
            ik = at(i, k)
            lv = L.op(f"fmul double {L.get('%ab', ik)}, {inv}")
            L.put("%ab", ik, lv)

            def entry(j: str) -> None:
                ij = at(i, j)
                prod = L.op(f"fmul double {lv}, {L.get('%ab', at(k, j))}")
                L.put("%ab", ij, L.op(f"fsub double {L.get('%ab', ij)}, {prod}"))
            L.ranged(k1, jend, entry)
        L.ranged(k1, iend, row)
    L.counted("%n", column)
    L.emit(f"%result = load i64, ptr {bad}", "ret i64 %result")
    out += ["define i64 @band_factor(i64 %ab.a, i64 %kl, i64 %ku, i64 %n, double %floor) {",
            "entry:"] + L.slots + L.lines + ["}", ""]

    L = _Loops()
    L.emit("%ab = inttoptr i64 %ab.a to ptr", "%b = inttoptr i64 %b.a to ptr",
           "%first = inttoptr i64 %first.a to ptr", "%w.1 = add i64 %kl, %ku",
           "%w = add i64 %w.1, 1")
    acc = L.slot("s")

    def forward(i: str) -> None:
        """b_i ← b_i − Σ L_ij·b_j over the row's envelope, j = first_i … i − 1."""
        L.emit(f"store double {L.get('%b', i)}, ptr {acc}")

        def term(j: str) -> None:
            prod = L.op(f"fmul double {L.get('%ab', at(i, j))}, {L.get('%b', j)}")
            s = L.op(f"load double, ptr {acc}")
            L.emit(f"store double {L.op(f'fsub double {s}, {prod}')}, ptr {acc}")
        L.ranged(L.geti("%first", i), i, term)
        L.put("%b", i, L.op(f"load double, ptr {acc}"))
    L.counted("%n", forward)

    def backward(jj: str) -> None:
        """By columns: b_j ← b_j / U_jj, then b_i −= U_ij·b_j over the column's
        envelope, i = first_j … j − 1 (the envelope is symmetric)."""
        last = L.op("sub i64 %n, 1")
        j = L.op(f"sub i64 {last}, {jj}")
        x = L.op(f"fdiv double {L.get('%b', j)}, {L.get('%ab', at(j, j))}")
        L.put("%b", j, x)

        def term(i: str) -> None:
            prod = L.op(f"fmul double {L.get('%ab', at(i, j))}, {x}")
            L.put("%b", i, L.op(f"fsub double {L.get('%b', i)}, {prod}"))
        L.ranged(L.geti("%first", j), j, term)
    L.counted("%n", backward)
    L.emit("ret void")
    out += ["define void @band_solve(i64 %ab.a, i64 %kl, i64 %ku, i64 %n, i64 %b.a, "
            "i64 %first.a) {", "entry:"] + L.slots + L.lines + ["}", ""]
    return out


STRAIGHT_SOLVE = 8000
"""Entries of the LU factors up to which the Newton solve is emitted as straight-line
code over the factors' nonzeros (their fill computed symbolically), instead of loops
over the envelope: loaded gondola 1312 entries against 2382 in the envelope, a train of
4 cars 4818 against 17 564, with no loop or index arithmetic; a longer train keeps the
loops (its code would be long to compile)."""


def factor_structure(layout: BandLayout, rows: np.ndarray, cols: np.ndarray, n: int,
                     n_states: int = 0) -> list[list[int]]:
    """The columns of every row of L + U (renumbered, diagonal excluded) of S's LU
    without pivoting: the pattern and its fill (symbolic elimination, bit sets).

    Parameters
    ----------
    layout : BandLayout
        The renumbering.
    rows, cols : ndarray of int (nnz,)
        The Jacobian's entries, as for :func:`band_layout`.
    n, n_states : int
        Free coordinates, internal states."""
    unknown = np.where(cols < n, cols, cols - n)
    n = n + n_states
    where = np.empty(n, dtype=np.int64)
    where[layout.perm] = np.arange(n)
    struct = [0] * n
    for i, j in zip(where[rows].tolist(), where[unknown].tolist()):
        struct[i] |= 1 << j
        struct[j] |= 1 << i
    for k in range(n):
        upper = (struct[k] >> (k + 1)) << (k + 1)
        below = upper
        while below:
            low = below & -below
            i = low.bit_length() - 1
            struct[i] |= upper & ~(1 << i)
            below ^= low
    return [[j for j in range(n) if (struct[i] >> j) & 1 and j != i] for i in range(n)]


def _straight_solve_ir(layout: BandLayout, structure: list[list[int]]) -> list[str]:
    """``sparse_solve(ab, b)``: b ← S⁻¹·b with the factors of ``band_factor`` in ab, as
    straight-line code over the nonzeros of L and U, cut into functions of about
    :data:`~railmbs.engines.ir.CHUNK_INSTRUCTIONS` instructions (the solution is kept
    in b between them; one long function compiles in superlinear time)."""
    n, w, kl = len(structure), layout.width, layout.kl
    chunks = [_Chunk()]

    def chunk() -> _Chunk:
        if chunks[-1].count > CHUNK_INSTRUCTIONS:
            chunks.append(_Chunk())
        return chunks[-1]

    def row(i: int, upper: bool) -> None:
        fn = chunk()
        v: Any = fn.get("b", i)
        for j in structure[i]:
            if (j > i) == upper:
                v = v - fn.get("ab", i * w + j - i + kl) * fn.get("b", j)
        if upper:
            v = v / fn.get("ab", i * w + kl)
        fn.store("b", i, v)
        fn.loaded[("b", i)] = v                 # later rows of this chunk use it
    for i in range(n):                          # L·y = b, unit diagonal
        row(i, False)
    for i in reversed(range(n)):                # U·x = y
        row(i, True)
    text: list[str] = []
    for k, fn in enumerate(chunks):
        text += function_ir(f"solve{k}", ("ab", "b"), fn, "internal ", "noinline ")
    text += ["define void @sparse_solve(i64 %ab, i64 %b) {", "entry:"]
    text += [f"  call void @solve{k}(i64 %ab, i64 %b)" for k in range(len(chunks))]
    return text + ["  ret void", "}", ""]
