"""``python slow_search.py ARGS``: ``costeer ARGS`` whose Fast Downward search takes minutes.

Fault injection for the signal tests: the real CLI and the real search binary, but the search
is given a task that blind A* needs minutes for (26 independent bits to set: 2^26 states), so
a signal surely arrives while the ``downward`` process runs.
"""

from __future__ import annotations

import sys

from costeer.symbolic import fast_downward

BITS = 26


def hard_sas(bits: int = BITS) -> str:
    objects = " ".join(f"b{i}" for i in range(bits))
    domain = """(define (domain bits) (:requirements :strips :typing) (:types bit)
      (:predicates (on ?b - bit) (off ?b - bit))
      (:action set :parameters (?b - bit) :precondition (off ?b)
        :effect (and (on ?b) (not (off ?b))))
      (:action unset :parameters (?b - bit) :precondition (on ?b)
        :effect (and (off ?b) (not (on ?b)))))"""
    problem = f"""(define (problem p) (:domain bits) (:objects {objects} - bit)
      (:init {" ".join(f"(off b{i})" for i in range(bits))})
      (:goal (and {" ".join(f"(on b{i})" for i in range(bits))})))"""
    sas, why = fast_downward.translate(domain, problem)
    assert sas is not None, why
    return sas


_real_search = fast_downward.search


def _slow_search(sas: str, timeout_s: float = 30.0, config: str = "") -> object:
    return _real_search(hard_sas(), timeout_s=timeout_s, config="astar(blind())")


if __name__ == "__main__":
    fast_downward.search = _slow_search  # type: ignore[assignment]
    from costeer.cli import main

    sys.exit(main(sys.argv[1:]))
