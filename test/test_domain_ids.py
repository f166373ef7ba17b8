"""The DDS test modules' ROS_DOMAIN_IDs (test/domain_ids.py): two DDS modules that may run at
the same time, one in each xdist group, never share a domain, and every DDS module names its own."""
# domain_ids: no DDS
# (the examples below name domains and helpers; this module starts no node)
from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

from domain_ids import (DDS_HELPERS, GROUP_SPLIT_DOMAIN_ID, NO_DDS_LINE, dds_domains, declares_no_dds, domain_ids,
                        xdist_group)

TEST_DIR = Path(__file__).resolve().parent


def dds_modules() -> dict:
    return {path.stem: dds_domains(path) for path in sorted(TEST_DIR.glob('test_*.py'))
            if dds_domains(path) is not None}


def test_the_parser_reads_the_ways_a_module_names_its_domains():
    assert domain_ids('"""x over real DDS (ROS_DOMAIN_ID 120)."""') == {120}
    assert domain_ids('DOMAIN_ID = 173\nGraphUnderTest(DOMAIN_ID)') == {173}
    assert domain_ids('record(tmp, domain_id=62)') == {62}
    assert domain_ids("['graph', '--domain-id', '55']") == {55}
    assert domain_ids('ROS_DOMAIN_ID 180-181 (this module)') == {180, 181}
    assert domain_ids('ROS_DOMAIN_ID 160, 161 and 162') == {160, 161, 162}


def test_every_dds_module_names_its_domains_within_one_group():
    modules = dds_modules()
    assert len(modules) > 40, sorted(modules)
    for name, domains in modules.items():
        assert domains, f'{name} talks DDS but names no ROS_DOMAIN_ID'
        assert max(domains) <= 232, (name, domains)   # Fast DDS takes domains 0..232
        sides = {domain < GROUP_SPLIT_DOMAIN_ID for domain in domains}
        assert len(sides) == 1, f'{name}: domains {sorted(domains)} on both sides of {GROUP_SPLIT_DOMAIN_ID}'


def test_modules_of_the_two_groups_share_no_domain():
    owners = defaultdict(set)
    for name, domains in dds_modules().items():
        for domain in domains:
            owners[domain].add(xdist_group(TEST_DIR / f'{name}.py', groups=2))
    assert {domain: groups for domain, groups in owners.items() if len(groups) > 1} == {}


def test_a_module_without_dds_is_a_group_of_its_own():
    assert xdist_group(TEST_DIR / 'test_spectra.py') == 'test_spectra'
    assert xdist_group(TEST_DIR / 'test_window_trace.py', groups=1) == 'dds'
    assert xdist_group(TEST_DIR / 'test_window_trace.py', groups=2) == 'dds-low'
    assert xdist_group(TEST_DIR / 'test_nodes_launch_window_contract.py', groups=2) == 'dds-high'


def imported_modules(path: Path) -> set:
    """Every module an import statement of ``path`` names (a function-level one too)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'))):
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def test_the_no_dds_line_takes_a_module_out(tmp_path):
    text = '"""Examples: ROS_DOMAIN_ID 120, GraphUnderTest."""\n'
    (tmp_path / 'test_named.py').write_text(text, encoding='utf-8')
    (tmp_path / 'test_declared.py').write_text(text + NO_DDS_LINE + '\n', encoding='utf-8')
    (tmp_path / 'test_quoted.py').write_text(text + f'x = {NO_DDS_LINE!r}\n', encoding='utf-8')
    assert dds_domains(tmp_path / 'test_named.py') == {120}
    assert dds_domains(tmp_path / 'test_declared.py') is None
    assert dds_domains(tmp_path / 'test_quoted.py') == {120}      # only a line of its own counts
    assert xdist_group(tmp_path / 'test_declared.py') == 'test_declared'


def test_a_module_declared_without_dds_imports_nothing_that_talks_dds():
    declared = [path for path in sorted(TEST_DIR.glob('test_*.py')) if declares_no_dds(path.read_text('utf-8'))]
    assert TEST_DIR / 'test_domain_ids.py' in declared
    for path in declared:
        talking = {name for name in imported_modules(path)
                   if name.split('.')[0] in ('rclpy',) + DDS_HELPERS or name.startswith('rescue_craft_sim.ros.testing')}
        assert not talking, f'{path.name} declares no DDS but imports {sorted(talking)}'
