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

"""Layering: the journal is plain Python; using one loads neither numpy nor rclpy."""

import os
from pathlib import Path
import subprocess
import sys

import pytest

REPO = Path(__file__).resolve().parents[2]
PROBE = ('import sys, {module}\n'
         "loaded = {{m.split('.')[0] for m in sys.modules}}\n"
         "print(' '.join(sorted(loaded & {{'numpy', 'rclpy'}})))")


@pytest.mark.parametrize('module', ['lfd_ambiguity.core.persistence.journal',
                                    'lfd_ambiguity.core.persistence.events'])
def test_importing_the_journal_loads_neither_numpy_nor_rclpy(module):
    env = {**os.environ, 'PYTHONPATH': str(REPO)}
    result = subprocess.run([sys.executable, '-c', PROBE.format(module=module)],
                            capture_output=True, text=True, timeout=60, env=env, cwd=REPO)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == [], f'importing {module} loaded {result.stdout.strip()}'
