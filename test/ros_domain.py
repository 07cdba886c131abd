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

"""Imported by the conftest of each folder whose tests run ROS: one private domain per run."""

import os

from lfd_ambiguity.tools.launching import reserve_domain_id

# Before anything imports rclpy: every node of this run, ours and the tests', shares a domain
# no other concurrent run is likely to use, and discovery never leaves the machine. A module
# is imported once per process, so the folders that import this share one reservation.
DOMAIN_ID = reserve_domain_id()
os.environ['ROS_DOMAIN_ID'] = str(DOMAIN_ID)
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
