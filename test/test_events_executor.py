"""``RESCUE_CRAFT_SIM_EXECUTOR=events`` (domain 173): the nodes on rclpy's EventsExecutor.

rclpy 7.1.6's ``EventsExecutor.spin()`` runs no timers and ignores rclpy.shutdown()
(scripts/events_executor_repro.py), so fpso_motion published nothing under it.
``runtime.SteppedEventsExecutor`` steps it with ``spin_once``. Here fpso_motion (timers)
and launch_dynamics (subscriptions, a service) run under it: motion flows at its rate, a
launch started through the service produces craft samples, and SIGINT ends both with status 0.
"""
from __future__ import annotations

import time

import pytest

rclpy = pytest.importorskip('rclpy')

from geometry_msgs.msg import AccelStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from rescue_craft_sim.ros import qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 173


def test_nodes_run_timers_subscriptions_services_and_stop_under_the_events_executor():
    with GraphUnderTest(DOMAIN_ID) as g:
        g.supervisor.env['RESCUE_CRAFT_SIM_EXECUTOR'] = 'events'
        g.start('fpso_motion', {'sea_state': '3', 'seed': 2})
        g.start('launch_dynamics', {'design': 'conventional'})
        motion = g.collect(Odometry, 'fpso/odom', qos.SENSOR)
        craft = g.collect(AccelStamped, 'craft/accel', qos.SENSOR)
        g.spin_until(lambda: len(motion) > 10, 60.0, 'motion under the events executor')
        first, started = len(motion), time.monotonic()
        g.spin_for(2.0)
        rate_hz = (len(motion) - first) / (time.monotonic() - started)
        assert 35.0 < rate_hz < 65.0, rate_hz   # 50 Hz, give or take the probe's own scheduling
        reply = g.call(Trigger, 'launch/start', timeout_s=30.0)
        assert reply.success, reply.message
        g.spin_until(lambda: len(craft) > 50, 30.0, 'craft samples under the events executor')
        statuses = g.close()
    assert statuses == {'fpso_motion': 0, 'launch_dynamics': 0}, statuses
