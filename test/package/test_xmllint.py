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
package.xml checks: ament_xmllint's xmllint run, and catkin_pkg's format-3 validation.

ament_xmllint validates against the XSD named in the file's xml-model line, which lives on
download.ros.org; these machines reach no host but the package registries, so xmllint gets a
copy without that line (well-formedness), and catkin_pkg checks the format-3 content itself.
A real ROS install runs ament_xmllint on the files as they are.
"""

from pathlib import Path
import re

from ament_xmllint.main import main
from catkin_pkg.package import parse_package
import pytest

REPO = Path(__file__).resolve().parents[2]
MANIFESTS = [REPO / 'package.xml', REPO / 'msg_defs' / 'package.xml']


@pytest.mark.linter
@pytest.mark.xmllint
def test_xmllint(tmp_path):
    copies = []
    for index, manifest in enumerate(MANIFESTS):
        copy = tmp_path / f'{index}' / 'package.xml'
        copy.parent.mkdir()
        copy.write_text(re.sub(r'<\?xml-model[^>]*\?>\n', '', manifest.read_text()))
        copies.append(str(copy))
    assert main(argv=copies) == 0, 'Found errors'


@pytest.mark.linter
@pytest.mark.xmllint
@pytest.mark.parametrize('manifest', MANIFESTS, ids=lambda p: p.parent.name)
def test_package_xml_is_valid_format_3(manifest):
    package = parse_package(str(manifest))   # raises InvalidPackage on any violation
    package.validate()
    assert package.package_format == 3
    assert '<?xml-model href="http://download.ros.org/schema/package_format3.xsd"' in \
        manifest.read_text()
