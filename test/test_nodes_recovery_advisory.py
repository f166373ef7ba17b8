"""launch_advisor's recovery advisory over real DDS (ROS_DOMAIN_ID 155).

The test is the FPSO's motion source. The advisor judges a recovery after each advisory
(``recovery_advisory: true``, 2 runs in sea state 5: NO-GO, too few for a GO; the levels
against the offline command are test_recovery_live's). The latched ``recovery_advisory``
topic appears after the advisory, is re-published with the advisory's heartbeat, and goes
STALE with the advisory when the motion stops.
"""
from __future__ import annotations

import time

import pytest

rclpy = pytest.importorskip('rclpy')

from rescue_craft_sim.ros import conversions  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest, StillFpso, advisor_listeners  # noqa: E402
from rescue_craft_sim.settings import topics  # noqa: E402

DOMAIN_ID = 155
PARAMETERS = {'n_runs': 2, 'period_s': 600.0, 'sea_state': '5', 'workers': 1, 'sea_state_input': 'parameters',
              'recovery_advisory': True}


def fields(message):
    return conversions.status_to_advisory_fields(message)


def test_the_recovery_advisory_follows_the_advisory_beats_with_it_and_goes_stale_with_it():
    with GraphUnderTest(DOMAIN_ID) as g:
        g.start('launch_advisor', PARAMETERS)
        advisories, recovery = advisor_listeners(g, topics.RECOVERY_ADVISORY)
        fpso = StillFpso(g)
        for topic in (topics.FPSO_ODOM, topics.FPSO_ACCEL):
            g.wait_for_subscriber(topic)

        def judged(items):
            return [(t, m) for t, m in items if fields(m)[0] != 'STALE']

        fpso.until(lambda: len(judged(recovery)) >= 3, 90.0, 'a judged recovery advisory, beating')
        advised_at = judged(advisories)[0][0]
        recovery_at, message = judged(recovery)[0]
        assert recovery_at >= advised_at   # after the advisory, never before it
        level, reason, values = fields(message)
        assert message.name == 'launch_advisor/recovery'
        assert level == 'NO-GO' and 'recovery: ' in reason, reason
        assert values['operation'] == 'recovery' and values['n_runs'] == '2'
        assert values['advisory_level'] == fields(judged(advisories)[-1][1])[0]
        # re-published with the heartbeat: the same verdict, again
        assert {fields(m)[1] for _t, m in judged(recovery)} == {reason}

        stop_at = time.monotonic()   # the motion stops: the advisory and the recovery go STALE
        g.spin_until(lambda: any(t > stop_at and fields(m)[0] == 'STALE' for t, m in recovery), 10.0,
                     'a STALE recovery advisory')
        stale_advisory = [t for t, m in advisories if t > stop_at and fields(m)[0] == 'STALE']
        stale_recovery = [(t, m) for t, m in recovery if t > stop_at and fields(m)[0] == 'STALE']
        assert stale_advisory and stale_recovery[0][0] >= stale_advisory[0]
        assert fields(stale_recovery[0][1])[1].startswith('STALE: the advisory is STALE ('), \
            fields(stale_recovery[0][1])[1]
