"""Prediction wired to the real dynamics: from a sea state, from a measured window, and the
``predict`` command's JSON."""
import json

import numpy as np
import pytest

from launch_fakes import write_test_model_dir
from rescue_craft_sim import cli
from rescue_craft_sim.decision.advisory import LaunchAdvisor, load_advisor_settings
from rescue_craft_sim.vessel.fpso_motion import fpso_response
from rescue_craft_sim.craft.simulation import simulate_ensemble
from rescue_craft_sim.decision.limits import load_limit_policy
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.decision.prediction import ensemble_seeds, predict_launch
from rescue_craft_sim.vessel.rao import load_rao_table
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.waves import realise_waves

SEEDS = ensemble_seeds(11, 3)


@pytest.fixture(scope='module')
def model_dir(tmp_path_factory):
    return write_test_model_dir(tmp_path_factory.mktemp('config'))


@pytest.fixture(scope='module')
def config(model_dir):
    return load_launch_config('conventional', model_dir)


def test_sea_state_prediction_counts_the_runs_it_made(config):
    policy = load_limit_policy()
    sea = sea_state_by_number(4)
    prediction = predict_launch(config, sea, SEEDS, policy)
    assert prediction.error is None, prediction.error
    direct = simulate_ensemble(config, sea, list(SEEDS))
    assert prediction.n_runs == 3 and prediction.n_valid == sum(p.status != 'diverged' for p in direct)
    for name, item in prediction.criteria.items():
        criterion = policy.criterion(name)
        values = [criterion.value_of(p) for p in direct]
        assert item.n_exceed == sum(criterion.reaches(v, criterion.nogo_threshold) for v in values)
        assert item.p90 == pytest.approx(np.percentile([v for v in values if np.isfinite(v)], 90))


def test_measured_window_drives_the_ensemble(config):
    """A window of FPSO motion (from the RAO response) → spectrum → re-synthesised base motions
    → real launches; the advisory says it used the window."""
    sea = sea_state_by_number(4)
    settings = load_advisor_settings(overrides={'n_runs': 3, 'seed': 11, 'min_window_s': 600.0,
                                                'max_window_s': 700.0, 'welch_segment_s': 128.0})
    advisor = LaunchAdvisor(settings, sea, 'conventional', launch_config=config)
    response = fpso_response(realise_waves(sea, 99), load_rao_table(config.fpso.rao_path()))
    t = np.arange(0.0, 640.0, 0.25)
    motion = response.motion(t)
    for i, ti in enumerate(t):
        assert advisor.add_motion(ti, motion.displacement[:, i], motion.velocity[:, i], motion.acceleration[:, i])
    advisory = advisor.predict(t[-1])
    assert advisory.values['source'] == 'measured_window', advisory.reason
    assert 'error' not in advisory.values, advisory.values.get('error')
    assert advisory.level != 'GO'                     # 3 runs: the Wilson bound forbids it
    assert int(advisory.values['n_runs']) == 3
    roll_amp = 2 * np.degrees(np.std(motion.displacement[2]))
    assert float(advisory.values['window_roll_sig_amp_deg']) == pytest.approx(roll_amp, rel=0.15)


def test_predict_command_json(model_dir, capsys):
    assert cli.main(['predict', '--design', 'conventional', '--sea-state', '3', '--runs', '3',
                     '--seed', '11', '--config', str(model_dir), '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert out['level'] in ('GO', 'CAUTION', 'NO-GO', 'STALE') and out['level'] != 'GO'
    assert out['n_runs'] == 3 and out['reason'].startswith(out['level'])
    wire = out['criteria']['wire_tension']
    assert set(wire) >= {'p_exceed', 'p_upper', 'threshold'}
    assert wire['threshold'] == pytest.approx(298000.0 / 6)
    assert 0.0 <= wire['p_exceed'] <= wire['p_upper'] <= 1.0


def test_predict_command_rejects_bad_input(capsys):
    assert cli.main(['predict', '--sea-state', '5', '--runs', '0']) == 2
    assert '--runs' in capsys.readouterr().err
