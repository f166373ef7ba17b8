"""``rescue-craft-sim bag-verify BAG``: check a bag's CRCs, records and metadata counts.

Exit status 0 when the bag is sound, 1 when it is damaged (one line per problem: file,
offset / chunk, what), 2 when there is nothing to verify (no such path, not a bag, a
storage other than mcap / sqlite3). What is checked: :mod:`rescue_craft_sim.bags.verify`.
"""
from __future__ import annotations

import argparse

NAME = 'bag-verify'
HELP = ('check a bag: every MCAP chunk, data and summary CRC, every record, and the metadata.yaml '
        'counts against the messages in the files (exit 0 sound, 1 damaged, 2 not a bag)')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('bag', metavar='BAG', help='rosbag2 bag folder, or one .mcap / .db3 file')
    parser.add_argument('--quiet', action='store_true', help='print nothing when the bag is sound')


def run(args: argparse.Namespace) -> int:
    from rescue_craft_sim.bags.verify import verify_bag  # rosbags: only once the command runs (start-up)
    report = verify_bag(args.bag)   # BagError (nothing to verify): one line, exit status 2
    if report.ok:
        if not args.quiet:
            print(report.summary())
            for note in report.notes:
                print(f'  note: {note}')
        return 0
    for damage in report.damage:
        print(f'{report.bag}: DAMAGED: {damage.line()}')
    return 1
