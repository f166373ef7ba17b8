"""The operability polar (MODEL.md §12.7): the direction grid, the side (mirror) and heading
choices on a hand-made table, and the study's plumbing with a stand-in for the dynamics."""
import csv
import dataclasses
import math

import pytest

from launch_fakes import benign

from rescue_craft_sim import cli
from rescue_craft_sim.craft import simulation
from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.studies.polar import (heading_offsets, mirror_deg, normalise_deg, parse_direction_list,
                                            polar_markdown, polar_summary, sector_workability, decision_grid)
from rescue_craft_sim.studies.workability import study_variants, with_directions, with_user_overrides

PNG_MAGIC = b'\x89PNG\r\n\x1a\n'


# --------------------------------------------------------------------------- the grid

def test_direction_ranges_and_lists():
    assert parse_direction_list('0-345/15') == [15.0 * i for i in range(24)]
    assert parse_direction_list('0,90,180') == [0.0, 90.0, 180.0]
    assert parse_direction_list('0-90/30, 90, 360') == [0.0, 30.0, 60.0, 90.0]   # 360 is 0: each once
    assert parse_direction_list('-30-30/15') == [330.0, 345.0, 0.0, 15.0, 30.0]
    assert parse_direction_list('0-30') == [0.0, 15.0, 30.0]                      # MODEL.md §12.7's 15° step
    assert parse_direction_list('0-100/45') == [0.0, 45.0, 90.0]                  # the step need not reach the end
    assert parse_direction_list('-90') == [270.0]


@pytest.mark.parametrize('text', ['', 'north', '0-90/0', '90-0/15', '0-90/-15', '0-360/0.01'])
def test_bad_direction_lists_are_refused(text):
    with pytest.raises(ParameterError):
        parse_direction_list(text)


def test_the_mirror_is_the_other_side_of_the_centreplane():
    assert [mirror_deg(d) for d in (0, 30, 90, 180, 270, 345)] == [0.0, 330.0, 270.0, 180.0, 90.0, 15.0]
    assert normalise_deg(-0.0) == 0.0 and normalise_deg(720.0) == 0.0


def test_directional_variants_set_the_waves_and_refuse_a_clash():
    variants = with_directions(study_variants('baseline'), [0.0, 90.0], 4.0)
    assert [v.name for v in variants] == ['dir000_n4', 'dir090_n4']
    assert variants[0].overrides['waves'] == {'direction_deg': 0.0, 'spreading_n': 4.0}
    assert variants[1].direction_deg == 90.0 and variants[1].spreading_n == 4.0
    kept = with_user_overrides(variants, {'winch': {'payout_speed_m_s': 0.5}})
    assert kept[0].direction_deg == 0.0 and kept[0].overrides['winch'] == {'payout_speed_m_s': 0.5}
    with pytest.raises(ParameterError):
        with_user_overrides(variants, {'waves': {'direction_deg': 30.0}})
    ct = with_directions(study_variants('shock_absorber'), [180.0])
    assert [v.name for v in ct] == ['absorber_on_dir180', 'absorber_off_dir180']


# --------------------------------------------------------------------------- hand-made table

def _rows(decisions, probability, design='conventional'):
    """decisions: {sea_key: {direction: level}} → rows as the study writes them."""
    return [{'design': design, 'sea_key': sea, 'direction_deg': d, 'decision': level,
             'probability_pct': probability[sea], 'nogo_probability': 0.1}
            for sea, by_direction in decisions.items() for d, level in by_direction.items()]


P = {'ss1': 60.0, 'ss2': 40.0}


def test_side_and_heading_choices_on_a_hand_made_table():
    rows = _rows({'ss1': {0: 'GO', 90: 'NO-GO', 180: 'GO', 270: 'GO'},
                  'ss2': {0: 'GO', 90: 'NO-GO', 180: 'CAUTION', 270: 'NO-GO'}}, P)
    figures = polar_summary(rows, heading_reach_deg=90.0)['conventional']
    assert figures['polar'] == {0.0: 100.0, 90.0: 0.0, 180.0: 60.0, 270.0: 60.0}
    # the other davit sees 90° as 270°: ss1 becomes workable, ss2 stays NO-GO on both sides
    assert figures['side_choice'][90.0] == pytest.approx(60.0)
    assert figures['side_choice'][0.0] == pytest.approx(100.0)
    assert figures['v4_worst_case'] == 0.0 and figures['beam_far_side'] == 60.0
    assert figures['beam_either_side'] == pytest.approx(60.0)
    # turning by up to ±90° from a beam sea on the launch side reaches the head sea: both GO
    assert figures['heading_reach_deg'] == 90.0
    assert figures['heading_choice'][90.0] == pytest.approx(100.0)
    assert figures['heading_choice'][180.0] == pytest.approx(60.0)   # 90, 180, 270: ss2 never GO
    assert figures['uniform_mean'] == pytest.approx((100 + 0 + 60 + 60) / 4)
    caution = polar_summary(rows, 90.0, ('GO', 'CAUTION'))['conventional']
    assert caution['polar'][180.0] == pytest.approx(100.0)
    # a reach shorter than the grid's step is no choice at all
    held = polar_summary(rows, heading_reach_deg=30.0)['conventional']
    assert held['heading_choice'] == held['polar']


def test_weathervaning_takes_the_sector_about_the_bow():
    decisions = {sea: {d: 'NO-GO' for d in range(0, 360, 30)} for sea in P}
    decisions['ss1'].update({330: 'GO', 0: 'GO'})
    decisions['ss2'].update({0: 'GO'})
    grid, probability = decision_grid(_rows(decisions, P))
    vane = sector_workability(grid, probability, 'conventional', 0.0, 30.0)
    assert vane['directions_deg'] == [0.0, 30.0, 330.0]
    assert vane['mean'] == pytest.approx(60.0 * 2 / 3 + 40.0 * 1 / 3)
    assert vane['worst'] == 0.0                                   # at 30°: nothing is GO
    assert heading_offsets(30.0, 45.0) == [-30.0, 0.0, 30.0]
    figures = polar_summary(_rows(decisions, P))['conventional']
    assert figures['weathervaning']['mean'] == pytest.approx(vane['mean'])
    assert figures['heading_choice'][30.0] == pytest.approx(100.0)   # offset −30° reaches the bow


def test_the_mirror_rule_needs_the_mirrored_direction():
    rows = _rows({'ss1': {0: 'GO', 90: 'NO-GO'}, 'ss2': {0: 'GO', 90: 'NO-GO'}}, P)
    figures = polar_summary(rows, heading_reach_deg=0.0)['conventional']
    assert 'side_choice' not in figures and 'beam_far_side' not in figures
    assert 'heading_choice' not in figures
    assert '| v4 worst case: beam from the launch side (90°) | 0.0 |' in polar_markdown(rows, 0.0)


# --------------------------------------------------------------------------- the study, stand-in dynamics

def stand_in_ensemble(config, sea, seeds):
    """Launches whose horizontal acceleration grows with the transverse part of the sea,
    Hs·|sin μ| (a head or following long-crested sea pushes nothing sideways, MODEL.md §12.4)."""
    transverse = abs(math.sin(math.radians(config.waves.direction_deg)))
    spread = [0.9 + 0.2 * (i % 5) / 4 for i in range(len(seeds))]
    return [dataclasses.replace(benign(seed, design=config.design),
                                launch_accel_y_max_g=0.02 + 0.12 * sea.hs_m * transverse * s)
            for seed, s in zip(seeds, spread)]


@pytest.fixture(scope='module')
def polar_study(tmp_path_factory):
    out = tmp_path_factory.mktemp('polar')
    patch = pytest.MonkeyPatch()
    patch.setattr(simulation, 'simulate_ensemble', stand_in_ensemble)
    argv = ['workability', '--directions', '0-270/90', '--sea-states', '2,5', '--designs', 'conventional',
            '--runs', '30', '--out', str(out), '--workers', '1']
    try:
        assert cli.main(argv) == 0
        yield out, argv, patch
    finally:
        patch.undo()


def test_a_head_sea_is_at_least_as_workable_as_a_beam_sea(polar_study):
    out, _, _ = polar_study
    rows = list(csv.DictReader(open(out / 'workability.csv')))
    assert sorted({float(r['direction_deg']) for r in rows}) == [0.0, 90.0, 180.0, 270.0]
    decisions = {(float(r['direction_deg']), r['sea_key']): r['decision'] for r in rows}
    assert decisions[(0.0, 'ss5')] == 'GO' and decisions[(90.0, 'ss5')] == 'NO-GO'
    figures = polar_summary(rows)['conventional']
    assert figures['polar'][0.0] >= figures['polar'][90.0]
    assert figures['polar'][180.0] >= figures['polar'][270.0]
    assert figures['polar'][0.0] == pytest.approx(100.0)
    md = (out / 'polar.md').read_text()
    assert '## conventional' in md and '| 0 | GO | GO |' in md
    assert '## conventional — waves from 90° (long-crested)' in (out / 'workability.md').read_text()
    for name in ('polar_workability.png', 'polar_nogo.png'):
        data = (out / name).read_bytes()
        assert data.startswith(PNG_MAGIC) and len(data) > 10_000


def test_the_polar_resumes_from_the_cache(polar_study, capsys):
    out, argv, _ = polar_study
    before = (out / 'polar.md').read_text()
    capsys.readouterr()
    assert cli.main(argv + ['--no-plots']) == 0
    assert capsys.readouterr().err.count('(cached)') == 8
    assert (out / 'polar.md').read_text() == before


def test_the_polar_refuses_what_it_cannot_weight(tmp_path, capsys):
    # a grid of Hs and Tp has no probabilities; a spreading without directions would be lost
    assert cli.main(['workability', '--directions', '0,90', '--hs-grid', '1', '--tp-grid', '8',
                     '--out', str(tmp_path)]) == 2
    assert cli.main(['workability', '--spreading', '4', '--out', str(tmp_path)]) == 2
    assert cli.main(['workability', '--directions', '0,90', '--set', 'waves.direction_deg=30',
                     '--out', str(tmp_path)]) == 2
    errors = capsys.readouterr().err
    assert 'table sea states' in errors and '--spreading goes with --directions' in errors
    assert 'waves.direction_deg' in errors
    assert not (tmp_path / 'cells').exists()
