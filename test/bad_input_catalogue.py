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
The catalogue of bad input the node refuses (README, "Bad input"), shared by the tests.

Each entry: a name, what is sent, the refusal reason and a fragment the message must hold.
State before every entry: the paper's grip example after demonstration ``seed`` (a green ball).
"""

LONG = 'x' * 300          # past limits.MAX_TEXT (256)
SEED = ('seed', 'grip', [('type', 'ball'), ('colour', 'green')])

#: Demonstrations: (name, id, primitive, parameter pairs, reason, message fragment).
DEMONSTRATIONS = [
    ('unknown primitive', 'b1', 'place', [('type', 'ball'), ('colour', 'red')],
     'unknown_primitive', "unknown primitive 'place' (known: grip)"),
    ('empty primitive name', 'b2', '', [('type', 'ball'), ('colour', 'red')],
     'empty_name', 'the primitive name is empty'),
    ('unknown parameter', 'b3', 'grip', [('type', 'ball'), ('colour', 'red'), ('weight', 'x')],
     'unknown_parameter', "unknown parameter 'weight' (expected type, colour)"),
    ('empty parameter name', 'b4', 'grip', [('type', 'ball'), ('', 'red')],
     'empty_name', 'a parameter has an empty name'),
    ('value outside the value set', 'b5', 'grip', [('type', 'ball'), ('colour', 'purple')],
     'unknown_value', "value 'purple' is not in the value set of 'colour' (red, blue, green)"),
    ('missing parameter', 'b6', 'grip', [('type', 'ball')],
     'missing_parameter', 'missing parameter(s) colour'),
    ('duplicated parameter', 'b7', 'grip',
     [('type', 'ball'), ('type', 'cube'), ('colour', 'red')],
     'duplicate_parameter', "parameter 'type' is given twice"),
    ('empty demonstration id', '', 'grip', [('type', 'ball'), ('colour', 'red')],
     'empty_id', 'demonstration has an empty id'),
    ('id re-used for other content', 'seed', 'grip', [('type', 'cube'), ('colour', 'red')],
     'id_conflict', "demonstration id 'seed' was already used with other content"),
    ('oversized value', 'b10', 'grip', [('type', 'ball'), ('colour', LONG)],
     'oversized_string', "value of parameter 'colour' is 300 characters long (limit 256)"),
    ('oversized primitive name', 'b11', 'p' * 10_000, [('type', 'ball'), ('colour', 'red')],
     'oversized_string', 'primitive name is 10000 characters long (limit 256)'),
    ('oversized id', 'i' * 1000, 'grip', [('type', 'ball'), ('colour', 'red')],
     'oversized_string', 'demonstration id is 1000 characters long (limit 256)'),
    ('oversized parameter name', 'b13', 'grip', [('type', 'ball'), (LONG, 'red')],
     'oversized_string', 'name of parameter entry 1 is 300 characters long'),
    ('too many parameter entries', 'b14', 'grip', [('type', 'ball')] * 65,
     'too_many_parameters', 'grip has 65 parameter entries (limit 64)'),
    ('id that was not UTF-8 (rclpy gives U+FFFD)', 'd\ufffd15', 'grip',
     [('type', 'ball'), ('colour', 'red')], 'bad_text',
     'demonstration id is not valid text: U+FFFD (what bytes that are not UTF-8 become: send '
     'UTF-8) at character 1'),
    ('control character in an id', 'd\x0b16', 'grip', [('type', 'ball'), ('colour', 'red')],
     'bad_text', 'demonstration id is not valid text: the control character U+000B at '
     'character 1'),
    ('control character in a value', 'b17', 'grip', [('type', 'ball'), ('colour', 're\x1bd')],
     'bad_text', "grip: value of parameter 'colour' is not valid text: the control character "
     'U+001B at character 2'),
]

#: choose_parameters requests: (name, primitive, candidates, reason, message fragment).
CHOOSE_REQUESTS = [
    ('choose: unknown primitive', 'place', [], 'unknown_primitive', "unknown primitive 'place'"),
    ('choose: empty primitive name', '', [], 'empty_name', 'the primitive name is empty'),
    ('choose: candidate with a missing parameter', 'grip',
     [[('type', 'ball'), ('colour', 'red')], [('type', 'ball')]],
     'missing_parameter', 'candidate 1: grip: missing parameter(s) colour'),
    ('choose: candidate with an unknown parameter', 'grip',
     [[('type', 'ball'), ('colour', 'red'), ('size', 'big')]],
     'unknown_parameter', "candidate 0: grip: unknown parameter 'size'"),
    ('choose: candidate value outside the value set', 'grip',
     [[('type', 'pyramid'), ('colour', 'red')]],
     'unknown_value', "candidate 0: grip: value 'pyramid' is not in the value set of 'type'"),
    ('choose: too many candidates', 'grip', [[('type', 'ball'), ('colour', 'red')]] * 1025,
     'too_many_candidates', 'candidates: 1025 given (limit 1024)'),
    ('choose: oversized candidate value', 'grip', [[('type', LONG), ('colour', 'red')]],
     'oversized_string', "candidate 0: grip: value of parameter 'type' is 300 characters"),
    ('choose: control character in a candidate value', 'grip',
     [[('type', 'ba\x07ll'), ('colour', 'red')]], 'bad_text',
     "candidate 0: grip: value of parameter 'type' is not valid text: the control character "
     'U+0007 at character 2'),
]

#: choose_parameters strategies: (name, strategy, reason, message fragment).
STRATEGY_REQUESTS = [
    ('choose: unknown strategy', 'greedy', 'unknown_strategy',
     "unknown strategy 'greedy' (expected one of support, most_specific, bayesian)"),
    ('choose: oversized strategy', 's' * 300, 'oversized_string',
     'strategy is 300 characters long (limit 256)'),
]

#: Feedback verdicts: (name, id, primitive, parameter pairs, correct, reason, fragment).
FEEDBACK = [
    ('feedback: value outside the value set', 'f1', 'grip',
     [('type', 'ball'), ('colour', 'purple')], False, 'unknown_value',
     "value 'purple' is not in the value set of 'colour'"),
    ('feedback: missing parameter', 'f2', 'grip', [('colour', 'red')], False,
     'missing_parameter', 'missing parameter(s) type'),
    ('feedback: unknown primitive', 'f3', 'place', [('type', 'ball'), ('colour', 'red')], True,
     'unknown_primitive', "unknown primitive 'place'"),
    ('feedback: wrong on a demonstrated instance', 'f4', 'grip',
     [('type', 'ball'), ('colour', 'green')], False, 'contradicts_demonstration',
     'was demonstrated or confirmed; it cannot also be wrong'),
    ('feedback: empty id', '', 'grip', [('type', 'cube'), ('colour', 'red')], False,
     'empty_id', 'feedback has an empty id'),
    ('feedback: line separator in a parameter name', 'f6', 'grip',
     [('type', 'cube'), ('col\u2028our', 'red')], False, 'bad_text',
     'grip: name of parameter entry 1 is not valid text: the line separator U+2028'),
]

#: reset requests: (name, primitive, id, reason, message fragment).
RESET_REQUESTS = [
    ('reset: unknown primitive', 'place', '', 'unknown_primitive', "unknown primitive 'place'"),
    ('reset: empty primitive name', '', '', 'empty_name', 'the primitive name is empty'),
    ('reset: oversized id', 'grip', 'r' * 400, 'oversized_string',
     'reset id is 400 characters long'),
]

#: The grip example with a numeric size (config/sizes.yaml's bins, size as a power set); its
#: seed demonstrates a green ball of width 0.047, read as size m.
SIZED = {
    'primitives': ['grip'],
    'grip': {'space': 'power_set', 'parameters': ['type', 'colour', 'size'],
             'type': {'values': ['cube', 'ball']},
             'colour': {'values': ['red', 'green', 'blue']},
             'size': {'values': ['s', 'm', 'l', 'xl'], 'bins': [0.03, 0.06, 0.10]}},
}
SIZED_SEED = ('seed', 'grip', [('type', 'ball'), ('colour', 'green'), ('size', '0.047')])
SIZE_BINS = 's < 0.03 <= m < 0.06 <= l < 0.1 <= xl'

#: Text of a binned parameter that names no bin, refused alike in a demonstration, a verdict
#: (topic and give_feedback) and a candidate: (name, size text, reason, message fragment).
NUMERIC = [
    ('size neither a bin name nor a number', 'wide', 'not_in_bins',
     f"grip: value 'wide' of 'size' is neither a bin name nor a number (bins {SIZE_BINS})"),
    ('size NaN', 'nan', 'not_a_finite_number',
     f"grip: value 'nan' of 'size' is not a finite number; give a number or a bin name "
     f'(bins {SIZE_BINS})'),
    ('size infinite', '-inf', 'not_a_finite_number',
     f"grip: value '-inf' of 'size' is not a finite number; give a number or a bin name "
     f'(bins {SIZE_BINS})'),
    ('size too large to be finite', '1e999', 'not_a_finite_number',
     f"grip: value '1e999' of 'size' is too large to be a finite number (bins {SIZE_BINS})"),
]

GRIP = {
    'primitives': ['grip'],
    'grip': {'space': 'power_set', 'parameters': ['type', 'colour'],
             'type': {'values': ['cube', 'ball']},
             'colour': {'values': ['red', 'blue', 'green']}},
}


def _with(path: str, value) -> dict:
    """Return a copy of GRIP with the setting at a dotted ``path`` replaced."""
    import copy
    config = copy.deepcopy(GRIP)
    *parents, last = path.split('.')
    target = config
    for key in parents:
        target = target[key]
    target[last] = value
    return config


#: Configurations: (name, parameter mapping, reason, message fragment).
CONFIGURATIONS = [
    ('empty value set', _with('grip.colour.values', []), 'empty_value_set',
     "value set of parameter 'colour' is empty"),
    ('duplicated value in a value set', _with('grip.colour.values', ['red', 'red']),
     'duplicate_value', "value set of parameter 'colour' lists 'red' twice"),
    ('unknown space kind', _with('grip.space', 'fancy'), 'unknown_space',
     "grip.space: unknown hypothesis space 'fancy'"),
    ('unknown cart-set family', _with('grip.colour.cart_set', 'rainbow'), 'unknown_cart_set',
     "grip.colour: unknown cart set 'rainbow'"),
    ('explicit cart set outside its value set',
     _with('grip.colour', {'values': ['red', 'blue'], 'cart_set': 'explicit',
                           'members': ['red', 'red,pink']}),
     'member_outside_value_set', "'pink' not in"),
    ('explicit cart set without members',
     _with('grip.colour', {'values': ['red'], 'cart_set': 'explicit'}),
     'missing_setting', 'grip.colour.members is not set'),
    ('wildcard token clashes with a value',
     _with('grip.colour', {'values': ['red', '?'], 'cart_set': 'value_or_wildcard'}),
     'wildcard_clash', "grip.colour: value '?' clashes with the wildcard token"),
    ('cart set in the unrestricted space',
     _with('grip', {'space': 'unrestricted', 'parameters': ['type'],
                    'type': {'values': ['a'], 'cart_set': 'power_set'}}),
     'cart_set_in_unrestricted', 'grip.type.cart_set: the unrestricted space has no cart sets'),
    ('non-mapping configuration', ['grip'], 'not_a_mapping',
     'configuration must be a mapping, got list'),
    ('no primitives listed', _with('primitives', []), 'no_primitives',
     'primitives: no primitive configured'),
    ('primitives not set', {'grip': GRIP['grip']}, 'missing_setting', 'primitives is not set'),
    ('primitive listed twice', _with('primitives', ['grip', 'grip']), 'duplicate_primitive',
     "primitives: 'grip' is listed twice"),
    ('invalid primitive name', _with('primitives', ['grip me']), 'bad_name',
     "primitive 'grip me' is not a valid name"),
    ('missing parameter section', _with('grip.parameters', ['type', 'colour', 'size']),
     'missing_section', "grip: missing section 'size'"),
    ('parameter listed twice', _with('grip.parameters', ['type', 'type']),
     'duplicate_parameter', "primitive 'grip' lists parameter 'type' twice"),
    ('value set not a list of strings', _with('grip.type.values', 'cube'), 'bad_type',
     "grip.type.values must be a list of strings, got 'cube'"),
    ('oversized value in a value set', _with('grip.type.values', ['v' * 300]),
     'oversized_string', 'grip.type.values: a value is 300 characters long'),
    ('cart_set not a string', _with('grip.type.cart_set', ['power_set']), 'bad_type',
     "grip.type.cart_set must be a string, got ['power_set']"),
    ('bins not one fewer than the values', _with('grip.colour.bins', [0.5]), 'bad_bins',
     'grip.colour.bins: 1 edge for 3 values (need one fewer edge than values: 2)'),
    ('bins not strictly ascending', _with('grip.colour.bins', [2.0, 1.0]), 'bad_bins',
     'grip.colour.bins: edges must be strictly ascending, but edge 1 (1.0) is not above '
     'edge 0 (2.0)'),
    ('bins not numbers', _with('grip.colour.bins', ['low', 'high']), 'bad_type',
     "grip.colour.bins must be a list of numbers, got ['low', 'high']"),
    ('bins on a parameter that is not listed', _with('grip.size', {'bins': [0.5]}),
     'unlisted_bins', "grip.size.bins: 'size' is not in grip.parameters (type, colour)"),
]


def _journal_with_events(path) -> None:
    """Write a sound journal of the grip example, two demonstrations, closed cleanly."""
    from lfd_ambiguity.core import Journal, primitives_config, TeachingSession
    with Journal(path) as journal:
        session = TeachingSession(primitives_config(GRIP), journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'green'}, 'seed')
        session.demonstrate('grip', {'type': 'cube', 'colour': 'red'}, 'd104')


def _sql(path, *statements: str) -> None:
    import sqlite3
    db = sqlite3.connect(path)
    try:
        for statement in statements:
            db.execute(statement)
        db.commit()
    finally:
        db.close()


def _flipped_id(path) -> None:
    """Change one byte of an event: the issue's id d104 that became d-VT-04."""
    _journal_with_events(path)
    data = bytearray(path.read_bytes())
    at = data.index(b'd104{')   # in the events row: its id, then its payload
    data[at + 1] ^= 0x3B
    path.write_bytes(bytes(data))


def _truncated(path) -> None:
    _journal_with_events(path)
    with open(path, 'r+b') as handle:
        handle.truncate(path.stat().st_size - 357)


def _wal_lost(path) -> None:
    """Leave what a crash and a deleted -wal (or a `cp` of a running node's file) leave."""
    _journal_with_events(path)
    _sql(path, "UPDATE meta SET value = 'running' WHERE key = 'state'")


def _fifo(path) -> None:
    import os
    os.mkfifo(path)


#: Journal files at journal_path: (name, make it at a path, reason, message fragment). Each
#: stops the node at start, exit 2, one line ``journal error: ...``, the file untouched.
JOURNALS = [
    ('0-byte file', lambda path: path.touch(), 'journal_foreign', 'is an empty (0-byte) file'),
    ('text file', lambda path: path.write_text('my notes\n' * 100), 'journal_corrupt',
     'is not an SQLite file'),
    ("another application's SQLite file", lambda path: _sql(path, 'CREATE TABLE photos (x)'),
     'journal_foreign', 'is an SQLite file but not an lfd_ambiguity journal'),
    ('journal of an unknown schema version',
     lambda path: (_journal_with_events(path), _sql(path, 'PRAGMA user_version=99')),
     'journal_version', 'has schema version 99'),
    ('symbolic link', lambda path: path.symlink_to(path.with_name('elsewhere')),
     'journal_not_regular', 'is a symbolic link, not a regular file'),
    ('directory', lambda path: path.mkdir(), 'journal_not_regular', 'is a directory'),
    ('FIFO', _fifo, 'journal_not_regular', 'is a device, FIFO or socket'),
    ('a flipped byte in an event', _flipped_id, 'journal_corrupt',
     'does not match its checksum'),
    ('journal cut short', _truncated, 'journal_corrupt', 'lfd_journal check'),
    ('-wal lost after a crash', _wal_lost, 'journal_wal_lost', 'its -wal file'),
]
