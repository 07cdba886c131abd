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
Bounded memory per DDS peer message: readers that free each sample, freed heap given back.

rmw_fastrtps makes every Fast DDS reader keep its sample buffers for reuse, each grown to the
largest sample it held (PREALLOCATED_WITH_REALLOC): a peer that floods 5 MB demonstrations
leaves the node holding as many 5 MB buffers as were queued at once, for good, refused or not.
The node's Fast DDS profile (``fastdds_profiles.xml``) makes readers DYNAMIC (a buffer is
freed once its sample is taken) and holds at most a burst (256 samples) in each: a flood waits
in the peer's writer, and Fast DDS's scans of a reader's history on every sample received stay
short. Everything else is as rmw_fastrtps sets it; the ROS QoS of every topic and service
(:mod:`.interfaces`) is applied as before. glibc keeps what was freed
in its heap; :func:`give_back_freed_memory` returns it after input refused for its size.
docs/benchmarks.md has the measurements.
"""

import ctypes
import ctypes.util
import os
from pathlib import Path
from typing import Callable, MutableMapping, Optional

#: The node's Fast DDS profile: DYNAMIC readers of a burst at most, the rest as rmw sets it.
PROFILES = Path(__file__).with_name('fastdds_profiles.xml')
#: Settings by which a user configures Fast DDS; with any of them we leave Fast DDS alone.
USER_SETTINGS = ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE',
                 'RMW_FASTRTPS_USE_QOS_FROM_XML', 'RMW_FASTRTPS_PUBLICATION_MODE')
#: The profile file Fast DDS reads from the working directory when no setting names one.
WORKING_DIRECTORY_PROFILES = 'DEFAULT_FASTRTPS_PROFILES.xml'
#: Refusal reasons of input refused for its size: worth giving the heap back after.
SIZE_REASONS = frozenset({'oversized_string', 'too_many_parameters', 'too_many_candidates'})


def use_node_profiles(environ: Optional[MutableMapping[str, str]] = None) -> bool:
    """
    Point Fast DDS at the node's profile (before rclpy.init); True if it was.

    Not when the user configured Fast DDS (then their profile decides, see the docs), nor on
    another middleware.
    """
    environ = os.environ if environ is None else environ
    if environ.get('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp') not in (
            'rmw_fastrtps_cpp', 'rmw_fastrtps_dynamic_cpp'):
        return False
    if any(environ.get(name) for name in USER_SETTINGS) or os.path.exists(
            WORKING_DIRECTORY_PROFILES):
        return False
    environ['FASTRTPS_DEFAULT_PROFILES_FILE'] = str(PROFILES)
    environ['RMW_FASTRTPS_USE_QOS_FROM_XML'] = '1'
    return True


def _malloc_trim() -> Optional[Callable[[int], int]]:
    """Return glibc's malloc_trim, or None on a C library without it."""
    try:
        return getattr(ctypes.CDLL(ctypes.util.find_library('c')), 'malloc_trim', None)
    except OSError:
        return None


_TRIM = _malloc_trim()


def give_back_freed_memory() -> None:
    """Return the free pages of every heap arena to the system (glibc); elsewhere nothing."""
    if _TRIM is not None:
        _TRIM(0)
