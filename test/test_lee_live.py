"""The live lee advice in the advisor's core, in process (no DDS; MODEL.md §12.7).

The case comes from the offline command first, on the same seeds (30 runs from seed 1):

    rescue-craft-sim predict --sea-state 3 --wave-dir 60 --sides both --runs 30 --seed 1
    port davit (sea from 60 deg): NO-GO; limiting accel_y_splash
    starboard davit, the lee (sea from 300 deg): GO
    advice: NO-GO now on the port davit; GO on the starboard davit

A sea from 60° on the port (launch) side, bow quartering: the davit on the weather side is
NO-GO, the one in the lee GO. The core, fed motion on a manual clock, publishes the advisory
first, then the lee advice, whose levels are those ``decision.lee.judge`` gives for each side
(the same ensembles). The advice goes STALE with the advisory, and names a missing input.
"""
from __future__ import annotations

import dataclasses
from typing import Optional

import pytest

from rescue_craft_sim.decision.lee import judge
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.prediction import ensemble_seeds
from rescue_craft_sim.live.lee_advice import RUNNING_PREFIX, davits_problem, parse_davits, parse_heading_control
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from advisor_feed import AdvisorFeed

RUNS, SEED = 30, 1
QUARTERING = {'direction_deg': 60.0}
LEE_ON = {'davits': 'port,starboard', 'wave_direction_input': 'parameters'}


class Fed(AdvisorFeed):
    """The lee advice's feed: sea state 3, the sea from QUARTERING unless told, a port davit."""

    def __init__(self, n_runs: int, node: dict, directions: Optional[dict] = None) -> None:
        super().__init__(n_runs, node, sea_state_by_number('3'), seed=SEED, sea_state_input='parameters',
                         directions=directions or QUARTERING, launch_side='port')


@pytest.fixture(scope='module')
def quartering() -> Fed:
    fed = Fed(RUNS, LEE_ON)
    fed.run(2.0)
    return fed


def test_the_lee_advice_follows_the_advisory_and_agrees_with_the_offline_judge(quartering: Fed) -> None:
    kinds = [kind for kind, _ in quartering.published]
    first_prediction = next(i for i, (k, a) in enumerate(quartering.published)
                            if k == 'advisory' and a.level != Level.STALE)
    first_advice = next(i for i, (k, a) in enumerate(quartering.published) if k == 'lee' and a.level != Level.STALE)
    assert first_prediction < first_advice, kinds   # the advisory first, then the advice
    advisory, lee = quartering.published[first_prediction][1], quartering.last('lee')
    assert advisory.level == Level.NO_GO, advisory.reason      # the weather side, as predict said
    assert lee.values['side.port.level'] == Level.NO_GO
    assert lee.values['side.starboard.level'] == Level.GO, lee.values['side.starboard.reason']
    assert lee.values['lee'] == 'starboard' and lee.values['side.starboard.lee'] == 'true'
    assert lee.values['side.starboard.wave_dir_deg'] == '300'
    assert lee.level == Level.GO   # the best the crew can reach: the other davit
    assert lee.reason == 'NO-GO now on the port davit; GO on the starboard davit'
    # the same ensemble, judged offline by decision.lee directly
    advisor = quartering.core.advisor
    offline = judge(advisor.launch_config, advisor.sea, ensemble_seeds(SEED, RUNS), advisor.policy, 'starboard')
    assert offline.level == lee.values['side.starboard.level']
    assert offline.limiting_criterion == lee.values['side.starboard.limiting_criterion']


def test_a_new_advisory_on_the_same_inputs_keeps_the_alternatives(quartering: Fed) -> None:
    """The alternatives come from the sea state: the next advisory on the same sea, seeds and
    directions takes the advice judged, with itself as the launch held, and runs no job."""
    jobs, before = quartering.core.lee.jobs_done, len(quartering.published)
    quartering.take(quartering.core.on_predict_request()[0])
    quartering.run(quartering.clock.now + 0.2)
    after = quartering.published[before:]
    kinds = [kind for kind, _ in after]
    assert kinds[:2] == ['advisory', 'lee'], kinds
    advisory, lee = after[0][1], after[1][1]
    assert advisory.stamp_s > quartering.published[0][1].stamp_s
    assert lee.values['advisory_stamp_s'] == advisory.status_values()['stamp_s']
    assert lee.values['side.starboard.level'] == Level.GO and lee.level == Level.GO
    assert quartering.core.lee.jobs_done == jobs


def test_the_lee_advice_goes_stale_with_the_advisory(quartering: Fed) -> None:
    lee = quartering.follow_up_when_the_motion_stops('lee')
    assert 'no fresh' in lee.reason or 'motion' in lee.reason, lee.reason


def test_a_missing_wave_direction_names_it_and_never_judges_a_go() -> None:
    fed = Fed(2, {'davits': 'port,starboard'})   # wave_direction_input: none (the default)
    fed.run(1.6)
    assert fed.last('advisory').level != Level.STALE
    lee = fed.last('lee')
    assert lee.level == Level.STALE
    assert 'no wave direction (wave_direction_input: none)' in lee.reason


def test_a_missing_or_old_heading_names_it() -> None:
    fed = Fed(2, {'heading_control': '15', 'heading_input': 'topic', 'wave_direction_input': 'parameters',
                  'heading_stale_after_s': 2.0})
    fed.run(1.6)
    assert fed.last('lee').reason == 'STALE: no FPSO heading on fpso/heading (heading_input: topic)'
    fed.take(fed.core.on_heading(45.0))
    lee = fed.last('lee')
    assert lee.level != Level.STALE or lee.reason.startswith(RUNNING_PREFIX), lee.reason
    assert lee.values['heading.+15.port.heading_deg'] == '60'   # turned clockwise, bow to starboard
    assert lee.values['heading.-15.port.heading_deg'] == '30'
    fed.run(fed.clock.now + 2.5)   # motion still fresh; the heading is not
    lee = fed.last('lee')
    assert fed.last('advisory').level != Level.STALE
    assert lee.level == Level.STALE and 'FPSO heading on fpso/heading is 2.' in lee.reason, lee.reason


def test_the_default_asks_for_no_lee_advice() -> None:
    fed = Fed(2, {})
    fed.run(1.6)
    assert fed.core.lee is None and not [k for k, _ in fed.published if k == 'lee']


def test_the_parameters_are_checked() -> None:
    assert parse_davits('launch', 'port') == ('port',)
    assert parse_davits('[starboard, port]', 'port') == ('port', 'starboard')
    assert parse_davits("['port', 'starboard']", 'starboard') == ('starboard', 'port')   # a string array's text
    assert davits_problem(['port', 'starboard']) is None and davits_problem('starboard') is None
    assert 'is not a side' in davits_problem('port,bow')
    assert parse_heading_control('none') == ()
    assert parse_heading_control(30) == (-15.0, 15.0, -30.0, 30.0)
    with pytest.raises(ValueError, match='lacks the launch side'):
        parse_davits('starboard', 'port')
    with pytest.raises(ValueError, match="'bow' is not a side"):
        parse_davits('port,bow', 'port')
    with pytest.raises(ValueError, match='reach of 15 to 180'):
        parse_heading_control('10')
    with pytest.raises(ValueError, match='neither "none" nor a reach'):
        parse_heading_control('lots')


def test_turning_the_lee_advice_on_at_run_time_judges_the_current_advisory() -> None:
    fed = Fed(2, {'wave_direction_input': 'parameters'})
    fed.run(1.6)
    assert fed.core.lee is None
    core = fed.core
    node_settings = dataclasses.replace(core.node_settings, heading_control='15')
    fed.take(core.on_parameters(core.settings, node_settings, core.sea, {'heading_control'}))
    lee = fed.last('lee')
    assert lee.values['heading_offsets_deg'] == '-15,+15' and 'heading.-15.port.level' in lee.values, lee.reason
    assert lee.values['heading.-15.port.heading_deg'] == '345'   # heading_deg 0 (fixed), turned to port
