"""launch_advisor's lee advice over real DDS (ROS_DOMAIN_ID 140).

The test is the FPSO's motion source and its gyro (``fpso/heading``, true heading 45°). The
advisor judges both davits and the headings ±15° after each advisory (2 runs: every level
NO-GO, too few for a GO; the physics is test_lee_live's). The ``lee_advice`` topic appears
after the advisory, names the true heading of each alternative, and goes STALE with the
advisory when the motion stops.
"""
from __future__ import annotations

import time

import pytest

rclpy = pytest.importorskip('rclpy')


from rescue_craft_sim.ros import conversions  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest, StillFpso, advisor_listeners  # noqa: E402
from rescue_craft_sim.settings import topics  # noqa: E402

DOMAIN_ID = 140
LEE_PARAMETERS = {'n_runs': 2, 'period_s': 600.0, 'sea_state': '3', 'workers': 1, 'sea_state_input': 'parameters',
                  'direction_deg': 60.0, 'davits': 'port,starboard', 'heading_control': '15',
                  'heading_input': 'topic', 'wave_direction_input': 'parameters', 'launch_side': 'port'}


def fields(message):
    return conversions.status_to_advisory_fields(message)


def test_lee_advice_follows_the_advisory_and_goes_stale_with_it():
    with GraphUnderTest(DOMAIN_ID) as g:
        g.start('launch_advisor', LEE_PARAMETERS)
        advisories, lee = advisor_listeners(g)
        fpso = StillFpso(g, heading_deg=45.0)
        for topic in (topics.FPSO_ODOM, topics.FPSO_ACCEL, topics.FPSO_HEADING):
            g.wait_for_subscriber(topic)

        def judged(items):
            return [(t, m) for t, m in items if fields(m)[0] != 'STALE']

        fpso.until(lambda: judged(lee), 90.0, 'a judged lee advice')   # typically 40 s on a loaded machine
        advised_at = judged(advisories)[0][0]
        lee_at, message = judged(lee)[0]
        assert lee_at >= advised_at   # after the advisory, never before it
        level, reason, values = fields(message)
        assert message.name == 'launch_advisor/lee'
        assert values['davits'] == 'port,starboard' and values['heading_offsets_deg'] == '-15,+15'
        assert values['heading_deg'] == '45'
        assert values['heading.+15.starboard.heading_deg'] == '60'
        assert values['side.starboard.wave_dir_deg'] == '300' and values['lee'] == 'starboard'
        assert {values['side.port.level'], values['side.starboard.level']} == {'NO-GO'}   # 2 runs: too few
        assert level == 'NO-GO'
        assert reason.startswith('NO-GO now on the port davit')

        stop_at = time.monotonic()   # motion and gyro stop: the advisory and the advice go STALE
        g.spin_until(lambda: any(t > stop_at and fields(m)[0] == 'STALE' for t, m in lee), 10.0, 'a STALE lee advice')
        stale_advisory = [t for t, m in advisories if t > stop_at and fields(m)[0] == 'STALE']
        stale_lee = [(t, m) for t, m in lee if t > stop_at and fields(m)[0] == 'STALE']
        assert stale_advisory and stale_lee[0][0] >= stale_advisory[0]
        assert fields(stale_lee[0][1])[1].startswith('STALE: the advisory is STALE ('), fields(stale_lee[0][1])[1]
