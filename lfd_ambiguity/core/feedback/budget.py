# Copyright 2026 lfd_ambiguity contributors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
One compute budget per verdict or request, so no peer message can freeze the node.

Exact counting after negatives is #P-hard, so some verdicts and requests cannot be answered
exactly in reasonable time. Each verdict (the count and the posterior it needs) and each
choose, explain or suggest request runs inside :func:`compute_budget`: loops call
:func:`check_deadline`, and past COMPUTE_BUDGET_SECONDS of the calling thread's CPU time the
call is refused ``too_complex`` with nothing changed. CPU time, not wall-clock time: a machine
loaded by other work then refuses nothing an idle one accepts, and the same verdict gets the
same answer every time. Cost estimates compare with :func:`remaining` before a
loop starts, so a hopeless call is refused at once rather than after the budget.

The report of an accepted event runs inside :func:`report_budget`: what it must give (the exact
count) is never refused, and what it may leave out (the posterior after negatives, inside
:func:`optional`) gets what is left of one budget counted from the report's start; past it the
report says the posterior is unavailable and why, and the accepted event stands.
"""

from contextlib import contextmanager
from contextvars import ContextVar
import math
import time
from typing import Iterator, Optional

from ..errors import LfdError

#: CPU seconds (of the calling thread) one verdict or request may compute before it is refused.
COMPUTE_BUDGET_SECONDS = 1.0


class ComplexityError(LfdError):
    """The negatives interlock so much that exact counting would take too long."""

    def __init__(self, message: str) -> None:
        super().__init__(message, 'too_complex')


_deadline: ContextVar[Optional[float]] = ContextVar('lfd_compute_deadline', default=None)
#: The thread CPU time at which the innermost report_budget body started (None outside one).
_report_start: ContextVar[Optional[float]] = ContextVar('lfd_report_start', default=None)


@contextmanager
def compute_budget(seconds: Optional[float] = None) -> Iterator[None]:
    """
    Run the body under one budget; nested calls share the outermost one.

    ``seconds`` gives the body at most that much (within the outer budget, if any); without
    it a call outside any budget gets COMPUTE_BUDGET_SECONDS.
    """
    outer = _deadline.get()
    if outer is not None and seconds is None:
        yield
        return
    deadline = time.thread_time() + (COMPUTE_BUDGET_SECONDS if seconds is None else seconds)
    token = _deadline.set(deadline if outer is None else min(outer, deadline))
    try:
        yield
    finally:
        _deadline.reset(token)


@contextmanager
def unbounded() -> Iterator[None]:
    """
    Run the body without a time budget: for what an accepted event already committed to.

    Replaying the journal must rebuild exactly the state that was acknowledged, and the count
    in the report of a state the node accepted (:func:`report_budget`) must not be refused
    because the machine is slower now.
    """
    token = _deadline.set(math.inf)
    try:
        yield
    finally:
        _deadline.reset(token)


@contextmanager
def report_budget() -> Iterator[None]:
    """Run the report of an accepted state: never refused, its optional parts within one budget."""
    token = _report_start.set(time.thread_time())
    try:
        with unbounded():
            yield
    finally:
        _report_start.reset(token)


@contextmanager
def optional() -> Iterator[None]:
    """
    Bound what a report may leave out by what is left of its one budget (ComplexityError past it).

    Outside a report_budget body this is :func:`compute_budget` (a whole budget, or the outer).
    """
    start = _report_start.get()
    if start is None:
        with compute_budget():
            yield
        return
    token = _report_start.set(None)     # nested optional parts share this deadline
    try:
        with compute_budget(max(0.0, start + COMPUTE_BUDGET_SECONDS - time.thread_time())):
            yield
    finally:
        _report_start.reset(token)


def remaining() -> float:
    """Return the seconds left in the current budget (a whole budget outside any)."""
    deadline = _deadline.get()
    return COMPUTE_BUDGET_SECONDS if deadline is None else deadline - time.thread_time()


def expired() -> bool:
    """Tell whether the current budget is spent (never outside a budget)."""
    deadline = _deadline.get()
    return deadline is not None and time.thread_time() > deadline


def check_deadline(what: str) -> None:
    """Refuse (too_complex) once the current budget is spent; ``what`` names the work."""
    if expired():
        raise ComplexityError(f'{what} would take more than the compute budget of '
                              f'{COMPUTE_BUDGET_SECONDS:g} s; give candidates or '
                              'demonstrations instead')
