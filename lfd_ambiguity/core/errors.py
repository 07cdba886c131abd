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

"""Errors of the core; each message names what was wrong so a user can fix it."""


class LfdError(ValueError):
    """Base of every refusal the core makes; ``reason`` is a short machine-readable code."""

    def __init__(self, message: str, reason: str = 'invalid') -> None:
        super().__init__(message)
        self.reason = reason


class ConfigError(LfdError):
    """The configuration (value sets, spaces, cart sets) is not usable."""


class DemonstrationError(LfdError):
    """A demonstration, feedback or candidate instance does not fit its primitive."""


class JournalError(LfdError):
    """The journal cannot be opened, does not match the configuration, or cannot be written."""
