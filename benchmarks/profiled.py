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
Run a module under cProfile timed in CPU time of its thread: ``bench_ros --profile-ours``.

Wall-clock profiles on a shared machine charge a function for the time its process waited
for a core; ``time.thread_time`` charges only what it ran. Usage:
``python -m benchmarks.profiled STATS_FILE MODULE [ARGS...]`` calls the module's ``main()``
(not its ``__main__``, which may leave at once without Python's finalisation); the stats are
written when it returns (also on SystemExit, whose status it keeps); read them with
``python -m pstats STATS_FILE``.
"""

import cProfile
from importlib import import_module
import sys
import time


def main() -> None:
    """Profile ``MODULE`` run as ``__main__`` with the remaining arguments."""
    stats, module, *rest = sys.argv[1:]
    sys.argv = [module, *rest]
    profiler = cProfile.Profile(time.thread_time)
    code = None
    profiler.enable()
    try:
        code = import_module(module).main()
    except SystemExit as exited:
        code = exited.code
    finally:
        profiler.disable()
        profiler.dump_stats(stats)
    sys.exit(code)   # the module's own exit status


if __name__ == '__main__':
    main()
