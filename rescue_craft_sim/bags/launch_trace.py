"""A recorded launch read back from a bag as one time series (what ``replay BAG --plot`` draws).

From the topics the graph publishes (docs/ros_interface.md): ``craft/accel`` (the time base:
the craft CoG's kinematic acceleration), ``wire/tension`` (the tension is the force's
magnitude), ``launch/phase`` (the phase at a craft stamp is the newest phase message at or
before it, by bag time), ``craft/odom`` and ``fpso/odom`` + ``fpso/accel`` for the hull
clearance. REP-103 is mapped back onto the model plane (y outboard) with the bag's launch
side (:func:`rescue_craft_sim.live.message_fields.bag_conventions`).

The hull clearance is the dynamics' own definition, ``y_craft - b/2 - y_shell(z_craft)``,
with the side shell from the kernel's closed form
(:func:`rescue_craft_sim.craft.dynamics.forces.hull_shell_y_m`) at the FPSO's sway, heave and
roll linearly interpolated to the craft's stamps (the FPSO motion is recorded at its own
rate); with no FPSO motion in the bag there is no clearance.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from rescue_craft_sim.bags.common import BagTopicError, EmptyBagError
from rescue_craft_sim.bags.reader import open_bag
from rescue_craft_sim.live.message_fields import LEGACY_CONVENTIONS, bag_conventions, fpso_motion, stamp_to_ns
from rescue_craft_sim.settings.topics import CRAFT_ACCEL, CRAFT_ODOM, FPSO_ACCEL, FPSO_ODOM
from rescue_craft_sim.settings.topics import LAUNCH_PHASE as PHASE, WIRE_TENSION as WIRE
from rescue_craft_sim.vessel.ship_frame import outboard_sign

PHASE_NAMES = ('stowed', 'lowering', 'splash_zone', 'released')


def _topic(namespace: str, name: str) -> str:
    ns = namespace.strip('/')
    return f'/{ns}/{name}' if ns else f'/{name}'


def shell_y_m(beam_m: float, cog_z_m: float, sway_m: np.ndarray, heave_m: np.ndarray, roll_rad: np.ndarray,
              z_m: np.ndarray) -> np.ndarray:
    """Inertial y (model plane) of the side shell at height ``z_m``: the kernel's own closed form."""
    # lazy: numba (the kernel's forces) loads only when a trace needs the hull clearance
    from rescue_craft_sim.craft.dynamics import layout as L
    from rescue_craft_sim.craft.dynamics.forces import hull_shell_y_m
    p = np.zeros(L.N_PARAMS)
    p[L.P_HALF_BEAM_FPSO], p[L.P_COG_Z] = 0.5 * beam_m, cog_z_m
    return np.array([hull_shell_y_m(p, float(a), float(b), float(c), float(z))
                     for a, b, c, z in zip(sway_m, heave_m, roll_rad, z_m)])


def read_launch_trace(bag: Path | str, design: Optional[str] = None, namespace: str = ''):
    """The launch recorded in ``bag`` as a :class:`rescue_craft_sim.studies.launch_plot.LaunchTrace`-like
    mapping of arrays (``time_s``, ``phase``, ``accel_y_m_s2``, ``accel_z_m_s2``,
    ``wire_tension_n``, ``hull_clearance_m`` or None, ``design``, ``design_source`` ('given',
    'the bag' or 'assumed'), ``launch_side``, ``start_stamp_s``).

    The bag must hold ``craft/accel``, ``wire/tension`` and ``launch/phase``: a bag without a
    launch is a one-line :class:`BagTopicError`. ``design``: None reads the bag's custom data
    (``design``, written by the scenario library), else the conventional davit."""
    # lazy: the launch model's configuration loads only when a trace is read
    from rescue_craft_sim.craft.parameters import load_launch_config
    need = [_topic(namespace, n) for n in (CRAFT_ACCEL, WIRE, PHASE)]
    with open_bag(bag) as reader:
        missing = [t for t in need if t not in reader.topics]
        if missing:
            raise BagTopicError(bag, f'holds no recorded launch: topic {missing[0]!r} is missing (a launch '
                                f'needs {", ".join(need)})')
        custom = reader.custom_data
        side, twist_frame = bag_conventions({**LEGACY_CONVENTIONS, **custom})
        wanted = need + [t for t in (_topic(namespace, n) for n in (CRAFT_ODOM, FPSO_ODOM, FPSO_ACCEL))
                         if t in reader.topics]
        by_topic: Dict[str, List[Tuple[int, Any]]] = {t: [] for t in wanted}
        for m in reader.messages(wanted):
            by_topic[m.topic].append((m.timestamp_ns, m.message))
    design_source = 'given' if design else ('the bag' if custom.get('design') else 'assumed')
    design = design or custom.get('design') or 'conventional'
    config = load_launch_config(design)
    sign = outboard_sign(side)
    accel = sorted(((stamp_to_ns(msg.header.stamp), msg) for _, msg in by_topic[need[0]]), key=lambda x: x[0])
    if len(accel) < 2:
        raise EmptyBagError(bag, f'{need[0]}: {len(accel)} messages, a launch plot needs at least 2')
    t_ns = np.array([ns for ns, _ in accel], dtype=np.int64)
    t0 = int(t_ns[0])
    time_s = (t_ns - t0) * 1e-9
    a_y = np.array([sign * m.accel.linear.y for _, m in accel])
    a_z = np.array([m.accel.linear.z for _, m in accel])
    tension = _at_stamps(t_ns, [(stamp_to_ns(m.header.stamp),
                                 math.sqrt(m.wrench.force.x ** 2 + m.wrench.force.y ** 2 + m.wrench.force.z ** 2))
                                for _, m in by_topic[need[1]]])
    phases = sorted(by_topic[need[2]], key=lambda x: x[0])
    phase_ns = np.array([ns for ns, _ in phases], dtype=np.int64)
    phase_codes = np.array([PHASE_NAMES.index(m.data) if m.data in PHASE_NAMES else 0 for _, m in phases])
    index = np.searchsorted(phase_ns, t_ns, side='right') - 1
    phase = np.where(index >= 0, phase_codes[np.clip(index, 0, None)], 0) if phase_ns.size else np.zeros(t_ns.size)
    clearance = _clearance(by_topic, namespace, t_ns, config, side, twist_frame)
    return {'time_s': time_s, 'phase': phase.astype(int), 'accel_y_m_s2': a_y, 'accel_z_m_s2': a_z,
            'wire_tension_n': tension, 'hull_clearance_m': clearance, 'design': design,
            'design_source': design_source, 'launch_side': side, 'start_stamp_s': t0 * 1e-9}


def _at_stamps(t_ns: np.ndarray, samples: List[Tuple[int, float]]) -> np.ndarray:
    """Values at the stamps ``t_ns``: exact where a sample has that stamp, else interpolated."""
    if not samples:
        return np.full(t_ns.size, np.nan)
    samples = sorted(samples)
    x = np.array([s for s, _ in samples], dtype=np.int64)
    y = np.array([v for _, v in samples], dtype=float)
    return np.interp((t_ns - t_ns[0]).astype(float), (x - t_ns[0]).astype(float), y)


def _clearance(by_topic, namespace: str, t_ns: np.ndarray, config, side: str, twist_frame: str
               ) -> Optional[np.ndarray]:
    odom_t, fpso_t, fpso_a = (_topic(namespace, n) for n in (CRAFT_ODOM, FPSO_ODOM, FPSO_ACCEL))
    if not all(by_topic.get(t) for t in (odom_t, fpso_t, fpso_a)):
        return None
    sign = outboard_sign(side)
    craft = sorted((stamp_to_ns(m.header.stamp), sign * m.pose.pose.position.y, m.pose.pose.position.z)
                   for _, m in by_topic[odom_t])
    accel_by_stamp = {stamp_to_ns(m.header.stamp): m for _, m in by_topic[fpso_a]}
    motion = []
    for _, odom in by_topic[fpso_t]:
        accel = accel_by_stamp.get(stamp_to_ns(odom.header.stamp))
        if accel is not None:
            _t, displacement, _v, _a = fpso_motion(odom, accel, config.fpso.cog_z_m, side, twist_frame)
            motion.append((stamp_to_ns(odom.header.stamp), displacement))
    if not motion or not craft:
        return None
    motion.sort(key=lambda item: item[0])
    base = float(t_ns[0])
    m_t = np.array([ns for ns, _ in motion], dtype=float) - base
    disp = np.array([d for _, d in motion])
    c_t = np.array([c[0] for c in craft], dtype=float) - base
    at = (t_ns.astype(float) - base)
    craft_y = np.interp(at, c_t, [c[1] for c in craft])
    craft_z = np.interp(at, c_t, [c[2] for c in craft])
    sway, heave, roll = (np.interp(at, m_t, disp[:, j]) for j in range(3))
    shell = shell_y_m(config.fpso.beam_m, config.fpso.cog_z_m, sway, heave, roll, craft_z)
    return craft_y - 0.5 * config.craft.beam_m - shell

