"""The live lift window (MODEL.md §13.3): the ``launch_window`` node's core with ``operation:
recovery``, in process (ManualClock, searches inline).

What is held: the core searches haul-in starts on the radar (each candidate the recovery hooked
on ``recovery.hooked_s`` before it) and says "haul in now" / "haul in in N s" / "no lift window
in the next N s" with ``operation: recovery`` and each candidate's nominal re-contacts and
snaps; the topic is ``lift_window``; the launch window's fail-safe rules hold for it unchanged
(STALE once the best haul-in has passed, a heartbeat, STALE on an outage with the search running
then discarded, STALE on shutdown); a lift window on the motion source or with a timed entry is
refused as a parameter set.

A short radar (sea state 3, r_min 20 m, R 800 m, a scan a second) and a 60 s fit history: a
recovery's run reaches from 41 s before its haul-in (alongside 30 s, hooked 10 s, 1 s) to 70 s
after, so the fit must see waves that reach the FPSO over that whole span.
"""
from __future__ import annotations

import json

import pytest

from rescue_craft_sim.live.clock import ManualClock
from rescue_craft_sim.live.window import WindowCore, load_window_node_settings, window_parameters, window_topic
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.wave_radar import WaveRadar, load_radar_settings
from rescue_craft_sim.sea.waves import load_wave_settings, realise_waves
from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.windows.launch_window import LaunchWindow, WindowPlanner, WindowSettings, window_message

SEA = sea_state_by_number('3')
SEED = 5
PARAMETERS = {'seed': SEED, 'period_s': 2.0, 'horizon_s': 5.0, 'ensemble_runs': 2, 'ensemble_candidates': 0,
              'history_s': 60.0, 'sea_state_input': 'parameters', 'operation': 'recovery'}
RADAR = {'scan_period_s': 1.0, 'r_min_m': 20.0, 'range_m': 800.0}


@pytest.fixture(scope='module')
def radar() -> WaveRadar:
    return WaveRadar(realise_waves(SEA, SEED, load_wave_settings()), load_radar_settings(overrides=RADAR), seed=SEED)


def feed(core: WindowCore, clock: ManualClock, radar: WaveRadar, first_s: int, last_s: int) -> list:
    """A scan a second (received at its stamp), the search timer every 2 s and the check each
    second, as the node's timers would; every output, in order."""
    outputs = []
    for k in range(first_s, last_s + 1):
        clock.set(float(k))
        assert core.on_scan(radar.scan(k))
        if k % 2 == 0:
            core.on_search_timer()
        outputs += core.on_check().outputs
    return outputs


def fake_window(stamp_s: float, best_start_s: float) -> LaunchWindow:
    return LaunchWindow(stamp_s, 'radar', 'conventional', best_start_s, 0.0, 0.5, 'GO', 'NO-GO', 60.0, (),
                        best_start_s + 5.0, window_message(best_start_s - stamp_s, 'GO', 5.0, operation='recovery'),
                        operation='recovery')


def test_the_core_searches_haul_in_starts_and_says_haul_in(radar):
    clock = ManualClock()
    core = WindowCore(load_window_node_settings(PARAMETERS), SEA, clock)
    assert window_topic(core.settings.operation) == 'lift_window' and window_topic('launch') == 'launch_window'
    outputs = feed(core, clock, radar, 1, 64)
    first = next(i for i, o in enumerate(outputs) if o.level != 'STALE')
    # the history fills first (never a window meanwhile), and STALE says so as a launch window's does
    assert all(o.level == 'STALE' for o in outputs[:first])
    assert any('not enough radar scans' in o.message for o in outputs[:first])
    out = outputs[first]
    window = out.window
    assert window.operation == 'recovery' and window.source == 'radar'
    assert out.message == window_message(window.best_start_s - out.now_s, window.level_best, 5.0,
                                         operation='recovery')
    assert out.message.startswith(('haul in now', 'haul in in', 'no lift window in the next'))
    values = out.values()
    assert values['operation'] == 'recovery'
    candidates = json.loads(values['candidates'])
    assert [c['start_s'] for c in candidates] == [out.now_s, out.now_s + 5.0]   # haul-ins now and in 5 s
    for shown, candidate in zip(candidates, window.candidates):
        # each candidate's own recovery: its re-contacts and snaps after lift-off, as searched
        assert shown['recontacts'] == candidate.recovery.recontact_count
        assert shown['snaps'] == candidate.recovery.liftoff_snap_count
        assert candidate.recovery.liftoff_s > 0.0        # the craft left the water in each run
    # STALE too says which window it is (a reader of lift_window knows it from the values)
    assert core.on_shutdown().outputs[0].values()['operation'] == 'recovery'


def test_the_launch_windows_fail_safe_rules_hold_for_the_lift_window(radar):
    clock = ManualClock()
    core = WindowCore(load_window_node_settings(PARAMETERS), SEA, clock)
    publication = core.publication
    clock.set(0.5)
    assert publication.check(clock.now).message == 'STALE: no lift window computed yet'   # named as a lift window
    for k in range(1, 62):                               # inputs only: the rules on a window set by hand
        clock.set(float(k))
        core.on_scan(radar.scan(k))
    assert publication.search_done(fake_window(61.0, 66.0), None, publication.start_search())
    out = publication.check(clock.now)
    assert out.level == 'GO' and out.message == 'haul in in 5 s' and out.values()['operation'] == 'recovery'
    outputs = []
    for k in range(62, 73):                               # the radar keeps scanning past the haul-in
        clock.set(float(k))
        core.on_scan(radar.scan(k))
        outputs.append(publication.check(clock.now))
    # the count runs down (each a new message), "haul in now" at the haul-in, then unchanged: a heartbeat
    assert [o.message for o in outputs[:4]] == ['haul in in 4 s', 'haul in in 3 s', 'haul in in 2 s',
                                                'haul in in 1 s'] and not any(o.heartbeat for o in outputs[:4])
    assert outputs[4].message == 'haul in now' and not outputs[4].heartbeat
    beat = outputs[5]
    assert beat.heartbeat and beat.message == 'haul in now' and beat.values()['age_s'] == '6.000'
    # STALE once the best haul-in has passed by more than start_grace_s (5 s), never a stale "haul in now"
    out = next(o for o in outputs if o is not None and o.level == 'STALE')
    assert 'best haul-in 66.0 s has passed' in out.message and out.now_s > 66.0 + 5.0
    assert all(o.message == 'haul in now' for o in outputs[4:] if o is not None and o.now_s <= 71.0)
    # an outage while a search runs: STALE at once, and the search is discarded when it ends
    generation = publication.start_search()
    clock.set(72.0 + 8.0)                                 # no scan for 8 s > radar_stale_after_s 7.5 s
    out = publication.check(clock.now)
    assert out.level == 'STALE' and 'radar input' in out.message
    assert not publication.search_done(fake_window(72.0, 72.0), None, generation)
    assert publication.discarded == 1 and publication.planner.keeper.window is None
    core.on_scan(radar.scan(80))                          # the radar is back: STALE until a new search
    assert publication.check(clock.now).level == 'STALE'
    assert core.on_shutdown().outputs[0].level == 'STALE'


def test_a_lift_window_needs_the_radar_and_no_timed_entry():
    from rescue_craft_sim.craft.parameters import load_launch_config
    values = {**load_window_node_settings(PARAMETERS).__dict__, 'sea_state': '3', 'spectrum': SEA.spectrum,
              'gamma': SEA.gamma}
    assert window_parameters(values)[0].operation == 'recovery'   # the radar lift window is a valid set
    for change in ({'source': 'motion'}, {'timed_entry': True}):
        with pytest.raises(ParameterError, match='lift window needs the radar'):
            window_parameters({**values, **change})
    with pytest.raises(ValueError, match='lift window needs the radar'):
        WindowPlanner(load_launch_config('conventional'), SEA, lambda: 0.0, 'motion', operation='recovery')
    with pytest.raises(ValueError, match='lift window needs the radar'):
        WindowPlanner(load_launch_config('conventional'), SEA, lambda: 0.0, 'radar',
                      WindowSettings(timed_entry=True), operation='recovery')
