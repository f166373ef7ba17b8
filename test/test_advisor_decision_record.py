"""The advisor's decision record (the ``launch_advisor`` node's ``~/write_decision_record``):
the same page as ``predict --report`` (studies/decision_record.decision_record_html, called
by both, no copy), for the core's latest prediction, under the advisory published now.

Pure: an :class:`AdvisorCore` on a manual clock with fake launches (test/launch_fakes.py),
predictions inline. Over DDS (ROS_DOMAIN_ID 166): the node's service before any prediction
(refused: no prediction yet), after one (the record's path, its verdict the published level),
once the motion stopped (a record that says STALE) and into a folder that cannot be made
(refused with the reason).
"""
from __future__ import annotations

import html
import os
import re

import numpy as np
import pytest

pytest.importorskip('matplotlib')

from launch_fakes import benign  # noqa: E402
from rescue_craft_sim.decision.advisory import load_advisor_settings  # noqa: E402
from rescue_craft_sim.live.advisor import AdvisorCore, load_advisor_node_settings  # noqa: E402
from rescue_craft_sim.live.clock import ManualClock  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.studies import decision_record  # noqa: E402

DOMAIN_ID = 166
RATE_HZ = 10.0


def fake_ensemble(config, sea, seeds, **_kwargs):
    return [benign(seed, design=config.design) for seed in seeds]


def make_core():
    settings = load_advisor_settings(overrides={'n_runs': 30, 'source': 'sea_state', 'period_s': 600.0})
    node_settings = load_advisor_node_settings(overrides={'sea_state_input': 'parameters'})
    clock = ManualClock()
    core = AdvisorCore(settings, node_settings, sea_state_by_number('4'), clock, simulate=fake_ensemble)
    return core, clock


def run(core, clock, until_s, motion=True):
    """Tick the check timer every 0.1 s up to ``until_s``, FPSO motion at RATE_HZ if ``motion``."""
    t = clock.now
    while t < until_s - 1e-9:
        t = round(t + 1.0 / RATE_HZ, 6)
        clock.set(t)
        if motion:
            core.on_motion(t, np.zeros(3), np.zeros(3), np.zeros(3))
        core.on_check()


def write(core, folder):
    return decision_record.write_advisor_record(
        str(folder), core.last_prediction, core.publication.current, core.advisor.policy, 'port',
        core.advisor.launch_config.waves, 'test advisor', 'service /launch_advisor/write_decision_record')


def verdict(text: str) -> str:
    match = re.search(r'<div class="verdict"[^>]*>([^<]*)</div>', text)
    assert match, 'no verdict on the page'
    return html.unescape(match.group(1))


def test_the_record_of_the_cores_latest_prediction_is_predicts_page(tmp_path, monkeypatch):
    core, clock = make_core()
    run(core, clock, 1.0, motion=False)
    ok, why = write(core, tmp_path)
    assert not ok and why.startswith('no decision record written: no prediction yet') and 'STALE' in why
    assert os.listdir(tmp_path) == []

    run(core, clock, 3.0)                      # fresh motion: a prediction (inline), published
    last = core.last_prediction
    assert last is not None and last.prediction is not None and core.publication.current is last
    assert last.prediction.peaks == ()         # the ensemble travels without the per-run peaks
    # the same pure function predict uses: with one context, the file is its page to the byte
    context = decision_record.record_context('test advisor', 'service x', ())
    monkeypatch.setattr(decision_record, 'record_context', lambda *_args: context)
    ok, path = write(core, tmp_path / 'records')
    assert ok and os.path.isabs(path) and path.startswith(str(tmp_path / 'records'))
    text = open(path, encoding='utf-8').read()
    assert text == decision_record.decision_record_html(
        last.prediction, last, decision_record.record_headline(last.prediction, last), core.advisor.policy, context)
    assert verdict(text) == last.level and path.endswith(f'_{last.level}.html')
    monkeypatch.undo()

    ok, path = write(core, tmp_path / 'records')   # the inputs the advisor rested on, and by what
    text = html.unescape(open(path, encoding='utf-8').read())
    assert 'sea state 4' in text and 'launch side' in text and 'test advisor' in text
    assert 'samples accepted' in text and 'the sea state (the sea_state topic' in text
    for name in last.prediction.criteria:
        assert name in text
    assert '<script' not in text.lower() and 'http' not in text.lower()
    assert len(os.listdir(tmp_path / 'records')) == 2   # never one over the other

    # the motion stops: the advisory is STALE, and so is the record (its criteria: not valid now)
    run(core, clock, 6.0, motion=False)
    assert core.publication.current.level == 'STALE'
    ok, path = write(core, tmp_path / 'records')
    text = open(path, encoding='utf-8').read()
    assert ok and verdict(text) == 'STALE' and path.endswith('_STALE.html')
    assert 'FPSO motion sample is' in html.unescape(text) and 'not valid now' in text


def test_a_folder_that_cannot_be_made_is_refused_with_the_reason(tmp_path):
    core, clock = make_core()
    run(core, clock, 3.0)
    blocker = tmp_path / 'a_file'
    blocker.write_text('not a folder')
    ok, why = write(core, blocker / 'records')
    assert not ok and why.startswith(f'no decision record written: folder {blocker / "records"}: '), why
    assert decision_record.default_record_dir().endswith(os.path.join('', 'decision_records'))


def test_predict_and_the_advisor_share_the_headline():
    """A GO with no run at any level says so; any other verdict is its reason, its level once."""
    core, clock = make_core()
    run(core, clock, 3.0)
    last = core.last_prediction
    headline = decision_record.record_headline(last.prediction, last)
    assert headline.startswith(last.level)
    record, why = decision_record.advisor_record(last, last)
    assert why == '' and record.headline == headline and record.advisory is last


def test_the_nodes_service_writes_the_record_or_says_why_not(tmp_path):
    pytest.importorskip('rclpy')
    from diagnostic_msgs.msg import DiagnosticStatus
    from geometry_msgs.msg import AccelStamped
    from nav_msgs.msg import Odometry
    from std_srvs.srv import Trigger

    from rescue_craft_sim.ros import conversions, qos
    from rescue_craft_sim.ros.testing import GraphUnderTest
    from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
    cog_z_m = load_fpso_geometry().cog_z_m
    service = '/launch_advisor/write_decision_record'
    with GraphUnderTest(DOMAIN_ID, log_dir=tmp_path) as graph:
        graph.start('launch_advisor', {'n_runs': 2, 'period_s': 600.0, 'sea_state': '1', 'workers': 1,
                                       'sea_state_input': 'parameters',
                                       'decision_record_dir': str(tmp_path / 'records')})
        advisories = graph.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
        odom = graph.node.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
        accel = graph.node.create_publisher(AccelStamped, 'fpso/accel', qos.SENSOR)

        reply = graph.call(Trigger, service, timeout_s=60.0)
        assert not reply.success and reply.message.startswith('no decision record written: no prediction yet')

        def send() -> None:   # the FPSO motion source, 20 Hz, stamped with the probe's clock
            t_s = graph.node.get_clock().now().nanoseconds * 1e-9
            pose, acceleration = conversions.fpso_motion_to_messages(t_s, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0),
                                                                     (0.0, 0.0, 0.0), cog_z_m)
            odom.publish(pose)
            accel.publish(acceleration)
        motion = graph.node.create_timer(0.05, send)

        def level(a) -> str:
            return conversions.level_name(a.level)
        graph.spin_until(lambda: advisories and level(advisories[-1]) != 'STALE', 300.0, 'a prediction published')
        heard = len(advisories) - 1
        reply = graph.call(Trigger, service, timeout_s=60.0)
        assert reply.success, reply.message
        text = open(reply.message, encoding='utf-8').read()
        assert os.path.dirname(reply.message) == str(tmp_path / 'records')
        # the verdict: the advisory published when the request came (the machine may be loaded)
        around = [(level(a), a.message) for a in advisories[heard:]]
        assert verdict(text) in {lv for lv, _ in around}, around
        assert 'sea state 1' in html.unescape(text)
        assert 'launch_advisor node /launch_advisor' in html.unescape(text)

        motion.cancel()   # the motion stops: STALE, and a record that says so
        graph.spin_until(lambda: level(advisories[-1]) == 'STALE', 30.0, 'STALE without motion')
        reply = graph.call(Trigger, service, timeout_s=60.0)
        assert reply.success and verdict(open(reply.message, encoding='utf-8').read()) == 'STALE'

        blocker = tmp_path / 'a_file'
        blocker.write_text('not a folder')
        (result,) = graph.set_parameters('launch_advisor', {'decision_record_dir': str(blocker / 'records')})
        assert result.successful, result.reason
        reply = graph.call(Trigger, service, timeout_s=60.0)
        assert not reply.success and reply.message.startswith(f'no decision record written: folder {blocker}')
        assert graph.supervisor.find('launch_advisor').running()
