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

"""License headers, checked as ament_copyright would (it is not on PyPI)."""

from pathlib import Path
import re

import pytest

REPO = Path(__file__).resolve().parents[2]
HEADER = re.compile(
    r'\A(#!.*\n)?# Copyright 20\d\d lfd_ambiguity contributors\n#\n'
    r'# Licensed under the Apache License, Version 2\.0 \(the "License"\);\n')
SOURCES = sorted(
    p for folder in ('lfd_ambiguity', 'test', 'tools', 'launch', 'benchmarks') for p in
    (REPO / folder).rglob('*.py')) + [REPO / 'setup.py']


@pytest.mark.copyright
@pytest.mark.linter
def test_every_source_file_has_the_license_header():
    missing = [str(p.relative_to(REPO)) for p in SOURCES if not HEADER.match(p.read_text())]
    assert SOURCES and not missing, 'no Apache-2.0 header in: ' + ', '.join(missing)


@pytest.mark.copyright
@pytest.mark.linter
def test_license_file_is_apache_2():
    assert 'Apache License' in (REPO / 'LICENSE').read_text()
