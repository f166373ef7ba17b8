"""``sea_state`` takes 5 and "5" alike.

Restarting a node from its ``ps`` line failed: the shell strips the quotes of
``-p sea_state:='5'``, rcl's YAML parser then gives the integer 5, and the parameter
rejected it. Unit checks without ROS, then the reproduction over real DDS
(ROS_DOMAIN_ID 100): fpso_motion restarted from its own /proc command line through a shell.
"""
from __future__ import annotations

import shlex
import subprocess
from pathlib import Path

import pytest

from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.sea.sea_states import sea_state_by_number, sea_state_key

DOMAIN_ID = 100


@pytest.mark.parametrize('value, key', [(5, '5'), ('5', '5'), (' 5 ', '5'), (0, '1'), ('0-1', '1'),
                                        ('>8', '9'), (9, '9')])
def test_sea_state_key_takes_numbers_and_strings_alike(value, key):
    assert sea_state_key(value) == key
    assert sea_state_by_number(value) == sea_state_by_number(key)


@pytest.mark.parametrize('value', [True, 5.0, None, [5]])
def test_sea_state_key_rejects_other_types_with_a_reason(value):
    with pytest.raises(ParameterError, match='table number'):
        sea_state_key(value)


def test_node_parameter_spec_accepts_an_integer():
    pytest.importorskip('rclpy')
    from rescue_craft_sim.ros.sea_parameters import SEA_PARAMETERS, sea_from_parameters
    spec = next(s for s in SEA_PARAMETERS if s.name == 'sea_state')
    for value in (5, '5'):
        coerced = spec.coerce(value)
        assert coerced == '5' and spec.problem(coerced) is None
    assert spec.problem(spec.coerce(True)) is not None      # YAML `yes` is not a sea state
    assert 'unknown sea state' in spec.problem(spec.coerce(12))
    values = {s.name: s.default for s in SEA_PARAMETERS}
    assert sea_from_parameters(dict(values, sea_state=3)) == sea_from_parameters(dict(values, sea_state='3'))


def _cmdline(pid: int) -> list:
    return [arg.decode() for arg in Path(f'/proc/{pid}/cmdline').read_bytes().split(b'\0') if arg]


def test_a_node_restarts_from_its_ps_line_through_a_shell(tmp_path):
    pytest.importorskip('rclpy')
    from diagnostic_msgs.msg import DiagnosticStatus

    from rescue_craft_sim.ros import conversions, qos
    from rescue_craft_sim.ros.testing import GraphUnderTest, write_test_rao

    rao = write_test_rao(tmp_path)
    with GraphUnderTest(DOMAIN_ID) as g:
        first = g.start('fpso_motion', {'rao_file': str(rao), 'sea_state': '4', 'rate_hz': 10.0})
        g.wait_for_publisher('sea_state')  # up and running: its command line is final (after any re-exec)
        argv = _cmdline(first.pid)
        assert "sea_state:='4'" in argv, argv          # what ps shows, quotes and all
        g.supervisor.stop(first)
        assert first.popen.returncode == 0
        # What a person does: paste the ps line into a shell, which strips the quotes.
        line = ' '.join(argv)
        assert shlex.split(line)[argv.index("sea_state:='4'")] == 'sea_state:=4'
        log = open(tmp_path / 'restarted.log', 'w')
        second = g.supervisor.start('fpso_motion_again', ['bash', '-c', 'exec ' + line],
                                    stdout=log, stderr=subprocess.STDOUT)
        sea_msgs = g.collect(DiagnosticStatus, 'sea_state', qos.LATCHED)
        g.spin_until(lambda: bool(sea_msgs) or not second.running(), 30.0, 'sea_state of the restarted node')
        log.flush()
        assert second.running(), (tmp_path / 'restarted.log').read_text()
        assert 'fpso_motion' in ' '.join(_cmdline(second.pid))  # bash exec'ed the node: its PID is ours
        sea, _seed = conversions.status_to_sea_state(sea_msgs[-1])
        assert sea.hs_m == sea_state_by_number(4).hs_m
        # At run time too: an integer is taken, a boolean refused with a reason.
        (ok,) = g.set_parameters('fpso_motion', {'sea_state': 2})
        assert ok.successful, ok.reason
        assert g.get_parameters('fpso_motion', ['sea_state']) in ([2], ['2'])
        (bad,) = g.set_parameters('fpso_motion', {'sea_state': True})
        assert not bad.successful and 'sea_state' in bad.reason
        count = len(sea_msgs)
        g.spin_until(lambda: len(sea_msgs) > count or
                     conversions.status_to_sea_state(sea_msgs[-1])[0].hs_m == sea_state_by_number(2).hs_m,
                     20.0, 'sea_state 2 published')
        assert conversions.status_to_sea_state(sea_msgs[-1])[0].hs_m == sea_state_by_number(2).hs_m
