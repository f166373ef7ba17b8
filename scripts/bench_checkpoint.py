#!/usr/bin/env python3
"""Time the bag recorder's checkpoint (``BagWriter.checkpoint``): a recorded graph bag copied
message by message into a fresh MCAP bag, a checkpoint every N messages (prints, asserts nothing).

    .venv/bin/python scripts/bench_checkpoint.py BAG [--every 2500] [--repeat 20]

BAG is a bag recorded by the graph (``graph --record DIR``: all of its ~19 topics, so that
the metadata text is as long as the recorder's); ``--every`` 2500 messages is about one
0.5 s checkpoint period of a x10 graph. Printed: the metadata text's time with the writer's
YAML emitter (libyaml) and with ruamel's pure-Python one (the writer's before), and each
checkpoint's time against the number of chunks written so far (the MCAP summary grows with them).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from io import StringIO
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from rescue_craft_sim.bags import writer as bag_writer  # noqa: E402
from rescue_craft_sim.bags.reader import open_bag  # noqa: E402


def ruamel_text(data: object) -> str:
    from ruamel.yaml import YAML
    emitter = YAML(typ='safe')
    emitter.default_flow_style = False
    stream = StringIO()
    emitter.dump(data, stream)
    return stream.getvalue()


def median_ms(work, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e3


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('bag', type=Path)
    parser.add_argument('--every', type=int, default=2500, help='messages between two checkpoints')
    parser.add_argument('--repeat', type=int, default=20, help='repetitions of the metadata-text timing')
    args = parser.parse_args()
    with open_bag(args.bag) as reader, tempfile.TemporaryDirectory() as tmp:
        copy = bag_writer.BagWriter(Path(tmp) / 'copy', 'mcap')
        for info in reader.topics.values():
            copy.add_topic(info.name, info.msgtype, info.qos)
        checkpoints = []
        for index, message in enumerate(reader.messages(decode=False), start=1):
            copy.write(message.topic, message.timestamp_ns, message.raw)
            if index % args.every == 0:
                start = time.perf_counter()
                copy.checkpoint()
                checkpoints.append((index, time.perf_counter() - start))
        metadata = {'rosbag2_bagfile_information': copy._metadata()}
        print(f'{args.bag}: {len(reader.topics)} topics, {copy.message_count} messages, '
              f'YAML emitter {bag_writer._YAML_DUMPER.__name__}')
        print(f'  metadata.yaml text: {median_ms(lambda: bag_writer._yaml_text(metadata), args.repeat):.1f} ms '
              f'(writer), {median_ms(lambda: ruamel_text(metadata), args.repeat):.1f} ms (ruamel, before); '
              f'two per checkpoint')
        for index, seconds in checkpoints[:: max(1, len(checkpoints) // 8)]:
            print(f'  checkpoint after {index:7d} messages: {seconds * 1e3:6.1f} ms')
        copy.close()
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
