"""Polynomial model terms in coded units, labelled as Design-Expert labels them.

A term is a tuple of factor indices: ``(0,)`` is A, ``(0, 1)`` is AB, ``(0, 0)`` is A^2.
Factor letters follow Design-Expert, which skips I (it reads as a 1 or the intercept).
"""

from __future__ import annotations

from itertools import combinations

import numpy as np

LETTERS = "ABCDEFGHJKLMNOPQRSTUVWXYZ"
MODELS = ("linear", "2fi", "quadratic")

Term = tuple[int, ...]


def factor_letters(k: int) -> list[str]:
    """Letters of the first ``k`` factors (A, B, ... H, J, ...)."""
    if k > len(LETTERS):
        raise ValueError(f"at most {len(LETTERS)} factors can be labelled")
    return list(LETTERS[:k])


def model_terms(k: int, model: str) -> tuple[Term, ...]:
    """Terms of the linear, 2FI or quadratic model in Design-Expert order
    (A, B, C, AB, AC, BC, A^2, B^2, C^2)."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, not {model!r}")
    terms: list[Term] = [(i,) for i in range(k)]
    if model in ("2fi", "quadratic"):
        terms += list(combinations(range(k), 2))
    if model == "quadratic":
        terms += [(i, i) for i in range(k)]
    return tuple(terms)


def term_label(term: Term, letters: list[str]) -> str:
    """'A', 'AB' or 'A^2'."""
    if len(term) == 2 and term[0] == term[1]:
        return f"{letters[term[0]]}^2"
    return "".join(letters[i] for i in term)


def is_parent(parent: Term, child: Term) -> bool:
    """True when ``parent`` must stay in a hierarchical model that keeps ``child``
    (A is a parent of AB and of A^2)."""
    return len(parent) < len(child) and set(parent) <= set(child)


def model_matrix(coded, terms: tuple[Term, ...]) -> np.ndarray:
    """Columns [1, term_1(x), term_2(x), ...] for coded points (n x k)."""
    x = np.atleast_2d(np.asarray(coded, dtype=float))
    columns = [np.ones(x.shape[0])] + [np.prod(x[:, list(t)], axis=1) for t in terms]
    return np.column_stack(columns)


def polynomial_gradient(point, terms: tuple[Term, ...], coefficients) -> np.ndarray:
    """d/dx of ``sum_t b_t * prod_{i in t} x_i`` at one coded point (intercept excluded
    from ``coefficients``, which follow ``terms``)."""
    x = np.asarray(point, dtype=float)
    grad = np.zeros_like(x)
    for b, term in zip(coefficients, terms):
        for pos, i in enumerate(term):
            rest = term[:pos] + term[pos + 1:]
            grad[i] += b * np.prod(x[list(rest)])
    return grad
