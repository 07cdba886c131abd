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

"""The node's short path: ``python -m lfd_ambiguity.ambiguity_node --ros-args ...``."""

from lfd_ambiguity.node.ambiguity_node import main
from lfd_ambiguity.node.stopping import leave

if __name__ == '__main__':
    leave(main())
