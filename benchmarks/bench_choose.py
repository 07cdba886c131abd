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
In-process cost of one choose_parameters call, by part (not a test; prints, never asserts).

The same requests as ``make bench`` (100 candidates cycling the bench's demonstrations, as
Instance[] and in the compact form, after those demonstrations): the handler on_choose, split
into the core's choice (``session.choose``) and the response fill (``fill_choice``), and
rclpy's serialisation of the request and the response each way, against a std_srvs Trigger.
Medians of interleaved repeats, ``[new state]`` being on_choose's first ask after the state
changed (see :func:`parts`); ``--profile`` adds cProfile's top functions of on_choose on
the compact request. Run: ``.venv/bin/python -m benchmarks.bench_choose``. Another tree is
timed with the same script from a folder holding links to its ``lfd_ambiguity`` and to this
``benchmarks`` (run from that folder: the current one comes first on the path).
"""

import argparse
import cProfile
import dataclasses
import os
from pathlib import Path
import pstats
import statistics
import sys
import time
from typing import Any, Callable, Union

from lfd_ambiguity.core import load_params_file, primitives_config, TeachingSession
from lfd_ambiguity.node.conversion import fill_choice, pairs
from lfd_ambiguity.node.message_handlers import on_choose
from lfd_ambiguity_msgs.srv import ChooseParameters
from rclpy.serialization import deserialize_message, serialize_message
from std_srvs.srv import Trigger

from .bare_relay import steady_cycle
from .ros_client import candidates_request

CONFIG = Path(__file__).resolve().parent.parent / 'config' / 'grip.yaml'


#: A timed part: the call, or (an untimed set-up run just before it, the call).
Part = Union[Callable[[], Any], tuple[Callable[[], Any], Callable[[], Any]]]


def parts(session: TeachingSession, request: Any) -> dict[str, Part]:
    """
    Return the timed parts of one choose_parameters call on ``request``.

    The handler gets a freshly deserialised request each time, as over DDS (new strings, whose
    hashes are not known yet); ``[new state]`` is on_choose when the state has just changed:
    what the state keeps per request (its space's kept shares, assignments, choices) forgotten.
    """
    response = ChooseParameters.Response()
    on_choose(session, request, response)
    assert response.success, response.message
    request_bytes, response_bytes = serialize_message(request), serialize_message(response)
    choice = core_choice(session, request)
    fresh = [request]

    def renew() -> None:
        fresh[0] = deserialize_message(request_bytes, type(request))

    def new_state() -> None:
        renew()
        forget_state(session)
    return {
        'on_choose': (renew, lambda: on_choose(session, fresh[0], ChooseParameters.Response())),
        '(choose': (renew, lambda: core_choice(session, fresh[0])),
        'fill)': lambda: fill_choice(ChooseParameters.Response(), choice),
        '[new state]': (new_state,
                        lambda: on_choose(session, fresh[0], ChooseParameters.Response())),
        'request serialise': lambda: serialize_message(request),
        'request deserialise': lambda: deserialize_message(request_bytes,
                                                           ChooseParameters.Request),
        'response serialise': lambda: serialize_message(response),
        'response deserialise': lambda: deserialize_message(response_bytes,
                                                            ChooseParameters.Response),
    }


def forget_state(session: TeachingSession) -> None:
    """Drop what each current hypothesis space keeps beside its fields (a new state's start)."""
    for learner in session.learners.values():
        space = learner.hypotheses
        own = {f.name for f in dataclasses.fields(space)}
        for key in [k for k in vars(space) if k not in own]:
            del vars(space)[key]


def core_choice(session: TeachingSession, request: Any) -> Any:
    """Return the core's choice for ``request``, as on_choose asks for it (compact form)."""
    return session.choose(request.primitive, [pairs(c.parameters) for c in request.candidates],
                          request.strategy, request.candidate_parameters,
                          request.candidate_values)


def trigger_parts() -> dict[str, Part]:
    """Return the same wire parts for a std_srvs Trigger (the bare relay's service)."""
    request, response = Trigger.Request(), Trigger.Response(success=True)
    request_bytes, response_bytes = serialize_message(request), serialize_message(response)
    return {
        'request serialise': lambda: serialize_message(request),
        'request deserialise': lambda: deserialize_message(request_bytes, Trigger.Request),
        'response serialise': lambda: serialize_message(response),
        'response deserialise': lambda: deserialize_message(response_bytes, Trigger.Response),
    }


def main() -> None:
    """Time every part, interleaved, and print the medians in microseconds."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--repeats', type=int, default=400, help='samples per part')
    parser.add_argument('--candidates', type=int, default=100)
    parser.add_argument('--strategy', default='', help='empty: the session default (support)')
    parser.add_argument('--profile', action='store_true',
                        help="cProfile's top 25 functions (internal time) of on_choose, compact")
    args = parser.parse_args()
    primitive, config = next(iter(primitives_config(load_params_file(str(CONFIG))).items()))
    cycle = steady_cycle(config.primitive.value_sets)
    cases: dict[str, dict[str, Part]] = {'trigger': trigger_parts()}
    for label, compact in (('nested', False), ('compact', True)):
        session = TeachingSession({primitive: config})   # one per case: [new state] forgets
        for instance in cycle:
            session.demonstrate(primitive, instance)
        request = candidates_request(primitive, cycle, args.candidates, compact)
        request.strategy = args.strategy
        cases[label] = parts(session, request)
    samples = {(c, p): [] for c, timed in cases.items() for p in timed}
    for _ in range(args.repeats):   # interleaved: a load spike hits every part alike
        for key in samples:
            part = cases[key[0]][key[1]]
            setup, call = part if isinstance(part, tuple) else (None, part)
            if setup is not None:
                setup()
            start = time.perf_counter_ns()
            call()
            samples[key].append(time.perf_counter_ns() - start)
    print(f'{args.candidates} candidates cycling {len(cycle)} instances, strategy '
          f'{args.strategy or "support"}, median of {args.repeats} (us), load average '
          f'{os.getloadavg()[0]:.2f}')
    for case, timed in cases.items():
        medians = {p: statistics.median(samples[(case, p)]) / 1000 for p in timed}
        cells = '  '.join(f'{p} {v:7.1f}' for p, v in medians.items())
        total = sum(v for p, v in medians.items() if not p.startswith(('(', 'fill)', '[')))
        print(f'  {case:8s} total {total:7.1f}   {cells}')
    if args.profile:
        setup, call = cases['compact']['on_choose']
        profiler = cProfile.Profile()
        for _ in range(args.repeats * 5):
            setup()
            profiler.enable()
            call()
            profiler.disable()
        pstats.Stats(profiler, stream=sys.stdout).sort_stats('tottime').print_stats(25)


if __name__ == '__main__':
    main()
