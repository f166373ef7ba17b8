"""The ship's bridge alert management (IEC 62923 over IEC 61162-1): the pure core of ``bridge_alerts``.

The node's inputs (the advisory, the launch window, the ship sensors' status, the launch
phase) become bridge **alerts** with a priority and a state, sent as ALF on every change,
listed by a cyclic ALC and kept alive by a heartbeat HBT; acknowledge and silence commands
(ACN) from the bridge move them through the states, and a command this system refuses for
one of its own alerts is answered with ARC. Time is injected (``now_s`` monotonic s for the
timers, ``utc_clock`` for the sentences' time fields).

Priorities (docs/bridge_alerts.md has the reasoning):

- advisory GO → normal (rectified); CAUTION → caution; NO-GO → caution before a launch
  (the crew must not start one: awareness, no action on a running operation) and
  **warning** once the craft is being lowered (``lowering``, ``splash_zone``: a launch under
  way in conditions judged unsafe needs the officer's attention and an acknowledgement);
  STALE → warning (a safety output that went silent: the bridge must not keep trusting the
  last GO);
- launch window NO-GO (no acceptable start) or STALE → caution; GO / CAUTION → normal; the lift
  window (``lift_window``, ``graph --lift-window``) the same, under its own identifier
  ("Lift NO-GO": no acceptable haul-in; "Lift STALE");
- ship sensors STALE (the gyro or the MRU silent) → warning;
- the lee advice (``lee_advice``: another davit or heading better than the launch held) →
  caution, titled with the level it reaches and described by the advice ("NO-GO now on the
  port davit; GO on the starboard davit"); nothing better, or the advice STALE → normal (the
  advisory's own alert says when the advisor is silent or STALE);
- the recovery advisory (``recovery_advisory``) CAUTION or NO-GO → caution (the craft may not
  come back in this sea: awareness before a launch, no action on one); GO, or STALE → normal
  (the advisory's own alert says when the advisor is silent or STALE).

States (:data:`rescue_craft_sim.nmea.alert_sentences.ALERT_STATES`):

    normal N --warning--> active-unacknowledged U --ACN S--> active-silenced S
                                 |   ^---- silence_s elapsed ----'   |
                                 '--ACN A--> active-acknowledged A <--ACN A
    N --caution--> A (a caution needs no acknowledgement)
    rectified: U or S → rectified-unacknowledged V --ACN A--> N;  A → N
    V --active again--> U;  a caution that becomes a warning → U; a warning that becomes a caution → A

Every change of priority, state or title is a new revision (1..99, wrapping) and one ALF.
Refused (ARC): acknowledge or silence of an alert with nothing to acknowledge or silence (a
caution, normal, already acknowledged), silence of anything but an unacknowledged warning,
responsibility transfer (not offered: category B alerts). Q (repeat) is answered with the
alert's ALF. An ACN from an address not in ``acn_sources``, a malformed line and a
sentence addressed to another system (another mnemonic, identifier or instance) or of
another kind are counted and ignored: never acted on, never answered.
"""
from __future__ import annotations

import ipaddress
import time
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from rescue_craft_sim.nmea.alert_sentences import (AlertReport, alc_sentences, alf_sentences, arc_sentence,
                                                   hbt_sentence, parse_acn)
from rescue_craft_sim.nmea.sentences import SentenceError, datagram, next_line_count, parse_sentence, split_datagram
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.settings.config_io import ParameterError, choice, integer, num, text
from rescue_craft_sim.settings.topics import ADVISORY, LAUNCH_WINDOW, LEE_ADVICE, LIFT_WINDOW, RECOVERY_ADVISORY

FRAMINGS = ('plain', 'iec61162-450')
LOWERING_PHASES = ('lowering', 'splash_zone')
IGNORED_CAUSES = ('unauthorised', 'malformed', 'foreign')


@dataclass(frozen=True)
class AlertDefinition:
    key: str
    identifier: int
    what: str                 # the title's first word(s)


SHIP_SENSORS = 'ship_sensors'   # the alert of the ship_sensors node's status
ALERTS = (AlertDefinition(ADVISORY, 10001, 'Launch'),
          AlertDefinition(LAUNCH_WINDOW, 10002, 'Window'),
          AlertDefinition(SHIP_SENSORS, 10003, 'Sensors'),
          AlertDefinition(LEE_ADVICE, 10004, 'Lee'),
          AlertDefinition(RECOVERY_ADVISORY, 10005, 'Recovery'),
          AlertDefinition(LIFT_WINDOW, 10006, 'Lift'))
"""This system's alerts (manufacturer-specific identifiers, qualified by ``mnemonic``)."""


@dataclass(frozen=True)
class BridgeAlertSettings:
    """``bridge_alerts`` parameters (ROS parameters through this schema)."""

    destination_host: str = text('127.0.0.1', 'where the sentences go (UDP); a -450 multicast group on a ship',
                                 read_only=True)
    destination_port: int = integer(60010, 'UDP port the sentences go to', lo=1, hi=65535, read_only=True)
    listen_host: str = text('127.0.0.1', 'address the ACN commands are received on', read_only=True)
    listen_port: int = integer(60011, 'UDP port the ACN commands are received on (0: none)', lo=0, hi=65535,
                               read_only=True)
    acn_sources: str = text('127.0.0.1', 'comma-separated addresses an ACN is accepted from', read_only=True)
    framing: str = choice('plain', FRAMINGS, 'plain sentences, or IEC 61162-450 datagrams with tag blocks',
                          read_only=True)
    source_id: str = text('II0001', 'IEC 61162-450 source identification (tag s:)', read_only=True)
    talker: str = text('II', 'talker identifier of the sentences sent', read_only=True)
    mnemonic: str = text('RCS', 'manufacturer mnemonic code qualifying the alert identifiers', read_only=True)
    instance: int = integer(1, 'alert instance (one per davit / graph)', lo=1, hi=999999, read_only=True)
    heartbeat_period_s: float = num(1.0, 's', 'HBT period', lo=0.1, hi=60.0, read_only=True)
    alert_list_period_s: float = num(30.0, 's', 'ALC period', lo=1.0, hi=60.0, read_only=True)
    input_timeout_s: float = num(3.0, 's', 'an input silent for longer counts as STALE (the advisory and the '
                                 'window are re-published every second)', lo=1.5, hi=30.0, read_only=True)
    silence_s: float = num(30.0, 's', 'a silenced warning sounds again after this long unacknowledged', lo=1.0,
                           hi=300.0, read_only=True)

    def __post_init__(self) -> None:
        for name in ('destination_host', 'listen_host'):
            _address(getattr(self, name), name)
        for item in self.sources():
            _address(item, 'acn_sources')
        if len(self.talker) != 2 or not self.talker.isalpha() or not self.talker.isupper():
            raise ParameterError(f'bridge_alerts: talker {self.talker!r} must be two capital letters')
        if len(self.mnemonic) != 3 or not self.mnemonic.isalnum() or not self.mnemonic.isupper():
            raise ParameterError(f'bridge_alerts: mnemonic {self.mnemonic!r} must be three capital letters or digits')
        if not (len(self.source_id) == 6 and self.source_id[:2].isalpha() and self.source_id[:2].isupper()
                and self.source_id[2:].isdigit()):
            raise ParameterError(f'bridge_alerts: source_id {self.source_id!r} must be two capital letters and '
                                 'four digits (e.g. II0001)')

    def sources(self) -> Tuple[str, ...]:
        return tuple(item.strip() for item in self.acn_sources.split(',') if item.strip())


def _address(value: str, name: str) -> None:
    try:
        ipaddress.IPv4Address(value)
    except ValueError:
        raise ParameterError(f'bridge_alerts: {name} {value!r} is not an IPv4 address') from None


def advisory_priority(level: str, lowering: bool) -> Optional[str]:
    """The alert priority of an advisory level (None: no alert) — the module doc's table."""
    return {Level.GO: None, Level.CAUTION: 'C', Level.NO_GO: 'W' if lowering else 'C', Level.STALE: 'W'}[Level(level)]


def window_priority(level: str) -> Optional[str]:
    return {Level.GO: None, Level.CAUTION: None, Level.NO_GO: 'C', Level.STALE: 'C'}[Level(level)]


def sensors_priority(level: str) -> Optional[str]:
    return None if level == Level.GO else 'W'


def lee_better(level: str, held_level: Optional[str]) -> bool:
    """Whether a lee advice of ``level`` reaches better than the launch held (``held_level``)."""
    if level == Level.STALE or held_level not in {str(item) for item in Level}:
        return False
    return Level(level).severity < Level(str(held_level)).severity


def lee_priority(level: str, better: bool) -> Optional[str]:
    """A side or heading better than the launch held: a caution (awareness); else none."""
    return 'C' if better and level != Level.STALE else None


def recovery_priority(level: str) -> Optional[str]:
    """A recovery judged CAUTION or NO-GO: a caution (awareness); GO or STALE: none."""
    return 'C' if level in (Level.CAUTION, Level.NO_GO) else None


@dataclass
class AlertState:
    definition: AlertDefinition
    priority: Optional[str] = None        # None: the condition is not present
    reported_priority: str = 'C'          # what ALF says: the priority it had when last active
    state: str = 'N'
    title: str = ''
    description: str = ''
    revision: int = 1
    changed_utc_s: float = 0.0
    silenced_until_s: Optional[float] = None

    @property
    def active(self) -> bool:
        return self.state in ('U', 'S', 'A', 'O')


@dataclass
class BridgeAlerts:
    """Alerts, their sentences and the ACN handling (module doc), for one system instance."""

    settings: BridgeAlertSettings = field(default_factory=BridgeAlertSettings)
    utc_clock: Callable[[], float] = time.time
    commands_accepted: int = 0
    commands_refused: int = 0
    ignored: Dict[str, int] = field(default_factory=lambda: {cause: 0 for cause in IGNORED_CAUSES})
    last_ignored: Optional[str] = None
    transitions: List[Tuple[str, str, str]] = field(default_factory=list)   # (alert, from, to) for logs
    _alerts: Dict[str, AlertState] = field(default_factory=dict)
    _levels: Dict[str, str] = field(default_factory=dict)
    _reasons: Dict[str, str] = field(default_factory=dict)
    _lowering: bool = False
    _lee_better: bool = False
    _heard_s: Dict[str, float] = field(default_factory=dict)   # input -> when last received (now_s)
    _started_s: Optional[float] = None
    _alf_id: int = 0
    _alc_id: int = 0
    _hbt_sequence: int = 0
    _line_count: int = 1
    _next_hbt_s: Optional[float] = None
    _next_alc_s: Optional[float] = None

    def __post_init__(self) -> None:
        self._alerts = {d.key: AlertState(d) for d in ALERTS}

    # ---------------------------------------------------------------------- inputs
    def alert(self, key: str) -> AlertState:
        return self._alerts[key]

    def update(self, key: str, level: str, reason: str, now_s: float,
               values: Optional[Dict[str, str]] = None) -> List[str]:
        """A new level of input ``key`` (``advisory``, ``launch_window``, ``ship_sensors``,
        ``lee_advice`` with its ``values``, ``recovery_advisory``, ``lift_window``): the ALF to send."""
        if key == LEE_ADVICE:
            self._lee_better = lee_better(level, (values or {}).get('held_level'))
        self._heard_s[key] = now_s
        self._levels[key], self._reasons[key] = level, reason
        return self._evaluate(key, now_s)

    def set_phase(self, phase: str, now_s: float) -> List[str]:
        """The launch phase: a NO-GO is a warning while the craft is being lowered."""
        self._lowering = phase in LOWERING_PHASES
        return self._evaluate(ADVISORY, now_s) if ADVISORY in self._levels else []

    def _evaluate(self, key: str, now_s: float) -> List[str]:
        level = self._levels[key]
        if key == ADVISORY:
            priority = advisory_priority(level, self._lowering)
        elif key in (LAUNCH_WINDOW, LIFT_WINDOW):   # the lift window by the launch window's rule
            priority = window_priority(level)
        elif key == LEE_ADVICE:
            priority = lee_priority(level, self._lee_better)
        elif key == RECOVERY_ADVISORY:
            priority = recovery_priority(level)
        else:
            priority = sensors_priority(level)
        alert = self._alerts[key]
        alert.description = self._reasons[key]
        title = f'{alert.definition.what} {level}' if priority is not None else alert.title
        if priority is None:
            new_state = {'U': 'V', 'S': 'V', 'A': 'N', 'O': 'N'}.get(alert.state, alert.state)
        elif alert.state in ('N', 'V') or priority != alert.priority:
            new_state = 'U' if priority == 'W' else 'A'
        else:
            new_state = alert.state
        if new_state == alert.state and priority == alert.priority and title == alert.title:
            return []
        alert.priority = priority if new_state != 'V' else alert.priority
        if priority is not None:
            alert.reported_priority = priority
        alert.title = title
        return self._change(alert, new_state, now_s)

    def _change(self, alert: AlertState, new_state: str, now_s: float) -> List[str]:
        if new_state != alert.state:
            self.transitions.append((alert.definition.key, alert.state, new_state))
        alert.state = new_state
        if new_state == 'N':
            alert.priority = None
        alert.silenced_until_s = now_s + self.settings.silence_s if new_state == 'S' else None
        alert.revision = alert.revision % 99 + 1
        alert.changed_utc_s = self.utc_clock()
        return self._alf(alert)

    def _alf(self, alert: AlertState) -> List[str]:
        s = self.settings
        report = AlertReport(alert.changed_utc_s, 'B', alert.reported_priority, alert.state, s.mnemonic,
                             alert.definition.identifier, s.instance, alert.revision, 0, alert.title,
                             alert.description)
        self._alf_id = (self._alf_id + 1) % 10
        return alf_sentences(s.talker, report, self._alf_id)

    # -------------------------------------------------------------------- cyclic
    def tick(self, now_s: float) -> List[str]:
        """Timers at ``now_s``: a silence that ran out (back to U), the ALC, the HBT."""
        out: List[str] = self._check_inputs(now_s)
        for alert in self._alerts.values():
            if alert.state == 'S' and alert.silenced_until_s is not None and now_s >= alert.silenced_until_s:
                out += self._change(alert, 'U', now_s)
        s = self.settings
        if self._next_alc_s is None or now_s >= self._next_alc_s:
            self._next_alc_s = now_s + s.alert_list_period_s
            out += self.alert_list()
        if self._next_hbt_s is None or now_s >= self._next_hbt_s:
            self._next_hbt_s = now_s + s.heartbeat_period_s
            out.append(hbt_sentence(s.talker, s.heartbeat_period_s, True, self._hbt_sequence))
            self._hbt_sequence = (self._hbt_sequence + 1) % 10
        return out

    def _check_inputs(self, now_s: float) -> List[str]:
        """An input silent for ``input_timeout_s`` is STALE: the advisory from the start (the
        bridge must hear of an advisor that never spoke), the others once heard from."""
        if self._started_s is None:
            self._started_s = now_s
        limit = self.settings.input_timeout_s
        out: List[str] = []
        for key in (definition.key for definition in ALERTS):
            heard = self._heard_s.get(key, self._started_s if key == ADVISORY else None)
            if heard is None or now_s - heard <= limit or self._levels.get(key) == Level.STALE and \
                    self._reasons.get(key, '').startswith('STALE: no '):
                continue
            what = key.replace('_', ' ')
            self._levels[key] = Level.STALE
            self._reasons[key] = (f'STALE: no {what} for {now_s - heard:.1f} s (limit {limit:g} s)'
                                  if key in self._heard_s else f'STALE: no {what} received yet')
            out += self._evaluate(key, now_s)
        return out

    def alert_list(self) -> List[str]:
        """The ALC of the alerts that are not normal (active, or rectified but unacknowledged)."""
        s = self.settings
        entries = [(s.mnemonic, a.definition.identifier, s.instance, a.revision)
                   for a in self._alerts.values() if a.state != 'N']
        self._alc_id = (self._alc_id + 1) % 10
        return alc_sentences(s.talker, entries, self._alc_id)

    # -------------------------------------------------------------------- commands
    def _ignore(self, cause: str, why: str) -> None:
        self.ignored[cause] += 1
        self.last_ignored = f'{cause}: {why}'

    def receive(self, payload: bytes, sender_host: str, now_s: float) -> List[str]:
        """A datagram from ``sender_host``: the ALF / ARC it answers with (module doc)."""
        if sender_host not in self.settings.sources():
            self._ignore('unauthorised', f'datagram from {sender_host}, not one of acn_sources')
            return []
        try:
            _is_450, lines = split_datagram(payload)
        except SentenceError as error:
            self._ignore('malformed', str(error))
            return []
        out: List[str] = []
        for _tags, line in lines:
            out += self._command_line(line, now_s)
        return out

    def _command_line(self, line: str, now_s: float) -> List[str]:
        try:
            sentence = parse_sentence(line)
        except SentenceError as error:
            self._ignore('malformed', str(error))
            return []
        if sentence.proprietary or sentence.formatter != 'ACN':
            self._ignore('foreign', f'{sentence.address} is not an ACN')
            return []
        try:
            command = parse_acn(sentence)
        except ValueError as error:
            self._ignore('malformed', str(error))
            return []
        s = self.settings
        alert = next((a for a in self._alerts.values() if a.definition.identifier == command.identifier), None)
        if command.mnemonic != s.mnemonic or command.instance != s.instance or alert is None:
            self._ignore('foreign', f'ACN for {command.mnemonic} {command.identifier}/{command.instance}, '
                                    'not an alert of this system')
            return []
        return self._command(alert, command.command, now_s)

    def _command(self, alert: AlertState, command: str, now_s: float) -> List[str]:
        target = None
        if command == 'A':
            target = {'U': 'A', 'S': 'A', 'V': 'N'}.get(alert.state)
        elif command == 'S':
            target = 'S' if alert.state == 'U' and alert.priority == 'W' else None
        elif command == 'Q':
            self.commands_accepted += 1
            return self._alf(alert)
        if target is None:
            self.commands_refused += 1
            s = self.settings
            return [arc_sentence(s.talker, self.utc_clock(), s.mnemonic, alert.definition.identifier, s.instance,
                                 command)]
        self.commands_accepted += 1
        return self._change(alert, target, now_s)

    # -------------------------------------------------------------------- framing
    def frame(self, lines: Sequence[str]) -> bytes:
        """The UDP payload of ``lines``: plain, or IEC 61162-450 with continuous line counts."""
        if self.settings.framing == 'plain':
            return datagram(lines)
        payload = datagram(lines, self.settings.source_id, self._line_count)
        for _ in lines:
            self._line_count = next_line_count(self._line_count)
        return payload
