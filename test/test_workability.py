"""The workability study on a tiny grid: its table and plots come from the simulations it ran."""
import csv

import pytest

from launch_fakes import write_test_model_dir

from rescue_craft_sim import cli
from rescue_craft_sim.decision.advisory import decide
from rescue_craft_sim.settings.config_io import load_yaml
from rescue_craft_sim.craft.simulation import simulate_ensemble
from rescue_craft_sim.decision.limits import load_limit_policy
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.decision.prediction import VALID_STATUSES, summarise_ensemble
from rescue_craft_sim.sea.sea_states import load_sea_state_table
from rescue_craft_sim.studies.workability import (build_cells, study_variants, table_sea_states, workability,
                                          STUDIES)

SEEDS = [1, 2, 3]
PNG_MAGIC = b'\x89PNG\r\n\x1a\n'


@pytest.fixture(scope='module')
def model_dir(tmp_path_factory):
    """config/ as shipped with a test RAO table: the test depends only on the plumbing under test."""
    return write_test_model_dir(tmp_path_factory.mktemp('config'))


@pytest.fixture(scope='module')
def study(model_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp('study')
    argv = ['workability', '--sea-states', '2,5', '--designs', 'conventional', '--runs', str(len(SEEDS)),
            '--seed', str(SEEDS[0]), '--out', str(out), '--config', str(model_dir), '--workers', '1']
    assert cli.main(argv) == 0
    return out, argv


def test_writes_table_markdown_and_plots(study):
    out, _ = study
    for name in ('workability.csv', 'workability.md', 'exceedance_baseline.png', 'sample_launch_baseline_ss5.png'):
        assert (out / name).is_file(), name
    for name in ('exceedance_baseline.png', 'sample_launch_baseline_ss5.png'):
        data = (out / name).read_bytes()
        assert data.startswith(PNG_MAGIC) and len(data) > 10_000
    md = (out / 'workability.md').read_text()
    assert '| 5 | 3.25 | 9.7 |' in md and 'Workability (GO)' in md


def test_numbers_come_from_the_simulations_it_ran(study, model_dir):
    out, _ = study
    rows = {r['sea_key']: r for r in csv.DictReader(open(out / 'workability.csv'))}
    policy = load_limit_policy()
    table = load_sea_state_table()
    config = load_launch_config('conventional', model_dir)
    for number in ('2', '5'):
        direct = simulate_ensemble(config, table[number], SEEDS)
        row = rows[f'ss{number}']
        for criterion in policy.for_design('conventional'):
            values = [criterion.value_of(p) for p in direct if p.status in VALID_STATUSES]
            hits = sum(1 for v in values if criterion.reaches(v, criterion.nogo_threshold))
            expected = hits / len(values)
            assert float(row[f'{criterion.name}.p_exceed']) == pytest.approx(expected, abs=1e-6), criterion.name
        decision = decide(summarise_ensemble(direct, policy, 'conventional', table[number], SEEDS), policy)
        assert row['decision'] == decision.level and row['limiting_criterion'] == (decision.limiting or '')
        assert int(row['n_runs']) == len(SEEDS)
    # 3 runs cannot give a GO: the Wilson bound of 0/3 is 47 %
    assert all(r['decision'] != 'GO' for r in rows.values())


def test_rerun_resumes_from_the_cache(study, capsys):
    out, argv = study
    before = (out / 'workability.csv').read_text()
    assert cli.main(argv + ['--no-plots']) == 0
    assert capsys.readouterr().err.count('(cached)') == 2
    assert (out / 'workability.csv').read_text() == before


def test_workability_weights_by_sea_state_probability():
    rows = [{'probability_pct': 20.0, 'decision': 'GO'}, {'probability_pct': 30.0, 'decision': 'CAUTION'},
            {'probability_pct': 50.0, 'decision': 'NO-GO'}]
    assert workability(rows) == pytest.approx(20.0)
    assert workability(rows, ('GO', 'CAUTION')) == pytest.approx(50.0)
    assert workability([{'probability_pct': None, 'decision': 'GO'}]) is None


@pytest.mark.parametrize('study_name', STUDIES)
def test_appendix_studies_change_the_model_through_its_own_keys(study_name, model_dir):
    variants = study_variants(study_name, 120.0)
    cells = build_cells(variants, ['conventional'], table_sea_states(['5']), str(model_dir))
    assert len({c.config_digest for c in cells}) == len(variants)   # each variant is a different model
    configs = [load_launch_config('conventional', model_dir, overrides=dict(v.overrides) or None) for v in variants]
    if study_name == 'shock_absorber':
        assert [c.wire.shock_absorber for c in configs] == [True, False]
    if study_name == 'payout_speed':
        assert [c.winch.payout_speed_m_s for c in configs] == [0.5, 0.8]
    if study_name == 'constant_tension':
        assert configs[1].winch.mode == 'constant_tension'
        assert configs[1].winch.constant_tension_speed_m_s == pytest.approx(2.0)
    assert load_yaml(model_dir / 'winch.yaml')  # the keys used exist in the shipped files


def test_the_directional_sensitivity_moves_one_directional_input_each():
    """Baseline first (MODEL.md §12.2's wind sea: 90°, cos^4, incident, -100 m); every other variant
    differs from it in exactly one setting, a directional one; names unique."""
    variants = study_variants('sensitivity_directional')
    names = [v.name for v in variants]
    assert names[0] == 'baseline' and len(set(names)) == len(names)
    base = load_launch_config('conventional', overrides=dict(variants[0].overrides))
    assert (base.waves.direction_deg, base.waves.spreading_n, base.waves.near_field) == (90.0, 4.0, 'incident')
    assert base.fpso.davit_station_m == -100.0

    def flat(overrides):
        return {(section, key): value for section, values in overrides.items() for key, value in values.items()}
    baseline = flat(variants[0].overrides)
    directional = {('waves', 'direction_deg'), ('waves', 'spreading_n'), ('waves', 'near_field'),
                   ('fpso', 'davit_station_m')}
    for variant in variants[1:]:
        mine = flat(variant.overrides)
        moved = {key for key in set(mine) | set(baseline) if mine.get(key, 'unset') != baseline.get(key, 'unset')}
        assert len(moved) == 1 and moved <= directional, (variant.name, moved)
        load_launch_config('concept', overrides=dict(variant.overrides))   # a valid model for both designs
    # the shipped sensitivity study is untouched by it: no directional key in any of its variants
    assert not any('waves' in v.overrides for v in study_variants('sensitivity'))
