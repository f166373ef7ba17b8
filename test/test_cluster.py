"""Scale-out on Dask (rescue_craft_sim/studies/cluster.py): a LocalCluster on 127.0.0.1 gives results
bit-identical to the local run, for an ensemble prediction (seeds in slices) and for a
workability study (cells as tasks), and bad ``--scheduler`` values are one-line errors."""
from __future__ import annotations

import json
from dataclasses import asdict

import pytest

from rescue_craft_sim import cli
from rescue_craft_sim.studies.cluster import SchedulerError, cluster_ensemble, dask_client, parse_scheduler, seed_slices
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.craft.simulation import simulate_ensemble
from rescue_craft_sim.studies.workability import run_cells, build_cells, study_variants, table_sea_states

SEEDS = [3, 4, 5, 6, 7]


def as_plain(peaks) -> list:
    return [json.dumps(p.to_dict() if hasattr(p, 'to_dict') else asdict(p), sort_keys=True, default=str)
            for p in peaks]


def test_a_local_cluster_is_bit_identical_to_the_local_run(tmp_path, capsys):
    config = load_launch_config('conventional')
    sea = sea_state_by_number('4')
    local = simulate_ensemble(config, sea, SEEDS)
    cells = build_cells(study_variants('baseline'), ['conventional'], table_sea_states(['2', '3']), None)
    pool = run_cells(cells, SEEDS[:2], tmp_path / 'pool', workers=1)
    with dask_client('local', 2) as client:
        distributed = cluster_ensemble(client, slice_runs=2)(config, sea, SEEDS)
        dask = run_cells(cells, SEEDS[:2], tmp_path / 'dask', workers=2, scheduler='local')
    assert as_plain(distributed) == as_plain(local)   # every field of every run, in seed order
    assert {c.sea_key: json.dumps(v, sort_keys=True) for c, v in dask.items()} == \
        {c.sea_key: json.dumps(v, sort_keys=True) for c, v in pool.items()}
    lines = capsys.readouterr().err
    assert '[3/3] seeds' in lines   # progress per task: slices 3-4, 5-6, 7


def test_seed_slices_keep_the_order():
    assert seed_slices([1, 2, 3, 4, 5], 2) == [[1, 2], [3, 4], [5]]
    with pytest.raises(ValueError, match='slice_runs'):
        seed_slices([1], 0)


@pytest.mark.parametrize('text', ['remote', 'tcp://host', 'tcp://host:0', 'tcp://host:99999', 'http://a:1'])
def test_bad_scheduler_addresses_are_rejected(text):
    with pytest.raises(SchedulerError, match='--scheduler'):
        parse_scheduler(text)


def test_good_scheduler_values():
    assert parse_scheduler(None) is None
    assert parse_scheduler('local') == 'local'
    assert parse_scheduler('tcp://10.0.0.5:8786') == 'tcp://10.0.0.5:8786'


@pytest.mark.parametrize('command', [['predict', '--sea-state', '3', '--runs', '2'],
                                     ['workability', '--sea-states', '3', '--runs', '2', '--no-plots']])
def test_the_commands_reject_a_bad_scheduler_in_one_line(command, tmp_path, capsys):
    status = cli.main(command + ['--scheduler', 'tcp://nowhere', *(['--out', str(tmp_path)]
                                                                   if command[0] == 'workability' else [])])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1 and '--scheduler' in err[0], err
