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
The node's learning state for every primitive, behind one facade with no ROS in it.

The ROS adapter translates messages into these calls and their results back into messages;
everything that decides (validation, learning, choosing, counting refusals) happens here.
Every state change is an :class:`Event` that goes through one pipeline, :meth:`_pipeline`:
admit (validate), dedupe (recognise a re-sent id), journal (durably), apply, tally. Single
events, bursts (one journal commit), replay and lfd_plot's journal reader all take it. A new
kind of event (e.g. teacher feedback) adds a (check, apply) pair to ``_kinds`` and an entry
method that builds its Event; journaling, replay and idempotence then come with it.
"""

from collections import Counter, OrderedDict
from collections.abc import Mapping   # typing.Mapping's isinstance is much slower
from functools import lru_cache
import time
from typing import Any, Callable, Iterable, Iterator, NamedTuple, Optional, Sequence
import uuid

from .acting.candidates import Candidates, KnownRows, validated
from .acting.choosers import Choice, kept_support_choices, MAX_KEPT_CHOICES, MAX_KEPT_VALUES
from .acting.explanations import explain, Explanations
from .acting.intents import Intent
from .acting.strategies import choose_with, DEFAULT_STRATEGY, STRATEGIES
from .acting.suggestions import DEFAULT_CRITERION, suggest, Suggestions
from .config import PrimitiveConfig
from .errors import ConfigError, DemonstrationError, JournalError, LfdError
from .feedback.budget import unbounded
from .learner import IntentionLearner, SpaceReport
from .limits import check_choice, check_known, check_pairs, check_text, MAX_TOP_N
from .persistence import snapshots
from .persistence.events import Applied, DEMONSTRATION, Event, FEEDBACK, RESET
from .persistence.fingerprint import describe, fingerprint
from .persistence.journal import IdJournaled, Journal, JournalEntry, JournalHealth
from .spaces.value_sets import Instance

Pairs = Sequence[tuple[str, str]]
#: What happens to an input, as tallied per event kind (``<kind>.<outcome>``).
OUTCOMES = ('received', 'accepted', 'duplicate', 'refused')
#: Records the admitted events of one pipeline run (one journal commit); returns their sequences.
Recorder = Callable[[list[Event]], Sequence[Optional[int]]]
#: Journaled events between two snapshots of the learning state, at least (docs/journal.md):
#: start-up restores the latest and replays at most this many events after it.
SNAPSHOT_EVERY = 5_000
#: A snapshot waits for at least this share (1/SNAPSHOT_SHARE) of the state's entries in events.
SNAPSHOT_SHARE = 10
#: With a journal, the ids the session keeps in memory; older ones are asked of the journal.
RECENT_IDS = 4096
#: Most normalised demonstrations (one per primitive and instance) kept with their JSON and
#: digest, for a repeated instance's event to reuse; the memo starts afresh when full.
EVENT_TEMPLATES = 4096


class ReplayInterrupted(KeyboardInterrupt):
    """A stop (SIGINT, SIGTERM) asked for while the journal was being replayed."""


class _Taken(NamedTuple):
    """An event the pipeline took: applied (journaled as ``sequence``) or a duplicate."""

    event: Event
    duplicate: bool = False
    sequence: Optional[int] = None
    demonstrations_cleared: int = 0


class TeachingSession:
    """All primitives a node learns; refusals raise LfdError and change nothing."""

    def __init__(self, configs: Mapping[str, PrimitiveConfig],
                 journal: Optional[Journal] = None,
                 choose_strategy: str = DEFAULT_STRATEGY,
                 snapshot_every: int = SNAPSHOT_EVERY,
                 interrupted: Callable[[], bool] = bool) -> None:
        self.configs = dict(configs)
        try:
            self.choose_strategy = check_choice(choose_strategy, STRATEGIES, 'strategy',
                                                'unknown_strategy')
        except LfdError as error:
            raise ConfigError(f'choose_strategy: {error}', error.reason) from None
        self.learners: dict[str, IntentionLearner] = {
            name: config.learner() for name, config in configs.items()}
        self.journal = journal
        #: The configured names check_known accepts (all of them in a valid configuration).
        self._checked_names = frozenset(name for name in self.learners if _known_name(
            name, self.primitives))
        #: Inputs of this run by ``<kind>.<outcome>``: received, accepted, duplicate, refused.
        self.tally: Counter[str] = Counter()
        #: Refusals of this run by reason code.
        self.refused: Counter[str] = Counter()
        #: Events rebuilt from the journal at start.
        self.replayed = 0
        #: Journal sequence of the snapshot the start-up restored (0: none), and the events
        #: replayed after it; a note when a snapshot could not be used.
        self.restored_from = 0
        self.tail = 0
        self.snapshot_note = ''
        #: Why the last snapshot could not be written ('' if it was; the events are safe).
        self.snapshot_error = ''
        #: Seconds the start-up took to restore and replay (0 without a journal).
        self.start_seconds = 0.0
        self.snapshot_every = snapshot_every
        #: Digest per (kind, id): every id without a journal; with one, the recent ids only
        #: (older ones are asked of the journal's unique index).
        self._seen: OrderedDict[tuple[str, str], bytes] = OrderedDict()
        self._lookup = False         # ask the journal for ids not in _seen
        self._events = 0             # journaled events the state holds
        self._sequence = 0           # journal sequence of the last of them
        self._snapshot_at = 0        # events held at the last snapshot
        self._consistent = True      # false while an event is between journal and state
        self._uncounted: Counter[str] = Counter()   # what replay would tally: nothing kept
        #: (primitive, instance) -> its normalised demonstration (JSON and digest computed).
        self._templates: dict[tuple[str, tuple[str, ...]], Event] = {}
        #: (primitive, named values as a message gives them: a list of pairs) that passed
        #: their checks -> the instance they name and its normalised event.
        self._checked: dict[tuple[str, tuple], tuple[Instance, Event]] = {}
        self._known_rows = KnownRows()   # compact choose rows validated before
        #: Per event kind: validate (return the normalised event), then apply (return the
        #: demonstrations it forgot).
        self._kinds: dict[str, tuple[Callable[[Event], Event], Callable[[Event], int]]] = {
            DEMONSTRATION: (self._check_demonstration, self._apply_demonstration),
            FEEDBACK: (self._check_feedback, self._apply_feedback),
            RESET: (self._check_reset, self._apply_reset),
        }
        if journal is not None:
            self._start(journal, interrupted)

    @property
    def primitives(self) -> tuple[str, ...]:
        """Names of the configured primitives, in configuration order."""
        return tuple(self.learners)

    @property
    def accepted(self) -> int:
        """Count the demonstrations accepted in this run."""
        return self.tally[f'{DEMONSTRATION}.accepted']

    def learner(self, primitive: str) -> IntentionLearner:
        """Return the learner of ``primitive``; refuse an unknown or empty name."""
        if type(primitive) is str:   # a configured name passes check_known: looked up at once
            found = self.learners.get(primitive)
            if found is not None and primitive in self._checked_names:
                return found
        return self.learners[check_known(primitive, self.primitives, 'primitive',
                                         'unknown_primitive')]

    def intent(self, primitive: str) -> Intent:
        """Return a primitive's most probable intention, for intent/<primitive>; may refuse."""
        return self.learner(primitive).intent()

    def parameter_names(self, primitive: str) -> tuple[str, ...]:
        """Return a primitive's parameter names in order, to name the values of an instance."""
        return tuple(self.learner(primitive).primitive.parameters)

    def refuse(self, error: LfdError) -> LfdError:
        """Count a refusal by its reason and hand the error back for logging, without frames."""
        self.refused[error.reason] += 1
        # Kept in a list of outcomes, its traceback would hold the input in a reference cycle
        # (megabytes a refused message) until the garbage collector happens to run.
        return error.with_traceback(None)

    def outcomes(self, kind: str) -> dict[str, int]:
        """Return this run's count of each outcome of one event kind (0 for none yet)."""
        return dict(zip(OUTCOMES, map(self.tally.__getitem__, _tally_keys(kind))))

    def counts(self) -> list[tuple[str, int]]:
        """Return this run's inputs by kind and outcome, refusals by reason, events replayed."""
        return ([(key, self.tally[key]) for key in sorted(self.tally)]
                + [(f'refused.{reason}', count) for reason, count in sorted(self.refused.items())]
                + [('replayed', self.replayed)])

    # -- the one path that changes state ---------------------------------------------------

    def _pipeline(self, events: Sequence[Event], record: Recorder,
                  live: bool = True) -> list[_Taken | LfdError]:
        """
        Admit, dedupe, journal, apply and tally events: the only way the learning state changes.

        Each event is admitted alone (a refusal, returned as its LfdError, loses none of the
        others); the admitted ones go to ONE ``record`` call (one journal commit) and are
        applied only after it returned; if it fails, all of them are refused. A re-sent event
        (same kind and id, same content) is a duplicate and changes nothing; the same id with
        other content is refused (``id_conflict``). Replay (``live`` false) counts nothing.

        With a journal, an id that is not among the recent ones held in memory is not looked
        up before the commit: the journal's unique index refuses the commit of an id it holds
        (IdJournaled, nothing written), and only then is each id asked of the journal and the
        events admitted again.
        """
        tally = self.tally if live else self._uncounted
        refuse = self.refuse if live else _same
        taken, admitted, pending = self._admit_all(events, False)
        self._consistent = False   # until every recorded event is applied
        try:
            try:
                sequences = record([event for _, event in admitted])
            except IdJournaled:   # an id of an earlier run: look every id up, then commit
                taken, admitted, pending = self._admit_all(events, True)
                sequences = record([event for _, event in admitted])
        except LfdError as error:
            self._consistent = True
            for index, event in admitted:
                taken[index] = error
            self._count_admission(events, taken, tally, refuse)
            return taken
        self._count_admission(events, taken, tally, refuse)
        for (index, event), sequence in zip(admitted, sequences):
            key = (event.kind, event.event_id)
            cleared = self._kinds[event.kind][1](event)
            self._remember(key, pending[key])
            if sequence is not None:
                self._events += 1
                self._sequence = sequence
            tally[_tally_keys(event.kind)[1]] += 1
            taken[index] = _Taken(event, False, sequence, cleared)
        self._consistent = True
        if live and self._snapshot_due():
            self._write_snapshot()
        return taken

    def _admit_all(self, events: Sequence[Event], lookup: bool
                   ) -> tuple[list[_Taken | LfdError], list[tuple[int, Event]],
                              dict[tuple[str, str], bytes]]:
        """
        Admit each event alone; return what became of each, the admitted ones and their digests.

        ``lookup``: ask the journal for ids not held in memory (else its commit decides).
        Nothing is counted here: the events may be admitted again after IdJournaled.
        """
        taken: list[_Taken | LfdError] = []
        admitted: list[tuple[int, Event]] = []   # (index in taken, event) awaiting the record
        pending: dict[tuple[str, str], bytes] = {}
        for event in events:
            try:
                event, known = self._admit(event, pending, lookup)
            except LfdError as error:
                taken.append(error)
                continue
            if known is None:
                pending[(event.kind, event.event_id)] = event.digest()
                admitted.append((len(taken), event))
            taken.append(_Taken(event, known is not None))
        return taken, admitted, pending

    def _count_admission(self, events: Sequence[Event], taken: list[_Taken | LfdError],
                         tally: Counter, refuse: Callable[[LfdError], LfdError]) -> None:
        """Tally what became of each event (received, duplicate or refused) and count refusals."""
        for index, (event, outcome) in enumerate(zip(events, taken)):
            received, _, duplicate, refused = _tally_keys(event.kind)
            tally[received] += 1
            if isinstance(outcome, LfdError):
                tally[refused] += 1
                taken[index] = refuse(outcome)
            elif outcome.duplicate:
                tally[duplicate] += 1

    def _admit(self, event: Event, pending: Mapping[tuple[str, str], bytes],
               lookup: bool = True) -> tuple[Event, Optional[bytes]]:
        """
        Validate and normalise an event; return it with the digest its id already has, if any.

        The same id already used for other content is refused (``id_conflict``). Without
        ``lookup`` an id not held in memory is taken for new (the journal's commit decides).
        """
        handlers = self._kinds.get(event.kind)
        if handlers is None:
            raise LfdError(f'unknown event kind {event.kind!r}', 'unknown_event_kind')
        event = handlers[0](event)
        key = (event.kind, event.event_id)
        seen = pending.get(key) or self._known(key, lookup)
        if seen is not None and seen != event.digest():
            raise LfdError(f'{event.kind} id {event.event_id!r} was already used with other '
                           f'content; a re-sent {event.kind} must repeat it exactly',
                           'id_conflict')
        return event, seen

    def _known(self, key: tuple[str, str], lookup: bool = True) -> Optional[bytes]:
        """
        Return the digest of the event journaled or applied under ``key``, or None.

        Without ``lookup``, only the ids held in memory (the journal's commit refuses others).
        """
        digest = self._seen.get(key)
        if not self._lookup:
            return digest
        if digest is not None:
            self._seen.move_to_end(key)
            return digest
        if not lookup:
            return None
        digest = self.journal.digest(*key)   # the unique index: ids of earlier runs
        if digest is not None:
            self._remember(key, digest)
        return digest

    def _remember(self, key: tuple[str, str], digest: bytes) -> None:
        """Keep an id's digest: all of them without a journal, the most recent with one."""
        self._seen[key] = digest
        if self._lookup and len(self._seen) > RECENT_IDS:
            self._seen.popitem(last=False)

    def _applied(self, taken: _Taken | LfdError) -> Applied | LfdError:
        """Hand an outcome out with its primitive's state as it is now."""
        if isinstance(taken, LfdError):
            return taken
        return Applied(taken.event, self.report(taken.event.primitive), taken.duplicate,
                       taken.sequence, taken.demonstrations_cleared)

    def _record_one(self, admitted: list[Event]) -> list[Optional[int]]:
        """Journal a lone event in its own transaction (nothing when it was not admitted)."""
        if self.journal is None:
            return [None] * len(admitted)
        return [self.journal.append(event) for event in admitted]

    def _record_burst(self, admitted: list[Event]) -> list[Optional[int]]:
        """Journal a burst in ONE transaction (group commit)."""
        sequences = (self.journal.append_many(admitted) if self.journal is not None
                     else [None] * len(admitted))
        # A committed burst lists its accepted count on /diagnostics, none included.
        self.tally[f'{DEMONSTRATION}.accepted'] += 0
        return sequences

    def apply(self, event: Event) -> Applied:
        """
        Validate, journal (its own commit), then apply one event, through the pipeline.

        A re-sent event (same kind and id, same content) changes nothing and is reported as a
        duplicate; the same id with different content is refused (``id_conflict``).
        """
        (outcome,) = self._pipeline([event], self._record_one)
        if isinstance(outcome, LfdError):
            raise outcome
        return self._applied(outcome)

    def apply_many(self, events: Sequence[Event]) -> list[Applied | LfdError]:
        """
        Apply a burst of demonstrations with one journal commit; one outcome per event.

        Each is validated alone (a refusal, returned as its LfdError, loses none of the
        others); the admitted ones are journaled in ONE transaction and applied only after it
        committed. A demonstration's validity depends on feedback only, never on another
        demonstration, so validating the whole burst first is exact. Every Applied carries
        its primitive's state after the whole burst. Other kinds go one by one via apply.
        """
        if any(event.kind != DEMONSTRATION for event in events):
            return [self._applied(self._pipeline([event], self._record_one)[0])
                    for event in events]
        return [self._applied(t) for t in self._pipeline(events, self._record_burst)]

    def replay(self, journal: Journal) -> Iterator[Event]:
        """
        Bind ``journal`` to this configuration and rebuild the state from it, event by event.

        Every journaled event takes the live pipeline, already recorded and counted only in
        ``replayed``; one it refuses, or an id journaled twice, means the journal is corrupt.
        Yields each event once applied, for a reader of the state after each (lfd_plot).
        Snapshots are not used: this is the whole history (start-up uses :meth:`_start`).
        """
        journal.bind(self._descriptions())
        return self._replay(journal, journal.entries(), bool)

    def _replay(self, journal: Journal, entries: Iterable[JournalEntry],
                interrupted: Callable[[], bool]) -> Iterator[Event]:
        """Replay journaled entries through the pipeline; stop at once when ``interrupted``."""
        for entry in entries:
            if interrupted():
                raise ReplayInterrupted(f'interrupted after replaying {self.tail} events')
            with unbounded():   # what was acknowledged is rebuilt, however long it takes
                (outcome,) = self._pipeline([entry.event], _recorded(entry.sequence),
                                            live=False)
            if not isinstance(outcome, LfdError) and outcome.duplicate:
                outcome = LfdError('its id was journaled twice', 'duplicate_id')
            if isinstance(outcome, LfdError):
                raise JournalError(
                    f'journal {journal.path}: event #{entry.sequence} ({entry.event.kind} '
                    f'{entry.event.event_id!r}) cannot be replayed: {outcome}',
                    'journal_corrupt')
            self.replayed += 1
            self.tail += 1
            yield outcome.event

    def _start(self, journal: Journal, interrupted: Callable[[], bool]) -> None:
        """
        Bind the journal, restore its latest snapshot and replay only the events after it.

        A snapshot that cannot be used is set aside with a note (``snapshot_note``) and every
        event is replayed instead, which verifies each; a new snapshot is then written. Ids
        are from then on asked of the journal, so the session holds only recent ones.
        """
        started = time.perf_counter()
        self._consistent = False
        journal.bind(self._descriptions())
        after = self._restore(journal, interrupted)
        for _ in self._replay(journal, journal.entries(after=after), interrupted):
            pass
        self._consistent = True
        self._lookup = True
        while len(self._seen) > RECENT_IDS:
            self._seen.popitem(last=False)
        if self._snapshot_due() or (self.snapshot_note and self._events):
            self._write_snapshot()
        self.start_seconds = time.perf_counter() - started

    def _descriptions(self) -> dict[str, Any]:
        return {name: describe(c) for name, c in self.configs.items()}

    def _fingerprints(self) -> dict[str, str]:
        return {name: fingerprint(d) for name, d in self._descriptions().items()}

    def _restore(self, journal: Journal, interrupted: Callable[[], bool]) -> int:
        """Restore the latest usable snapshot; return its sequence (0: replay everything)."""
        try:
            latest = journal.latest_snapshot()
        except JournalError as error:
            if error.reason != 'journal_corrupt':
                raise
            self.snapshot_note = f'the latest snapshot is unusable ({error})'
            return 0
        if latest is None:
            return 0
        try:
            return self.restore(*latest, interrupted=interrupted)
        except snapshots.SnapshotError as error:
            self.snapshot_note = f'the snapshot at event #{latest[0]} is unusable ({error})'
            return 0

    def restore(self, sequence: int, data: Mapping[str, Any],
                interrupted: Callable[[], bool] = bool) -> int:
        """
        Become the state of a snapshot taken after journal event ``sequence``; return it.

        A snapshot that does not fit this configuration raises SnapshotError and leaves every
        primitive fresh.
        """
        try:
            events, states = snapshots.decode(data, self._fingerprints())
            for name, state in states.items():
                if interrupted():
                    raise ReplayInterrupted('interrupted while restoring the snapshot')
                self.learners[name].restore(state)
        except snapshots.SnapshotError:
            for learner in self.learners.values():
                learner.reset()
            raise
        self.restored_from = self._sequence = sequence
        self.replayed = self._events = self._snapshot_at = events
        return sequence

    # -- snapshots -------------------------------------------------------------------------

    @property
    def last_sequence(self) -> int:
        """Journal sequence of the last event the state holds (0: none)."""
        return self._sequence

    def snapshot_state(self) -> dict[str, Any]:
        """Return the learning state of every primitive as a snapshot (plain JSON values)."""
        return snapshots.encode({name: learner.state() for name, learner in
                                 self.learners.items()}, self._fingerprints(), self._events)

    def _snapshot_due(self) -> bool:
        """
        Tell whether a snapshot is due: every ``snapshot_every`` journaled events at least.

        Never more often than every tenth of the state's entries: writing snapshots then
        costs at most about ten entries per event however large the state grows, and the
        events replayed after one (a tenth of the state) cost about what restoring it does.
        """
        held = self._events - self._snapshot_at
        if self.journal is None or self.snapshot_every <= 0 or held <= 0:
            return False
        return held >= max(self.snapshot_every, self._state_size() // SNAPSHOT_SHARE)

    def _state_size(self) -> int:
        return sum(len(learner.demonstrated) + len(learner.confirmed) + len(learner.negatives)
                   for learner in self.learners.values())

    def _write_snapshot(self) -> Optional[int]:
        """Write the state as the journal's latest snapshot; a failure only leaves a note."""
        try:
            self.journal.write_snapshot(self._sequence, self.snapshot_state())
        except JournalError as error:   # every event is journaled: the next start replays
            self.snapshot_error = str(error)
            return None
        self._snapshot_at, self.snapshot_error = self._events, ''
        return self._sequence

    def snapshot(self) -> Optional[int]:
        """Write a snapshot now (if anything changed since the last); return its sequence."""
        if self.journal is None or not self._consistent or self._events == self._snapshot_at:
            return None
        return self._write_snapshot()

    # -- event kinds -----------------------------------------------------------------------

    def _event_id(self, event: Event, what: str) -> str:
        check_text(event.event_id, f'{what} id')
        if not event.event_id:
            raise LfdError(f'{what} has an empty id (ids make re-sent messages harmless)',
                           'empty_id')
        return event.event_id

    def _check_demonstration(self, event: Event) -> Event:
        learner = self.learner(event.primitive)
        self._event_id(event, 'demonstration')
        raw = event.payload.get('parameters') if isinstance(event.payload, Mapping) else None
        try:
            key = (event.primitive, tuple(raw)) if type(raw) is list else None
            known = self._checked.get(key)
        except TypeError:   # unhashable pieces (lists): checked in full below
            key, known = None, None
        if known is not None:   # the same pairs always pass the same checks and name the same
            learner.check_demonstrated(known[0])   # instance; the negatives are asked each time
            return known[1].with_id(event.event_id)
        pairs = _payload_pairs(event.payload, 'parameters')
        check_pairs(pairs, event.primitive)
        instance = learner.check_demonstration(pairs)
        template = self._templates.get((event.primitive, instance))
        if template is None:   # teachers repeat instances: their JSON and digest are reused
            template = Event(DEMONSTRATION, event.primitive, '',
                             {'parameters': learner.primitive.named(instance)})
            template.digest()
            if len(self._templates) >= EVENT_TEMPLATES:
                self._templates.clear()
            self._templates[(event.primitive, instance)] = template
        if key is not None and all(type(p) is tuple for p in raw):
            # Kept only once they named an instance: bounded in size.
            if len(self._checked) >= EVENT_TEMPLATES:
                self._checked.clear()
            self._checked[key] = (instance, template)
        return template.with_id(event.event_id)

    def _apply_demonstration(self, event: Event) -> int:
        # Admitted: its payload is the checked instance, named in parameter order.
        named = event.payload['parameters']
        self.learners[event.primitive].demonstrate(named, checked=tuple(named.values()))
        return 0

    def _check_feedback(self, event: Event) -> Event:
        learner = self.learner(event.primitive)
        self._event_id(event, 'feedback')
        pairs = _payload_pairs(event.payload, 'parameters')
        correct = event.payload.get('correct')
        if not isinstance(correct, bool):
            raise DemonstrationError('feedback payload needs a boolean "correct"', 'bad_payload')
        check_pairs(pairs, event.primitive)
        instance = learner.check_feedback(pairs, correct)
        return Event(FEEDBACK, event.primitive, event.event_id,
                     {'parameters': learner.primitive.named(instance), 'correct': correct})

    def _apply_feedback(self, event: Event) -> int:
        self.learners[event.primitive].feedback(event.payload['parameters'],
                                                event.payload['correct'])
        return 0

    def _check_reset(self, event: Event) -> Event:
        self.learner(event.primitive)
        self._event_id(event, 'reset')
        if event.payload:
            raise LfdError('a reset carries no payload', 'bad_payload')
        return Event(RESET, event.primitive, event.event_id, {})

    def _apply_reset(self, event: Event) -> int:
        learner = self.learners[event.primitive]
        cleared = learner.demonstrations
        learner.reset()
        return cleared

    # -- entry points ----------------------------------------------------------------------

    def demonstrate(self, primitive: str, pairs: Pairs,
                    event_id: Optional[str] = None) -> SpaceReport:
        """Apply one demonstration; return the primitive's new state (None id: anonymous)."""
        return self.apply(Event(DEMONSTRATION, primitive, _anonymous(event_id),
                                {'parameters': [list(p) for p in _items(pairs)]})).report

    def reset(self, primitive: str, event_id: Optional[str] = None) -> Applied:
        """Forget every demonstration of one primitive (journaled like a demonstration)."""
        return self.apply(Event(RESET, primitive, _anonymous(event_id)))

    def give_feedback(self, primitive: str, pairs: Pairs, correct: bool,
                      event_id: Optional[str] = None) -> Applied:
        """Apply the teacher's verdict on an attempt (right or wrong); None id: anonymous."""
        return self.apply(Event(FEEDBACK, primitive, _anonymous(event_id),
                                {'parameters': [list(p) for p in _items(pairs)],
                                 'correct': correct}))

    def feedback(self, primitive: str, pairs: Pairs, correct: bool,
                 event_id: Optional[str] = None) -> SpaceReport:
        """Apply the teacher's verdict on an attempt (right or wrong); return the new state."""
        return self.give_feedback(primitive, pairs, correct, event_id).report

    def _candidates(self, learner: IntentionLearner, candidates: Sequence[Pairs]
                    ) -> Candidates:
        """Validate candidate instances, each distinct one once; refusals name the index."""
        rows = [tuple(c) if isinstance(c, (list, tuple)) else tuple(_items(c))
                for c in candidates]
        return validated(learner.primitive, rows, _same)

    def _chosen(self, primitive: str, strategy: str,
                candidates: Callable[[IntentionLearner], Candidates]) -> Choice:
        """Validate (primitive, candidates, strategy, in this order), then choose."""
        self.tally['choose.received'] += 1
        try:
            learner = self.learner(primitive)
            given = candidates(learner)
            chosen = check_choice(check_text(strategy, 'strategy') or self.choose_strategy,
                                  STRATEGIES, 'strategy', 'unknown_strategy')
            return choose_with(chosen, learner.hypotheses, learner.positives,
                               learner.posterior, given)
        except LfdError as error:
            self.tally['choose.refused'] += 1
            raise self.refuse(error)

    def _refused_choice(self, error: LfdError) -> LfdError:
        """Count a choose request refused before it reached validation."""
        self.tally['choose.received'] += 1
        self.tally['choose.refused'] += 1
        return self.refuse(error)

    def choose(self, primitive: str, candidates: Sequence[Pairs] = (),
               strategy: str = '', names: Sequence[str] = (),
               values: Sequence[str] = ()) -> Choice:
        """
        Answer choose-parameters; candidates are validated, each named by its index.

        Candidates come as instances (``candidates``) or in the compact form (``names`` and
        ``values``, see :meth:`choose_rows`), never both.
        """
        if names or values:
            if candidates:
                raise self._refused_choice(DemonstrationError(
                    'give candidates either as Instance[] or in the compact form '
                    '(candidate_parameters, candidate_values), not both', 'mixed_candidates'))
            return self.choose_rows(primitive, names, values, strategy)
        return self._chosen(primitive, strategy,
                            lambda learner: self._candidates(learner, candidates))

    def choose_rows(self, primitive: str, names: Sequence[str], values: Sequence[str],
                    strategy: str = '') -> Choice:
        """
        Answer choose-parameters for candidates given as rows of values (the compact form).

        ``values`` holds one value per name in ``names`` for each candidate, row after row.
        Each distinct row is validated once, the names once for all rows.
        """
        width = len(names)
        if width == 0 or len(values) % width:
            raise self._refused_choice(DemonstrationError(
                f'compact candidates: {len(values)} values do not fill rows of the '
                f'{width} names in candidate_parameters', 'ragged_candidates'))
        kept, key, found = self._kept_choice(primitive, strategy, names, values)
        if found is not None:   # this state answered this very request before
            self.tally['choose.received'] += 1
            return found
        flat = iter(values)
        rows = list(zip(*([flat] * width)))   # consecutive groups of ``width`` values
        names = tuple(names)
        choice = self._chosen(primitive, strategy, lambda learner: validated(
            learner.primitive, rows, lambda row: tuple(zip(names, row)), names,
            self._known_rows.of(learner.primitive, names)))
        if kept is not None:
            if len(kept) >= MAX_KEPT_CHOICES:
                kept.clear()
            kept[key] = choice
        return choice

    def _kept_choice(self, primitive: str, strategy: str, names: Sequence[str],
                     values: Sequence[str]) -> tuple[Optional[dict], tuple, Optional[Choice]]:
        """
        Return the support choices the current state keeps, this request's key and its choice.

        (None, (), None) for another strategy, an unknown primitive, a request too large to
        keep or one that does not hash: those are answered without.
        """
        if (strategy or self.choose_strategy) != 'support' or not isinstance(primitive, str) \
                or len(values) > MAX_KEPT_VALUES:
            return None, (), None
        learner = self.learners.get(primitive)
        if learner is None:
            return None, (), None
        kept = kept_support_choices(learner.hypotheses)
        try:
            # One string for the rows (a deserialised request's strings are new: hashing and
            # comparing one string costs far less than hundreds), exact as long as no value
            # holds the separator (no valid value does: those requests are not kept).
            joined = '\x00'.join(values)
            if joined.count('\x00') != max(0, len(values) - 1):
                return None, (), None
            key = (tuple(names), len(values), joined)
            return kept, key, kept.get(key)
        except TypeError:   # not strings, or names that do not hash
            return None, (), None

    def explain(self, primitive: str, top_n: int, containing: Pairs = ()) -> Explanations:
        """Return the ``top_n`` most probable hypotheses of a primitive with phrases."""
        try:
            learner = self.learner(primitive)
            if not 1 <= top_n <= MAX_TOP_N:
                raise LfdError(f'top_n must be between 1 and {MAX_TOP_N}, got {top_n}',
                               'bad_top_n')
            items = _items(containing)
            check_pairs(items, primitive)
            instance = learner.primitive.instance(items) if items else None
            return explain(learner.posterior(), top_n, instance)
        except LfdError as error:
            raise self.refuse(error)

    def suggest(self, primitive: str, candidates: Sequence[Pairs] = (),
                criterion: str = '') -> Suggestions:
        """Rank what the teacher could show next by its expected effect (exact)."""
        try:
            learner = self.learner(primitive)
            instances = self._candidates(learner, candidates).instances()
            return suggest(learner, instances, criterion or DEFAULT_CRITERION)
        except LfdError as error:
            self.tally['choose.refused'] += 1
            raise self.refuse(error)

    def report(self, primitive: str) -> SpaceReport:
        """Return the current state of one primitive."""
        return self.learner(primitive).report()

    def journal_health(self) -> Optional[JournalHealth]:
        """Return the journal's health, or None when running without one."""
        return self.journal.health() if self.journal is not None else None

    def close(self) -> None:
        """Write a snapshot of a clean stop, then close the journal, releasing its lock."""
        if self.journal is not None:
            try:
                self.snapshot()
            finally:
                self.journal.close()


@lru_cache(maxsize=64)
def _tally_keys(kind: str) -> tuple[str, ...]:
    """Return the tally's keys of one event kind, in the order of OUTCOMES (built once)."""
    return tuple(f'{kind}.{outcome}' for outcome in OUTCOMES)


def _known_name(name: str, primitives: Sequence[str]) -> bool:
    """Tell whether check_known accepts a configured primitive name."""
    try:
        check_known(name, primitives, 'primitive', 'unknown_primitive')
    except LfdError:
        return False
    return True


def _anonymous(event_id: Optional[str]) -> str:
    """Give an event without an id one nobody else can send, so it is never a duplicate."""
    return f'anonymous:{uuid.uuid4().hex}' if event_id is None else event_id


def _same(row: Any) -> Any:
    return row


def _recorded(sequence: int) -> Recorder:
    """Record nothing: an event replayed from the journal keeps the sequence it has there."""
    return lambda admitted: [sequence] * len(admitted)


def _items(pairs: Any) -> list[tuple[str, str]]:
    return list(pairs.items()) if isinstance(pairs, Mapping) else list(pairs)


def _payload_pairs(payload: Mapping[str, Any], key: str) -> list[tuple[str, str]]:
    """Read named values from a payload: a name-to-value mapping or a list of pairs."""
    raw = payload.get(key)
    items = _items(raw) if isinstance(raw, (Mapping, list, tuple)) else None
    if items is None:
        raise DemonstrationError(f'payload {key!r} must be named string values', 'bad_payload')
    pairs = []
    for p in items:   # a loop, not nested all(): this runs for every demonstration
        if not (isinstance(p, (list, tuple)) and len(p) == 2
                and isinstance(p[0], str) and isinstance(p[1], str)):
            raise DemonstrationError(f'payload {key!r} must be named string values',
                                     'bad_payload')
        pairs.append((p[0], p[1]))
    return pairs
