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
The large configuration of ``make bench-large``: one primitive of 50 parameters x 10^4 values.

Generated rather than shipped (the params file is megabytes): power-set cart sets, values
``v0`` ... ``v9999`` for parameters ``p0`` ... ``p49``. Write it with
``python -m benchmarks.large_config PATH``.
"""

from pathlib import Path
import sys
from typing import Any, Optional

from lfd_ambiguity.core import load_params_file
import yaml

PARAMETERS = 50
VALUES = 10_000
PRIMITIVE = 'large'


def large_mapping(parameters: int = PARAMETERS, values: int = VALUES) -> dict[str, Any]:
    """Return the ros__parameters of the large configuration."""
    names = [f'p{i}' for i in range(parameters)]
    value_set = [f'v{j}' for j in range(values)]
    return {'primitives': [PRIMITIVE],
            PRIMITIVE: {'space': 'power_set', 'parameters': names,
                        **{name: {'values': value_set} for name in names}}}


class _Dumper(getattr(yaml, 'CSafeDumper', yaml.SafeDumper)):   # libyaml: seconds faster
    """Write every list in full: ROS's params parser reads no YAML anchors or aliases."""

    def ignore_aliases(self, data: Any) -> bool:
        """Never alias a repeated object."""
        return True


def write_params(path: Path, mapping: dict[str, Any]) -> Path:
    """Write ``mapping`` as a ROS params file for every node (``/**``); return the path."""
    path.write_text(yaml.dump({'/**': {'ros__parameters': mapping}}, Dumper=_Dumper,
                              default_flow_style=None, width=4096))
    return path


def read_params(path: Path) -> dict[str, Any]:
    """Read the ``/**`` ros__parameters of a params file with libyaml, else as the node does."""
    loader = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)
    try:
        with open(path, encoding='utf-8') as stream:
            return dict(yaml.load(stream, Loader=loader)['/**']['ros__parameters'])
    except (KeyError, TypeError, yaml.YAMLError):
        return load_params_file(str(path))   # names the fault, or finds the node's section


def main(argv: Optional[list[str]] = None) -> int:
    """Write the large configuration's params file to the path given."""
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print('usage: python -m benchmarks.large_config PATH', file=sys.stderr)
        return 2
    print(write_params(Path(argv[0]), large_mapping()))
    return 0


if __name__ == '__main__':
    sys.exit(main())
