"""``rescue-craft-sim motion``: synthesise a sea state and print FPSO and nock motion statistics."""
from __future__ import annotations

import argparse
import math
import time
from typing import Any, Tuple

from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.cli.commands.common import add_sea_arguments, print_json, sea_from_args, sea_to_dict
from rescue_craft_sim.cli.commands.options import MAX_MOTION_SAMPLES, CommandOptions, SettingType

NAME = 'motion'
HELP = 'synthesise a sea state and print FPSO and davit-nock motion statistics'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_sea_arguments(parser)
    parser.add_argument('--duration', type=SettingType(CommandOptions, 'motion_duration_s'), default=1800.0,
                        metavar='S', help='record length, s, 1 to 86400 (default 1800)')
    parser.add_argument('--rate', type=SettingType(CommandOptions, 'motion_rate_hz'), default=10.0, metavar='HZ',
                        help=f'sample rate, Hz, 0.1 to 1000 (default 10; at most {MAX_MOTION_SAMPLES:,} samples)')
    parser.add_argument('--seed', type=SettingType(CommandOptions, 'seed'), default=1, metavar='K',
                        help='realisation seed (default 1)')
    parser.add_argument('--rao', metavar='FILE', help='RAO table (default: config/fpso.yaml rao_file)')
    parser.add_argument('--json', action='store_true', help='print one JSON object')


def welch_psd(x: Any, rate_hz: float, nperseg: int) -> Tuple[Any, Any]:
    """``(frequency_hz, psd)``: the Welch estimate of the one-sided power spectral density
    (unit²/Hz) of ``x``, a record at ``rate_hz``: periodic Hann segments of ``nperseg``
    samples, 50 % overlap, each segment's mean removed — what ``scipy.signal.welch`` gives
    with its defaults (a test compares them). numpy alone: importing scipy.signal costs
    ~1 s, more than the whole short ``motion`` command."""
    # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
    import numpy as np
    x = np.asarray(x, dtype=float)
    nperseg = min(int(nperseg), x.size)
    step = nperseg - nperseg // 2
    n_segments = (x.size - nperseg) // step + 1
    window = 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(nperseg) / nperseg)   # periodic Hann
    starts = np.arange(n_segments) * step
    segments = x[starts[:, None] + np.arange(nperseg)]
    segments = segments - segments.mean(axis=1, keepdims=True)
    spectrum = np.abs(np.fft.rfft(segments * window, axis=1)) ** 2
    psd = spectrum.mean(axis=0) / (rate_hz * np.sum(window ** 2))
    psd[1:-1 if nperseg % 2 == 0 else None] *= 2.0   # one-sided: all but DC (and Nyquist)
    return np.fft.rfftfreq(nperseg, 1.0 / rate_hz), psd


def motion_statistics(sea, seed: int, duration_s: float, rate_hz: float, rao_path=None) -> dict:
    """Statistics of one synthesised record (the numbers the command prints)."""
    # numpy loads here, not with the parser (start-up)
    # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
    import numpy as np

    from rescue_craft_sim.vessel.fpso_motion import body_point_kinematics, fpso_response, load_fpso_geometry
    from rescue_craft_sim.vessel.rao import load_rao_table
    from rescue_craft_sim.sea.waves import load_wave_settings, realise_waves
    samples = math.ceil(duration_s * rate_hz)   # the options' own ranges: the parser checked them
    if samples > MAX_MOTION_SAMPLES:
        raise ParameterError(f'--duration {duration_s:g} s at --rate {rate_hz:g} Hz gives {samples:,} samples: '
                             f'at most {MAX_MOTION_SAMPLES:,}')
    geometry = load_fpso_geometry()
    rao = load_rao_table(rao_path or geometry.rao_path())
    started = time.perf_counter()
    waves = realise_waves(sea, seed, load_wave_settings())
    response = fpso_response(waves, rao)
    t = np.arange(0.0, duration_s, 1.0 / rate_hz)
    motion = response.motion(t)
    nock = body_point_kinematics(motion, geometry.nock_body_m, geometry.cog_z_m)
    zeta = response.elevation_at_cog(t)
    elapsed = time.perf_counter() - started
    tp = None  # a calm record has no peak period
    if np.std(zeta) > 0:
        freq, psd = welch_psd(zeta, rate_hz, min(t.size, int(round(rate_hz * 256))))
        tp = float(1.0 / freq[1:][np.argmax(psd[1:])])

    def xyz(values, fn):
        return {'y': float(fn(values[0])), 'z': float(fn(values[1]))}

    absmax = lambda v: np.max(np.abs(v))  # noqa: E731
    return {
        'sea_state': sea_to_dict(sea), 'seed': seed, 'duration_s': duration_s, 'rate_hz': rate_hz,
        'rao_file': rao.source,
        'hs_m': float(4.0 * np.std(zeta)), 'tp_s': tp,
        'sway_std_m': float(np.std(motion.displacement[0])),
        'heave_std_m': float(np.std(motion.displacement[1])),
        'roll_std_deg': float(np.degrees(np.std(motion.displacement[2]))),
        'roll_max_deg': float(np.degrees(absmax(motion.displacement[2]))),
        'nock_y_std_m': float(np.std(nock.position_m[0])),
        'nock_z_std_m': float(np.std(nock.position_m[1])),
        'nock_displacement_max_m': xyz(nock.position_m - nock.position_m.mean(axis=1, keepdims=True),
                                       absmax),
        'nock_velocity_std_m_s': xyz(nock.velocity_m_s, np.std),
        'nock_velocity_max_m_s': xyz(nock.velocity_m_s, absmax),
        'nock_accel_std_ms2': xyz(nock.acceleration_m_s2, np.std),
        'nock_accel_max_ms2': xyz(nock.acceleration_m_s2, absmax),
        'n_components': int(waves.omega_rad_s.size),
        'band_rad_s': [float(waves.omega_rad_s.min()), float(waves.omega_rad_s.max())],
        'wall_time_s': elapsed,
    }


def run(args: argparse.Namespace) -> int:
    sea = sea_from_args(args, uses_wind=False)   # the FPSO's wave motion: no wind in it
    stats = motion_statistics(sea, args.seed, args.duration, args.rate, args.rao)
    if args.json:
        print_json(stats)
        return 0
    print(f'{sea.name}: Hs {sea.hs_m} m, Tp {sea.tp_s} s ({sea.spectrum}), seed {args.seed}, '
          f'{args.duration:.0f} s at {args.rate:g} Hz')
    tp = 'none (calm)' if stats['tp_s'] is None else f'{stats["tp_s"]:.1f} s'
    print(f'  wave at FPSO CoG : Hs (4 std) {stats["hs_m"]:.2f} m, peak period {tp}')
    print(f'  FPSO std         : sway {stats["sway_std_m"]:.3f} m, heave {stats["heave_std_m"]:.3f} m, '
          f'roll {stats["roll_std_deg"]:.2f} deg (max {stats["roll_max_deg"]:.2f} deg)')
    for label, key, unit in (('nock displacement', 'nock_displacement_max_m', 'm'),
                             ('nock velocity', 'nock_velocity_max_m_s', 'm/s'),
                             ('nock acceleration', 'nock_accel_max_ms2', 'm/s2')):
        v = stats[key]
        print(f'  {label:<17}: max |y| {v["y"]:.3f} {unit}, max |z| {v["z"]:.3f} {unit}')
    print(f'  nock std         : y {stats["nock_y_std_m"]:.3f} m, z {stats["nock_z_std_m"]:.3f} m; '
          f'accel y {stats["nock_accel_std_ms2"]["y"]:.3f}, z {stats["nock_accel_std_ms2"]["z"]:.3f} m/s2')
    return 0
