"""The ship's own sensors, in their own language: the pure core of ``ship_sensors``.

Lines from the gyro (HDT / THS) and the motion reference unit (TSS1, and the Kongsberg
Seatex family $PSXN,23 attitude + heave and $PSXN,24 rates; decoded by
:mod:`rescue_craft_sim.nmea.sensor_sentences`) become

- a **heading** sample: true heading (degrees clockwise from north) and its REP-103/105
  orientation (:func:`rescue_craft_sim.vessel.ship_frame.heading_quaternion`, the one place
  the conversion is made);
- an **MRU epoch** on every TSS1 record (the MRU's cyclic heave sentence), what
  ``mru_adapter`` reads from ``mru/imu`` + ``mru/odom``: roll and pitch (REP-103: roll
  positive port side up, as TSS1 and $PSXN send it; pitch positive bow **down**, so the
  sentences' bow-up pitch changes sign), roll rate ($PSXN,24), the specific force in the
  MRU frame ``f = R(roll)ᵀ (a − g)`` with the TSS1 heave acceleration as ``a_z``, heave (up
  positive, as TSS1 sends it) and its rate ($PSXN,24's down-positive vertical velocity
  negated). An epoch needs a $PSXN,24 no older than ``rates_max_age_s``; without one it is
  withheld and counted (``no_rates``). A $PSXN,23 that recent is a cross-check of the same
  MRU: its roll or pitch more than ``MAX_ATTITUDE_DISAGREEMENT_DEG`` or its heave (down
  positive, negated) more than ``MAX_HEAVE_DISAGREEMENT_M`` from the TSS1's withholds the
  epoch (``disagree``: one of the two streams is corrupt, and which cannot be told).
- **Sway** is in none of these sentences: the epoch carries sway 0 m, 0 m/s and no sway
  acceleration, said in every epoch (``sway_measured`` False) and in docs/bridge_alerts.md.

Every refused line is counted by cause (:data:`rescue_craft_sim.nmea.sensor_sentences.CAUSES`)
and never used. A sensor that sends nothing valid for longer than its limit is **silent**:
:meth:`ShipSensors.status` says STALE with a reason naming it ("MRU silent: no valid TSS1
within 0.5 s"); ``motion_fault`` is the part the advisory rests on (the MRU), which the
advisor takes as an input fault (STALE with that reason).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple, Union

from rescue_craft_sim.nmea.sensor_sentences import (CAUSES, Heading, SeatexAttitude, SeatexRates,
                                                    SensorSentenceError, Tss1, decode_line)
from rescue_craft_sim.nmea.sentences import SentenceError, split_datagram
from rescue_craft_sim.sea.waves import GRAVITY_M_S2
from rescue_craft_sim.settings.config_io import choice, integer, num, text
from rescue_craft_sim.vessel.ship_frame import Quaternion, attitude_quaternion, heading_quaternion, world_to_body_yz

MAX_ATTITUDE_DISAGREEMENT_DEG = 0.5   # TSS1 and $PSXN,23 both carry roll and pitch at 0.01°
MAX_HEAVE_DISAGREEMENT_M = 0.1        # and heave at 1 cm
SENSORS = ('gyro', 'MRU')
INPUT_KINDS = ('udp', 'serial')


@dataclass(frozen=True)
class ShipSensorSettings:
    """``ship_sensors`` parameters (ROS parameters through this schema)."""

    input: str = choice('udp', INPUT_KINDS, 'where the sentences come from', read_only=True)
    listen_host: str = text('127.0.0.1', 'UDP address to listen on (udp)', read_only=True)
    listen_port: int = integer(10110, 'UDP port to listen on (udp)', lo=1, hi=65535, read_only=True)
    serial_device: str = text('', 'serial device, e.g. /dev/ttyUSB0 (serial: a raw 8N1 tty set up '
                              'beforehand, e.g. stty 4800)', read_only=True)
    heading_stale_after_s: float = num(1.0, 's', 'gyro silent when no valid heading for longer',
                                       lo=0.05, hi=10.0)
    mru_stale_after_s: float = num(0.5, 's', 'MRU silent when no epoch for longer (the advisory '
                                   'goes STALE naming it)', lo=0.05, hi=1.8)
    rates_max_age_s: float = num(0.25, 's', 'oldest $PSXN,24 an epoch may use', lo=0.01, hi=1.0)
    check_period_s: float = num(0.1, 's', 'silence check and status period', lo=0.01, hi=1.0, read_only=True)


@dataclass(frozen=True)
class HeadingSample:
    t_s: float
    heading_deg: float
    orientation: Quaternion      # ENU (REP-103/105)
    sentence: str


@dataclass(frozen=True)
class MruEpoch:
    """One MRU sample in REP-103 (x forward, y port, z up) and SI units."""

    t_s: float
    roll_rad: float
    pitch_rad: float             # bow down positive
    roll_rate_rad_s: float
    specific_force_yz_m_s2: Tuple[float, float]   # MRU frame, gravity included (+9.81 on z at rest)
    heave_m: float               # up positive
    heave_rate_m_s: float
    sway_m: float = 0.0          # not measured by TSS1 / $PSXN (module doc)
    sway_rate_m_s: float = 0.0
    sway_measured: bool = False

    @property
    def orientation(self) -> Quaternion:
        return attitude_quaternion(self.roll_rad, self.pitch_rad, 0.0)


Output = Union[HeadingSample, MruEpoch]


@dataclass
class ShipSensors:
    """Decodes lines, builds heading samples and MRU epochs, counts refusals, says who is silent."""

    settings: ShipSensorSettings = field(default_factory=ShipSensorSettings)
    rejected: Dict[str, int] = field(default_factory=lambda: {cause: 0 for cause in CAUSES + ('no_rates', 'disagree')})
    accepted: Dict[str, int] = field(default_factory=lambda: {k: 0 for k in ('HDT', 'THS', 'TSS1', 'PSXN,23',
                                                                            'PSXN,24')})
    last_rejection: Optional[str] = None
    last_cause: Optional[str] = None
    epochs: int = 0
    _last_heading_s: Optional[float] = None
    _last_epoch_s: Optional[float] = None
    _last_tss1_s: Optional[float] = None
    _last_rates: Optional[Tuple[float, SeatexRates]] = None
    _seatex: Optional[Tuple[float, SeatexAttitude]] = None   # newest $PSXN,23 and when
    _started_s: Optional[float] = None

    def _reject(self, cause: str, why: str) -> None:
        self.rejected[cause] += 1
        self.last_cause, self.last_rejection = cause, why

    def feed_datagram(self, payload: bytes, now_s: float) -> List[Output]:
        """A received UDP payload or serial line (plain lines, or IEC 61162-450 with tag blocks)."""
        try:
            _is_450, lines = split_datagram(payload)
        except SentenceError as error:
            if self._started_s is None:
                self._started_s = now_s
            self._reject(error.cause, str(error))
            return []
        out: List[Output] = []
        for _tags, line in lines:
            out += self.feed(line, now_s)
        return out

    def feed(self, line: str, now_s: float) -> List[Output]:
        """One received line at ``now_s`` (s, the receiving clock): what it completes."""
        if self._started_s is None:
            self._started_s = now_s
        try:
            reading = decode_line(line)
        except SensorSentenceError as error:
            self._reject(error.cause, str(error))
            return []
        if isinstance(reading, Heading):
            self.accepted[reading.sentence] += 1
            self._last_heading_s = now_s
            return [HeadingSample(now_s, reading.heading_deg, heading_quaternion(reading.heading_deg),
                                  reading.sentence)]
        if isinstance(reading, SeatexRates):
            self.accepted['PSXN,24'] += 1
            self._last_rates = (now_s, reading)
            return []
        if isinstance(reading, SeatexAttitude):
            self.accepted['PSXN,23'] += 1
            self._seatex = (now_s, reading)
            return []
        assert isinstance(reading, Tss1)
        self.accepted['TSS1'] += 1
        self._last_tss1_s = now_s
        return self._epoch(reading, now_s)

    def _epoch(self, tss1: Tss1, now_s: float) -> List[Output]:
        rates = self._last_rates
        if rates is None or now_s - rates[0] > self.settings.rates_max_age_s:
            age = 'none received' if rates is None else f'newest {now_s - rates[0]:.2f} s old'
            self._reject('no_rates', f'TSS1 epoch withheld: no $PSXN,24 within '
                                     f'{self.settings.rates_max_age_s:g} s ({age})')
            return []
        if self._seatex is not None and now_s - self._seatex[0] <= self.settings.rates_max_age_s:
            other = self._seatex[1]
            worst = max(abs(other.roll_deg - tss1.roll_deg), abs(other.pitch_deg - tss1.pitch_deg))
            heave_gap = abs(-other.heave_down_m - tss1.heave_m)
            if worst > MAX_ATTITUDE_DISAGREEMENT_DEG or heave_gap > MAX_HEAVE_DISAGREEMENT_M:
                self._reject('disagree', f'TSS1 and $PSXN,23 disagree by {worst:.2f}° in attitude and '
                                         f'{heave_gap:.2f} m in heave: epoch withheld')
                return []
        roll_deg, pitch_deg, heave_m = tss1.roll_deg, tss1.pitch_deg, tss1.heave_m
        roll = math.radians(roll_deg)
        force = world_to_body_yz(roll, 0.0, tss1.heave_acceleration_m_s2 + GRAVITY_M_S2)
        self._last_epoch_s = now_s
        self.epochs += 1
        return [MruEpoch(now_s, roll, -math.radians(pitch_deg), math.radians(rates[1].roll_rate_deg_s),
                         force, heave_m, -rates[1].vertical_velocity_down_m_s)]

    # ----------------------------------------------------------------------- silence
    def _silence(self, name: str, last_s: Optional[float], limit_s: float, now_s: float, what: str) -> Optional[str]:
        """Why sensor ``name`` is silent (a steady text: no ages, so a reader sees it change only
        when the fault does), else None."""
        since = last_s if last_s is not None else self._started_s
        if since is None:
            return f'{name} silent: nothing received yet'
        if now_s - since <= limit_s:
            return None
        got = '; nothing valid received yet' if last_s is None else ''
        return f'{name} silent: no valid {what} within {limit_s:g} s{got}'

    def motion_fault(self, now_s: float) -> Optional[str]:
        """Why the MRU counts as silent at ``now_s`` (the advisory's input fault), else None."""
        s = self.settings
        if self._last_tss1_s is None or now_s - self._last_tss1_s > s.mru_stale_after_s:
            return self._silence('MRU', self._last_tss1_s, s.mru_stale_after_s, now_s, 'TSS1')
        return self._silence('MRU', self._last_epoch_s, s.mru_stale_after_s, now_s,
                             'epoch (TSS1 with a fresh $PSXN,24)')

    def heading_fault(self, now_s: float) -> Optional[str]:
        return self._silence('gyro', self._last_heading_s, self.settings.heading_stale_after_s, now_s,
                             'HDT/THS heading')

    def status(self, now_s: float) -> Tuple[bool, str, Dict[str, str]]:
        """(every sensor fresh, one-line reason naming every silent sensor, values) at ``now_s``;
        the node publishes it as GO or STALE (the level is the decision layer's word)."""
        faults = [f for f in (self.motion_fault(now_s), self.heading_fault(now_s)) if f]
        values = {'motion_fault': self.motion_fault(now_s) or '', 'heading_fault': self.heading_fault(now_s) or '',
                  'epochs': str(self.epochs), 'sway_measured': 'false',
                  **{f'accepted_{k}': str(v) for k, v in self.accepted.items()},
                  **{f'rejected_{k}': str(v) for k, v in self.rejected.items()},
                  'last_rejection': self.last_rejection or ''}
        if faults:
            refused = f' (last refused line: {self.last_rejection})' if self.last_rejection else ''
            return False, 'STALE: ' + '; '.join(faults) + refused, values
        return True, 'ship sensors: gyro and MRU fresh', values
