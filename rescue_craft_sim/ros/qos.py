"""QoS profiles of the node graph (one place; docs/ros_interface.md explains the choices).

- ``SENSOR``: motion, craft state, tension, IMU. Reliable (a lost sample is a gap in the
  input of an integrator and of a spectral window, which must not happen silently on
  loopback), volatile (an old motion sample is useless to a late joiner), depth 500
  (10 s of 50 Hz motion: absorbs a publisher's backlog burst under sim time without
  dropping samples).
- ``LATCHED``: the advisory and the running sea state. Reliable, transient-local, depth 1:
  a bridge display (or the advisor) that starts late gets the current value at once.
- ``EVENTS``: launch phase and events. Reliable, transient-local, depth 20, so a late
  recorder still sees the phase and the recent events.
- ``DIAGNOSTICS``: ``/diagnostics`` as the ROS diagnostics tools expect (reliable, volatile).
- ``PROGRESS``: ``/sim_progress`` under sim time (ros/sim_progress.py). Best effort,
  volatile, depth 1: only the newest report matters, and a lost one is replaced 0.1 s later.
- :func:`advisory_qos`: the advisory's fail-safe contract. ``LATCHED`` plus a
  2 s deadline and AUTOMATIC liveliness with a 2 s lease, so a consumer learns from DDS
  itself that the advisor is gone or silent, not from the absence of news. The advisor
  re-publishes its advisory at 1 Hz (a heartbeat), so the deadline holds while it lives.
  Publisher and bridge-side subscribers use the same profile (docs/ros_interface.md).
- :func:`window_qos`: ``launch_window``'s contract, the same as the advisory's (the window
  node re-publishes its window at 1 Hz too). A ``LATCHED`` subscriber (graph_driver,
  launch_dynamics, the bag recorder's adaptation) still matches: it requests no deadline
  and an infinite lease, which any offer satisfies.
"""
from __future__ import annotations

from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy

# 500: a publisher that fell behind (under sim time at x10 on two busy cores) sends its
# backlog at once, up to 250 samples; a depth of 50 let older ones be overwritten before
# delivery, and a x10 recording lost 7 motion and 14-19 craft samples (docs/bags.md).
SENSOR_DEPTH = 500

SENSOR = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=SENSOR_DEPTH,
                    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
LATCHED = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
EVENTS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=20,
                    reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.TRANSIENT_LOCAL)
DIAGNOSTICS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
PROGRESS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.VOLATILE)

ADVISORY_DEADLINE_S = 2.0
"""Longest gap between two advisories (the heartbeat is 1 Hz: one may be late, not two)."""
ADVISORY_LEASE_S = 2.0
"""Liveliness lease: a killed advisor is declared not alive this long after its last sign."""


WINDOW_DEADLINE_S = ADVISORY_DEADLINE_S
"""Longest gap between two ``launch_window`` messages (its heartbeat is 1 Hz, as the advisory's)."""
WINDOW_LEASE_S = ADVISORY_LEASE_S
"""Liveliness lease of the window node's writer."""


def advisory_qos(deadline_s: float = ADVISORY_DEADLINE_S, lease_s: float = ADVISORY_LEASE_S) -> QoSProfile:
    """QoS of ``advisory`` for its publisher and for bridge-side subscribers.

    Reliable, transient-local, depth 1 (a late joiner gets the current advisory at once),
    ``deadline_s`` deadline, AUTOMATIC liveliness with a ``lease_s`` lease. A subscriber
    matches a publisher only if it requests a deadline and lease at least as long as the
    publisher offers (DDS request/offer rule), so a consumer may loosen them, never tighten
    them below the advisor's 2 s.
    """
    return _contract_qos('advisory_qos', deadline_s, lease_s)


def window_qos(deadline_s: float = WINDOW_DEADLINE_S, lease_s: float = WINDOW_LEASE_S) -> QoSProfile:
    """QoS of ``launch_window`` for its publisher and for subscribers that want its
    deadline and liveliness events: the advisory's contract (:func:`advisory_qos`)."""
    return _contract_qos('window_qos', deadline_s, lease_s)


def _contract_qos(what: str, deadline_s: float, lease_s: float) -> QoSProfile:
    """A latched safety output's profile: reliable, transient-local, depth 1, a deadline and
    AUTOMATIC liveliness with a lease (both finite, > 0 s)."""
    for name, value in (('deadline_s', deadline_s), ('lease_s', lease_s)):
        if not (isinstance(value, (int, float)) and 0.0 < float(value) < float('inf')):
            raise ValueError(f'{what}: {name} must be a finite number > 0 s, got {value!r}')
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL,
                      deadline=Duration(nanoseconds=int(round(float(deadline_s) * 1e9))),
                      liveliness=LivelinessPolicy.AUTOMATIC,
                      liveliness_lease_duration=Duration(nanoseconds=int(round(float(lease_s) * 1e9))))
