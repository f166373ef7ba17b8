"""Limit policy, judging one launch, and the live limit monitor (MODEL.md §8)."""
import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pytest

from launch_fakes import benign
from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.decision.limits import (QUANTITIES, SHIPPED_POLICIES, LimitMonitor, check_policy_against_fender,
                                     evaluate_launch, limit_policy_from_mapping, load_limit_policy,
                                     quaternion_rotate, resolve_limit_policy_path, worst_outcome)
from rescue_craft_sim.settings.config_io import load_yaml, config_dir
from rescue_craft_sim.decision.prediction import run_failure

G = 9.81
FENDER = load_yaml(config_dir() / 'fender.yaml')
CRAFT_MASS_KG = load_yaml(config_dir() / 'craft.yaml')['mass_kg']


@pytest.fixture(scope='module')
def policy():
    return load_limit_policy()


@pytest.fixture(scope='module')
def v3():
    return load_limit_policy('v3')


def _raw_policy() -> dict:
    return load_yaml(config_dir() / 'limits.yaml')


def test_default_levels_are_those_of_model_md(policy):
    assert policy.name == 'v4'
    assert policy.criterion('accel_z_up_splash').levels == (0.275, 0.65, 1.0)
    assert policy.criterion('accel_y_launch').levels == (0.20, 0.35, 2.0)
    wire = policy.criterion('wire_tension')
    assert wire.levels == pytest.approx((298000.0 / 6.0, 298000.0))
    assert wire.nogo_threshold == pytest.approx(298000.0 / 6.0)
    assert wire.caution_threshold is None
    # horizontal, HSC single-event levels: CAUTION from 0.20 g, NO-GO from 0.35 g, in every phase
    for name in ('accel_y_launch', 'accel_y_splash', 'accel_y_released'):
        assert (policy.criterion(name).caution_threshold, policy.criterion(name).nogo_threshold) == (0.20, 0.35)
    assert policy.criterion('accel_y_released').phase == 'released'
    # vertical, Nordforsk RMS levels read on one peak: CAUTION from level 2, NO-GO from level 3
    for name in ('accel_z_up_launch', 'accel_z_down_launch', 'accel_z_up_splash', 'accel_z_down_splash'):
        assert (policy.criterion(name).caution_threshold, policy.criterion(name).nogo_threshold) == (0.65, 1.0)
    # luffing tackle: NO-GO from tackle MBL / 6, concept only
    luff = policy.criterion('luff_tension')
    assert luff.nogo_threshold == pytest.approx(1.0 / 6.0) and luff.designs == ('concept',)
    assert 'luff_tension' not in {c.name for c in policy.for_design('conventional')}
    # hull contact: any contact CAUTION, NO-GO at the rated compression = half the abort limit
    contact = policy.criterion('hull_contact')
    assert (contact.quantity, contact.caution_threshold, contact.nogo_threshold) == ('collision_count', 1, None)
    squeeze = policy.criterion('fender_compression')
    assert squeeze.quantity == 'collision_indentation_max_m'
    assert squeeze.nogo_threshold == pytest.approx(0.5 * FENDER['max_compression_m']) == 0.25
    assert policy.criterion('fender_compression_released').quantity == 'released_indentation_max_m'
    # the v3 criteria that v4 drops
    assert not {'collision_force', 'hull_clearance'} & set(policy.names)
    assert policy.nogo_probability == 0.10 and policy.confidence == 0.95


def test_v3_policy_is_the_earlier_reading(v3):
    assert v3.name == 'v3'
    for name in ('accel_z_up_launch', 'accel_z_up_splash', 'accel_z_down_splash'):
        assert (v3.criterion(name).caution_threshold, v3.criterion(name).nogo_threshold) == (0.275, 0.65)
    for name in ('collision_force', 'collision_force_released'):
        assert v3.criterion(name).nogo_threshold == 1000.0
    assert v3.criterion('hull_clearance').designs == ('concept',)


def test_every_policy_quantity_is_registered_with_unit_and_phase():
    for name in SHIPPED_POLICIES:
        for c in load_limit_policy(name).criteria:
            q = QUANTITIES[c.quantity]
            assert q.unit and q.phase in ('launch', 'splash', 'released', 'before_release', 'whole'), c.name
    for name in ('released_collision_count', 'released_collision_force_max_n', 'released_indentation_max_m',
                 'released_accel_y_max_g'):
        assert QUANTITIES[name].phase == 'released'
    assert QUANTITIES['collision_indentation_max_m'].phase == 'before_release'
    assert QUANTITIES['luff_tension_max_n'].unit == 'N' and QUANTITIES['collision_indentation_max_m'].unit == 'm'


def test_value_at_a_level_reaches_it_and_margins_have_safe_sign(policy):
    c = policy.criterion('accel_y_launch')
    below, at, above = c.judge(0.1999), c.judge(0.20), c.judge(0.35)
    assert (below.outcome, below.limit_level) == ('GO', 0)
    assert below.threshold == 0.20 and below.margin == pytest.approx(0.0001)
    assert (at.outcome, at.limit_level) == ('CAUTION', 1)
    assert at.threshold == 0.35 and at.margin == pytest.approx(0.15)     # margin to NO-GO
    assert (above.outcome, above.limit_level) == ('NO-GO', 2)
    assert above.margin == pytest.approx(0.0)
    assert c.judge(2.5).limit_level == 3 and c.judge(2.5).margin == pytest.approx(-2.15)
    assert c.judge(math.nan).outcome == 'GO'  # "never happened" reaches nothing


def test_free_fall_is_not_an_impact_but_a_pull_beyond_gravity_is(policy, v3):
    down = policy.criterion('accel_z_down_splash')
    assert down.judge(down.judged_value(1.0)).outcome == 'GO'       # slack-wire free fall
    assert down.judge(down.judged_value(1.3)).outcome == 'GO'       # 0.3 g beyond: below level 2
    assert down.judge(down.judged_value(1.65)).outcome == 'CAUTION'  # 0.65 g beyond free fall
    assert down.judge(down.judged_value(2.0)).outcome == 'NO-GO'
    old = v3.criterion('accel_z_down_splash')
    assert old.judge(old.judged_value(1.3)).outcome == 'CAUTION'     # v3: from level 1
    raw = _raw_policy()
    raw['vertical_downward'] = 'magnitude'
    magnitude = limit_policy_from_mapping(raw).criterion('accel_z_down_splash')
    assert magnitude.judge(magnitude.judged_value(1.0)).outcome == 'NO-GO'


def _outcomes(peaks, policy):
    results = {r.name: r for r in evaluate_launch(peaks, policy)}
    return worst_outcome([r.outcome for r in results.values()]), results


def test_evaluate_launch_reports_each_phase_and_criterion(policy):
    peaks = benign(launch_accel_y_max_g=0.25, splash_accel_z_up_max_g=1.1,
                   wire_tension_max_n=60000.0, collision_force_max_n=25000.0)
    results = {r.name: r for r in evaluate_launch(peaks, policy)}
    assert results['accel_y_launch'].phase == 'launch' and results['accel_y_launch'].outcome == 'CAUTION'
    assert results['accel_y_splash'].outcome == 'GO'
    assert results['accel_z_up_splash'].phase == 'splash'
    assert (results['accel_z_up_splash'].outcome, results['accel_z_up_splash'].limit_level) == ('NO-GO', 3)
    assert results['accel_z_up_splash'].margin == pytest.approx(1.0 - 1.1)
    assert results['wire_tension'].outcome == 'NO-GO'
    assert results['wire_tension'].margin == pytest.approx(298000.0 / 6 - 60000.0)
    assert results['hull_contact'].phase == 'before_release'
    assert 'luff_tension' not in results  # judged for the concept only
    concept = {r.name: r for r in evaluate_launch(benign(design='concept', luff_tension_mbl_ratio=0.17),
                                                   policy)}
    assert concept['luff_tension'].outcome == 'NO-GO'
    assert {r.name: r for r in evaluate_launch(benign(status='capsized'), policy)}['capsize'].outcome == 'NO-GO'


# --------------------------------------------------------------------------- hull contact (v4)

def _contact(indentation_m: float) -> dict:
    """A quasi-static fender contact of ``indentation_m``: it pushes the craft with K_f δ, so the
    craft's horizontal acceleration is K_f δ / M (the peaks a consistent run would report)."""
    force_n = FENDER['stiffness_n_m'] * indentation_m
    return {'force_n': force_n, 'accel_g': force_n / CRAFT_MASS_KG / G}


def _before(indentation_m: float, phase: str = 'splash') -> dict:
    c = _contact(indentation_m)
    return {'collision_count': 1, 'collision_force_max_n': c['force_n'],
            'collision_indentation_max_m': indentation_m, f'{phase}_accel_y_max_g': max(0.05, c['accel_g'])}


def _after(indentation_m: float) -> dict:
    c = _contact(indentation_m)
    return {'released_collision_count': 1, 'released_collision_force_max_n': c['force_n'],
            'released_indentation_max_m': indentation_m, 'released_accel_y_max_g': max(0.05, c['accel_g'])}


# The NO-GO acceleration is reached at δ = 0.35 g M / K_f = 5.1 mm with the default fender.
NOGO_DELTA_M = 0.35 * G * CRAFT_MASS_KG / FENDER['stiffness_n_m']


@pytest.mark.parametrize('case, changes, v4_outcome, driver', [
    ('no contact', {}, 'GO', None),
    ('light contact before release (2 mm, 0.14 g)', _before(0.002), 'CAUTION', 'hull_contact'),
    ('light contact in the launch phase', _before(0.002, 'launch'), 'CAUTION', 'hull_contact'),
    ('contact at the horizontal NO-GO level (splash)', _before(NOGO_DELTA_M), 'NO-GO', 'accel_y_splash'),
    ('contact at the horizontal NO-GO level (launch)', _before(NOGO_DELTA_M, 'launch'), 'NO-GO', 'accel_y_launch'),
    ('fender at its rated compression', {**_before(0.002), 'collision_indentation_max_m': 0.25}, 'NO-GO',
     'fender_compression'),
    ('fender just short of its rated compression', {**_before(0.002), 'collision_indentation_max_m': 0.2499},
     'CAUTION', 'hull_contact'),
    ('run stopped at the fender abort limit', {**_before(0.5), 'status': 'fender_limit',
                                               'splash_accel_y_max_g': math.nan}, 'NO-GO',
     'fender_compression'),
    ('light contact after release', _after(0.002), 'CAUTION', 'hull_contact_released'),
    ('contact after release at the NO-GO level', _after(NOGO_DELTA_M), 'NO-GO', 'accel_y_released'),
    ('fender over-compressed after release', {**_after(0.002), 'released_indentation_max_m': 0.3}, 'NO-GO',
     'fender_compression_released'),
    ('stopped at the fender limit after release', {**_after(0.5), 'status': 'fender_limit'}, 'NO-GO',
     'fender_compression_released'),
])
def test_hull_contact_truth_table(policy, v3, case, changes, v4_outcome, driver):
    peaks = benign(**changes)
    outcome, results = _outcomes(peaks, policy)
    assert outcome == v4_outcome, case
    if driver is not None:
        assert results[driver].outcome == v4_outcome, case
    # a contact force of kN alone no longer makes a NO-GO (v3: anything above 1 kN did)
    if v4_outcome == 'CAUTION':
        assert _outcomes(peaks, v3)[0] == 'NO-GO', case
    # the fender-limit stop is a judged, valid run ("never no result")
    assert run_failure(peaks) is None, case


def test_calm_water_entry_is_go_under_v4_and_caution_under_v3(policy, v3):
    """A flat-calm launch: the water entry decelerates the craft by ~0.3 g (MODEL.md §6: 0.276 g
    with added mass) and nothing touches the hull. That peak is far below the 0.65 g that v4
    reads as CAUTION, and above the 0.275 g of Nordforsk level 1 that v3 reads as CAUTION."""
    calm = benign(splash_accel_z_up_max_g=0.3, launch_accel_z_up_max_g=0.02, splash_accel_y_max_g=0.02)
    assert _outcomes(calm, policy)[0] == 'GO'
    outcome, results = _outcomes(calm, v3)
    assert outcome == 'CAUTION' and results['accel_z_up_splash'].outcome == 'CAUTION'


def test_a_peaks_object_without_a_judged_field_fails_loudly(policy):
    @dataclass
    class OldPeaks:  # LaunchPeaks before spec v4: no released-phase or luffing fields
        design: str = 'conventional'
        status: str = 'released'
        launch_accel_y_max_g: float = 0.0
        launch_accel_z_up_max_g: float = 0.0
        launch_accel_z_down_max_g: float = 0.0
        splash_accel_y_max_g: float = 0.0
        splash_accel_z_up_max_g: float = 0.0
        splash_accel_z_down_max_g: float = 0.0
        wire_tension_max_n: float = 0.0
        collision_count: int = 0
        collision_indentation_max_m: float = 0.0
        release_keel_height_m: float = 0.0
    with pytest.raises(AttributeError, match="OldPeaks has no field 'released_accel_y_max_g'"):
        evaluate_launch(OldPeaks(), policy)
    # a bare namespace the same way
    with pytest.raises(AttributeError, match='released_'):
        evaluate_launch(SimpleNamespace(**vars(OldPeaks())), policy)


def test_a_diverged_run_cannot_be_judged(policy):
    with pytest.raises(ValueError, match='diverged'):
        evaluate_launch(benign(status='diverged', failure_reason='NaN in state'), policy)


# --------------------------------------------------------------------------- selecting a policy

def test_policy_names_and_paths_resolve(tmp_path):
    assert resolve_limit_policy_path(None) == config_dir() / 'limits.yaml'
    assert resolve_limit_policy_path('v4') == config_dir() / 'limits.yaml'
    assert resolve_limit_policy_path('v3') == config_dir() / 'limits_v3.yaml'
    assert resolve_limit_policy_path('limits_v3.yaml') == config_dir() / 'limits_v3.yaml'  # node style
    own = tmp_path / 'mine.yaml'
    own.write_text((config_dir() / 'limits_v3.yaml').read_text())
    assert resolve_limit_policy_path(str(own)) == own
    assert load_limit_policy(own).name == 'v3'
    for bad in ('v9', str(tmp_path / 'missing.yaml')):
        with pytest.raises(ParameterError) as error:
            resolve_limit_policy_path(bad)
        message = str(error.value)
        assert '\n' not in message and 'v4' in message and 'v3' in message and bad in message


def test_rated_compression_beyond_the_abort_limit_is_refused(policy):
    check_policy_against_fender(policy, FENDER['max_compression_m'])     # 0.25 <= 0.5: fine
    raw = _raw_policy()
    raw['fender_rated_compression_m'] = 0.6
    with pytest.raises(ParameterError, match='beyond the fender abort limit 0.5 m'):
        check_policy_against_fender(limit_policy_from_mapping(raw, 'limits.yaml'), 0.5)


@pytest.mark.parametrize('change, message', [
    (lambda d: d.update(bogus=1), "unknown key 'bogus'"),
    (lambda d: d['criteria']['accel_y_launch'].update(levels=[0.35, 0.2, 2.0]), 'strictly increasing'),
    (lambda d: d['criteria']['accel_y_launch'].update(caution_above_level=3), 'caution_above_level'),
    (lambda d: d['criteria']['accel_y_launch'].update(quantity='nonsense'), "quantity = 'nonsense' is not one of"),
    (lambda d: d['criteria']['accel_y_launch'].update(designs=['concpt']), "designs must list .*'concpt'"),
    (lambda d: d['criteria']['accel_y_launch'].update(sense='sideways'), "sense = 'sideways' is not one of"),
    (lambda d: d['criteria']['accel_y_launch'].update(nogo_above_level=0), 'nogo_above_level must be >= 1'),
    (lambda d: d['criteria']['accel_y_launch'].update(levls=[0.1]), "unknown key 'levls' .*did you mean 'levels'"),
    (lambda d: d['criteria']['accel_y_launch'].pop('quantity'), "criteria.accel_y_launch: missing key 'quantity'"),
    (lambda d: d['level_sets'].update(vertical_g=[0.2, float('inf')]), 'level_sets.vertical_g: levels must be finite'),
    (lambda d: d.update(criteria={}), 'criteria must not be empty'),
    (lambda d: d.update(wire_safety_factor=0.5), 'wire_safety_factor must be >= 1, got 0.5'),
    (lambda d: d.update(caution_probability=1.0), r'caution_probability must be >= 0 and < 1, got 1'),
    (lambda d: d['criteria']['accel_y_launch'].update(levels='nowhere'), "names no level set"),
    (lambda d: d.update(nogo_probability=1.5), 'nogo_probability'),
    (lambda d: d.update(confidence=float('nan')), 'confidence'),
    (lambda d: d.update(wire_mbl_n=-1), 'wire_mbl_n'),
    (lambda d: d.update(fender_rated_compression_m=0.0), 'fender_rated_compression_m'),
    (lambda d: d.update(name=4), 'name must be a string'),
    (lambda d: d.update(reported=['collision_force_max_n', 'bogus']), "reported must list .*'bogus'"),
    (lambda d: d['level_sets'].update(fender_rated=[0.1]), 'level_sets.fender_rated is derived'),
])
def test_bad_policy_is_rejected_naming_the_key(change, message):
    raw = _raw_policy()
    change(raw)
    with pytest.raises(ParameterError, match=message) as error:
        limit_policy_from_mapping(raw, 'limits.yaml')
    assert str(error.value).startswith('limits.yaml: ') and '\n' not in str(error.value)


def test_overrides_go_through_the_policy_schema():
    """--set limits.KEY=VALUE: the file's keys, checked by the same schema, named as overrides."""
    raw = _raw_policy()
    policy = limit_policy_from_mapping(raw, 'limits.yaml', {'nogo_probability': 0.05, 'wire_safety_factor': 10})
    assert (policy.nogo_probability, policy.caution_probability) == (0.05, 0.10)
    assert policy.criterion('wire_tension').nogo_threshold == pytest.approx(29800.0)   # MBL / 10
    with pytest.raises(ParameterError, match=r'^limits.yaml overrides: confidence must be > 0 and < 1, got 1$'):
        limit_policy_from_mapping(raw, 'limits.yaml', {'confidence': 1.0})
    with pytest.raises(ParameterError, match=r"^limits.yaml overrides: unknown key 'nogo_probabilty'"):
        limit_policy_from_mapping(raw, 'limits.yaml', {'nogo_probabilty': 0.2})


# --------------------------------------------------------------------------- live monitor

def _status(monitor):
    return {s.name: s for s in monitor.status()}


def test_monitor_separates_phases_and_judges_peaks(policy):
    m = LimitMonitor(policy)
    assert _status(m)['accel_y_launch'].level == 'STALE'
    assert m.update_acceleration(0.0, 0.1 * G, 0.0, 'lowering')
    assert m.update_acceleration(0.1, -0.25 * G, 0.3 * G, 'lowering')   # |ay| counts
    s = _status(m)
    assert s['accel_y_launch'].value == pytest.approx(0.25) and s['accel_y_launch'].level == 'CAUTION'
    assert s['accel_z_up_launch'].level == 'GO' and s['accel_z_up_launch'].limit_level == 1  # v4: level 1 is GO
    assert s['accel_z_up_launch'].threshold == pytest.approx(0.65)
    assert s['accel_z_up_splash'].level == 'STALE'
    m.update_acceleration(0.2, 0.0, 0.7 * G, 'splash_zone')
    m.update_acceleration(0.3, 0.0, -1.0 * G, 'splash_zone')            # free fall
    s = _status(m)
    assert s['accel_z_up_splash'].level == 'CAUTION' and s['accel_z_up_splash'].limit_level == 2
    assert s['accel_z_down_splash'].level == 'GO' and s['accel_z_down_splash'].value == pytest.approx(0.0)
    assert s['accel_z_up_launch'].value == pytest.approx(0.3)            # launch peak unchanged
    assert s['accel_y_released'].level == 'STALE'
    m.update_acceleration(0.35, 0.0, 1.0 * G, 'splash_zone')
    assert _status(m)['accel_z_up_splash'].level == 'NO-GO'              # level 3, 1.0 g
    # after release: the released phase's horizontal criterion judges, the splash peaks end
    m.update_acceleration(0.4, 0.4 * G, 5 * G, 'released')
    s = _status(m)
    assert s['accel_y_splash'].value == pytest.approx(0.0)
    assert s['accel_y_released'].value == pytest.approx(0.4) and s['accel_y_released'].level == 'NO-GO'
    assert s['accel_z_up_splash'].value == pytest.approx(1.0)


def test_monitor_with_the_v3_policy_reads_level_1_as_caution(v3):
    m = LimitMonitor(v3)
    m.update_acceleration(0.0, 0.0, 0.3 * G, 'lowering')
    s = _status(m)
    assert s['accel_z_up_launch'].level == 'CAUTION' and s['accel_z_up_launch'].threshold == pytest.approx(0.65)
    assert 'accel_y_released' not in s


def test_monitor_rejects_nan_and_out_of_order_and_counts_them(policy):
    m = LimitMonitor(policy)
    assert m.update_acceleration(1.0, 0.0, 0.0)
    assert not m.update_acceleration(2.0, math.nan, 0.0)
    assert not m.update_acceleration(1.0, 9 * G, 0.0)   # duplicate stamp
    assert not m.update_acceleration(0.5, 9 * G, 0.0)   # out of order
    assert not m.update_tension(3.0, math.inf)
    assert m.rejected == {'non_finite': 2, 'out_of_order': 2, 'no_estimate': 0}
    assert _status(m)['accel_y_launch'].level == 'GO'


def test_monitor_wire_tension_against_mbl_over_six(policy):
    m = LimitMonitor(policy)
    m.update_tension(0.0, 36000.0)
    assert _status(m)['wire_tension'].level == 'GO'
    m.update_tension(0.1, 50000.0)
    s = _status(m)['wire_tension']
    assert s.level == 'NO-GO' and s.limit_level == 1 and s.threshold == pytest.approx(298000.0 / 6)


def _quaternion(axis, angle_rad):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return (*(axis * math.sin(angle_rad / 2)), math.cos(angle_rad / 2))


def test_imu_specific_force_becomes_kinematic_acceleration(policy):
    q = _quaternion((1, 0, 0), math.radians(30))       # IMU heeled 30° about x
    # a still IMU reads +g on its body up axis: world up = R * body_up
    body_up = quaternion_rotate((-q[0], -q[1], -q[2], q[3]), (0, 0, G))
    m = LimitMonitor(policy)
    assert m.update_imu(0.0, q, body_up)
    s = _status(m)
    assert s['accel_y_launch'].value == pytest.approx(0.0, abs=1e-12)
    assert s['accel_z_up_launch'].value == pytest.approx(0.0, abs=1e-12)
    # free fall: the IMU reads zero specific force, kinematic acceleration 1 g down
    m.update_imu(0.1, q, (0.0, 0.0, 0.0))
    assert _status(m)['accel_z_down_launch'].value == pytest.approx(0.0)   # excess over free fall
    # a 0.5 g upward kinematic acceleration reads 1.5 g on the up axis
    m.update_imu(0.2, q, tuple(1.5 * np.asarray(body_up)))
    assert _status(m)['accel_z_up_launch'].value == pytest.approx(0.5)
    assert not m.update_imu(0.3, (0, 0, 0, 0), (0, 0, G))                 # not a rotation
    assert m.rejected['non_finite'] == 1


def test_quaternion_rotation_matches_rotation_matrix():
    q = _quaternion((0, 0, 1), math.pi / 2)
    assert quaternion_rotate(q, (1, 0, 0)) == pytest.approx([0, 1, 0], abs=1e-12)
