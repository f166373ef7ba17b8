"""``rescue-craft-sim worker start|stop|status``: a warm background process for one-launch commands.

While a worker runs, ``simulate`` and ``motion`` run in a fork of it instead of paying
numba's import and kernel loading in every process (:mod:`rescue_craft_sim.cli.warm_worker`);
their output and exit status are the same either way. No worker runs unless started; it
exits after ``--idle-timeout`` seconds without a command, on ``worker stop``, or when the
package's sources change (the next command then runs in its own process).
"""
from __future__ import annotations

import argparse
import json
import time
from typing import Any, Dict, Optional

from rescue_craft_sim.cli import warm_worker
from rescue_craft_sim.cli.commands.options import CommandOptions, SettingType

NAME = 'worker'
HELP = ('start, stop or show a warm background worker that runs `simulate` and `motion` without '
        'their start-up (~1 s of numba for simulate; same output and exit status; none runs unless '
        'started; RESCUE_CRAFT_SIM_WORKER=off bypasses it)')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('action', choices=('start', 'stop', 'status'))
    idle_timeout_s = warm_worker.IDLE_TIMEOUT_S
    parser.add_argument('--idle-timeout', type=SettingType(CommandOptions, 'idle_timeout_s'), default=idle_timeout_s,
                        metavar='S',
                        help=f'start: exit after S seconds without a command (default {idle_timeout_s:.0f})')
    parser.add_argument('--json', action='store_true', help='print the status as JSON')


def run(args: argparse.Namespace) -> int:
    status: Optional[Dict[str, Any]]
    if args.action == 'start':
        try:
            status = warm_worker.start(args.idle_timeout)
        except warm_worker.WorkerError as error:
            raise OSError(str(error)) from None
    elif args.action == 'stop':
        status = warm_worker.request('stop')
        if status is None:
            print('no worker running' if not args.json else json.dumps({'running': False}))
            return 0
        deadline = time.monotonic() + 10.0
        while warm_worker.socket_path().exists() and time.monotonic() < deadline:
            time.sleep(0.05)
    else:
        status = warm_worker.request('status')
        if status is None:
            print('no worker running' if not args.json else json.dumps({'running': False}))
            return 0
    assert status is not None
    if args.json:
        print(json.dumps({'running': args.action != 'stop', **status}, sort_keys=True))
    elif args.action == 'stop':
        print(f'worker {status["pid"]} stopped')
    else:
        print(f'worker {status["pid"]} serving {status["socket"]}: {status["served"]} commands run, '
              f'idle timeout {status["idle_timeout_s"]:.0f} s')
    return 0
