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
The console scripts of the node: a stop asked for while Python still loads rclpy exits 0 too.

They take SIGINT and SIGTERM (:data:`.stopping.STOP`) before importing anything heavy: a
signal during the imports ends the process at once with exit 0 (nothing has started), one
after them is a stop request like any other.
"""

from importlib import import_module
import sys

from .stopping import leave, STOP


def _run(module: str) -> int:
    STOP.install()
    try:
        STOP.leave_at_once = True
        try:
            main = import_module(f'.{module}', __package__).main
        finally:
            STOP.leave_at_once = False
        code = 0 if STOP() else main()
    finally:
        STOP.ignore()
    leave(code)   # everything is closed: nothing left for Python's finalisation to do


def ambiguity_node() -> int:
    """Run the ambiguity node (console script ``ambiguity_node``)."""
    return _run('ambiguity_node')


def ambiguity_lifecycle_node() -> int:
    """Run the managed node (console script ``ambiguity_lifecycle_node``)."""
    return _run('lifecycle_node')


if __name__ == '__main__':
    sys.exit(ambiguity_node())
