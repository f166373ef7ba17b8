"""``predict --operation recovery`` (MODEL.md §13.2, §13.3): an ensemble of recoveries judged by
the §8 policy for its phases, with the DNV lift-off cross-check beside.

Why a calm recovery is GO for both designs, from the physics: with no wave, no FPSO motion
and no wind nothing moves the water or the suspension point, so no crest can come back to
the lifted keel (no re-contact) and nothing swings the craft into the hull (no contact, no
horizontal acceleration); the only loads are the weight and the haul-in's acceleration
ramp: the wire carries about (M_rc + M_lock)(g + 2 m/s²) ≈ 44 kN plus its settling bounce,
below MBL/6 = 49.7 kN, and the craft's upward acceleration stays near the 2 m/s² ramp
(0.2-0.3 g), below the 0.65 g CAUTION level. Every run of the ensemble is the same run, so
the Wilson bound of 0 exceedances in 25 runs (9.8 %) is below the 10 % trigger: GO.
A severe sea (sea state 6, Hs 5 m) gives NO-GO, and the reason names a criterion as the
recovery reads it (its description says "recovery: ...").
"""
from __future__ import annotations

import json

import pytest

from rescue_craft_sim import cli
from rescue_craft_sim.decision.levels import Level


def _predict(capsys, *arguments: str) -> dict:
    status = cli.main(['predict', '--operation', 'recovery', '--json', *arguments], use_worker=False)
    out = capsys.readouterr().out
    assert status == 0
    return json.loads(out)


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_calm_recovery_prediction_is_go(capsys, design):
    out = _predict(capsys, '--design', design, '--hs', '0', '--tp', '8', '--runs', '25')
    assert out['operation'] == 'recovery'
    assert out['level'] == Level.GO, out['reason']
    assert out['n_valid'] == 25 and not out['failures']
    rec = out['recovery']
    assert rec['runs_with_recontact'] == 0 and rec['runs_with_liftoff_snap'] == 0
    assert rec['runs_lifted_off'] == 25
    assert rec['dnv_hoist_outruns_water'] is True and rec['significant_relative_velocity_m_s'] == 0.0
    # a recovery has no release: its criteria are not judged, the others read for its phases
    assert 'release_drop' not in out['criteria'] and 'accel_y_released' not in out['criteria']
    assert out['criteria']['accel_z_up_splash']['description'].startswith('recovery: ')
    assert 're-contact' in out['criteria']['accel_z_up_splash']['description']


def test_severe_sea_recovery_prediction_is_nogo_naming_a_recovery_criterion(capsys):
    out = _predict(capsys, '--sea-state', '6', '--runs', '10')
    assert out['level'] == Level.NO_GO
    assert 'recovery: ' in out['reason'], out['reason']
    assert out['criteria'][out['limiting_criterion']]['outcome'] == Level.NO_GO
    # the DNV cross-check beside it: a 1 m/s lift does not outrun the water in Hs 5 m
    assert out['recovery']['dnv_hoist_outruns_water'] is False


def test_recovery_prediction_refuses_launch_only_options(capsys):
    for extra in (['--sides', 'both'], ['--heading-offsets', '15']):
        status = cli.main(['predict', '--operation', 'recovery', '--sea-state', '4', *extra], use_worker=False)
        err = capsys.readouterr().err.strip()
        assert status == 2 and len(err.splitlines()) == 1 and 'launch only' in err


def test_recovery_workability_cells(tmp_path):
    """`workability --operation recovery`: its cells are recoveries (their own cache key; a
    launch's key and file name as before), judged for the recovery's phases, with the
    recovery's own columns. Calm water (Hs 0): every run lifted off, no re-contact."""
    from rescue_craft_sim.decision.limits import load_limit_policy
    from rescue_craft_sim.sea.sea_states import SeaState
    from rescue_craft_sim.studies.workability import Cell, run_study, study_variants

    variant = study_variants('baseline')[0]
    calm = SeaState(hs_m=0.0, tp_s=8.0)
    launch, recovery = Cell(variant, 'conventional', 'calm', calm), Cell(variant, 'conventional', 'calm', calm,
                                                                         operation='recovery')
    assert launch.cache_key((1,), None) != recovery.cache_key((1,), None)
    assert recovery.file_stem((1,), None).startswith('recovery_')
    assert not launch.file_stem((1,), None).startswith('recovery_')
    study = run_study([variant], ['conventional'], [('calm', calm)], (1, 2, 3), load_limit_policy(None),
                      tmp_path, operation='recovery')
    row, = study['rows']
    assert row['operation'] == 'recovery' and row['n_valid'] == 3
    assert row['recovery.runs_lifted_off'] == 3 and row['recovery.runs_with_recontact'] == 0
    assert 'release_drop.p_exceed' not in row
    assert '3 recoveries per cell' in study['markdown'].read_text(encoding='utf-8')
