"""The operability polar (MODEL.md §12.7): the workability study over the sea's relative
direction, and what a crew gains by choosing the side or the heading.

The study itself is the workability study (:mod:`rescue_craft_sim.studies.workability`) with
one variant per direction: each sets ``waves.direction_deg`` (and ``waves.spreading_n``), so its
cells are cached, resumed and judged exactly as the beam-sea study's. Everything below the
grid parsing is a pure function of the study's rows (one per variant × design × sea state,
read from ``workability.csv`` or straight from :func:`~rescue_craft_sim.studies.workability.summarise`).

Directions, as in MODEL.md §12.1: where the wind sea comes *from*, relative to the bow,
positive towards the launch side (0 head, 90 beam from the launch side, the v4 case, 180
following, 270 beam from the far side). The davit on the other side sees the same sea at
the mirrored direction ``−μ`` (= ``360 − μ``): the hull is symmetric about its centreplane
(§12.3) and the other side's launch side is this one's far side (§12.7).
"""
from __future__ import annotations

import math
import re
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.settings.config_io import ParameterError

BEAM_FROM_LAUNCH_SIDE_DEG = 90.0
"""The v4 case, every sea the worst: beam from the launch side (MODEL.md §12.1)."""
WEATHERVANE_HALF_SECTOR_DEG = 30.0
"""A turret-moored unit weathervanes: its wind sea within about ±30° of the bow (MODEL.md §12)."""
DEFAULT_DIRECTION_STEP_DEG = 15.0
"""The polar's step, MODEL.md §12.7 ("over 0°–360° every 15°")."""

_TOKEN = re.compile(r'^\s*(-?\d+(?:\.\d*)?)\s*(?:-\s*(-?\d+(?:\.\d*)?)\s*(?:/\s*(\d+(?:\.\d*)?))?)?\s*$')


def normalise_deg(angle_deg: float) -> float:
    """The angle in [0, 360), rounded to 1e-6° so that grid points compare equal."""
    value = round(float(angle_deg) % 360.0, 6)
    return 0.0 if value >= 360.0 else value + 0.0   # + 0.0: no -0.0


def mirror_deg(direction_deg: float) -> float:
    """The same sea seen from the davit on the other side: ``−μ`` (MODEL.md §12.1, §12.3)."""
    return normalise_deg(-direction_deg)


def parse_direction_list(text: str) -> List[float]:
    """'0-345/15', '0,90,180' or '0-90/30,180' → directions in [0, 360), deg, in the order
    given, each once. A range includes both ends when the step reaches them; its step
    defaults to 15° (MODEL.md §12.7). A negative start (``-30-30/15``) wraps through 0."""
    out: List[float] = []
    for part in str(text).split(','):
        if not part.strip():
            continue
        match = _TOKEN.match(part)
        if match is None:
            raise ParameterError(f'--directions: cannot read {part.strip()!r} (a list like 0,90,180 or a '
                                 'range like 0-345/15, degrees)')
        low_text, high_text, step_text = match.groups()
        low = float(low_text)
        if high_text is None:
            values = [low]
        else:
            high = float(high_text)
            step = float(step_text) if step_text is not None else DEFAULT_DIRECTION_STEP_DEG
            if not (step > 0.0 and math.isfinite(step)):
                raise ParameterError(f'--directions: the step of {part.strip()!r} must be > 0')
            if high < low:
                raise ParameterError(f'--directions: range {part.strip()!r} runs backwards')
            count = int(math.floor((high - low) / step + 1e-9)) + 1
            if count > 3600:
                raise ParameterError(f'--directions: {part.strip()!r} gives {count} directions (at most 3600)')
            values = [low + i * step for i in range(count)]
        for value in values:
            direction = normalise_deg(value)
            if direction not in out:
                out.append(direction)
    if not out:
        raise ParameterError('--directions: no direction given')
    return out


def direction_name(direction_deg: float, spreading_n: Optional[float]) -> str:
    """A variant's name: ``dir030`` (long-crested) or ``dir030_n4``."""
    whole = f'{direction_deg:03.0f}' if float(direction_deg).is_integer() else f'{direction_deg:07.3f}'
    return f'dir{whole}' + ('' if spreading_n is None else f'_n{spreading_n:g}')


def direction_label(direction_deg: float, spreading_n: Optional[float]) -> str:
    crest = 'long-crested' if spreading_n is None else f'cos^{spreading_n:g} spreading'
    return f'waves from {direction_deg:g}° ({crest})'


# --------------------------------------------------------------------------- the table

DecisionGrid = Dict[Tuple[str, float, str], str]
"""(design, direction_deg, sea_state key) → decision level."""


def _direction_of(row: Mapping[str, Any]) -> Optional[float]:
    value = row.get('direction_deg')
    return None if value in (None, '') else normalise_deg(float(value))


def decision_grid(rows: Iterable[Mapping[str, Any]]) -> Tuple[DecisionGrid, Dict[str, float]]:
    """The decisions of a directional study's rows, and each sea state's probability (%).

    Rows without a direction (a study without ``--directions``) are left out."""
    grid: DecisionGrid = {}
    probability: Dict[str, float] = {}
    for row in rows:
        direction = _direction_of(row)
        if direction is None:
            continue
        grid[(str(row['design']), direction, str(row['sea_key']))] = str(row['decision'])
        p = row.get('probability_pct')
        if p in (None, ''):
            raise ParameterError(f'sea state {row["sea_key"]} has no probability: the polar needs table sea states')
        probability[str(row['sea_key'])] = float(p)
    return grid, probability


def _directions(grid: DecisionGrid, design: str) -> List[float]:
    return sorted({d for (g, d, _) in grid if g == design})


def _weighted(probability: Mapping[str, float], workable_share: Mapping[str, float]) -> float:
    """Σ P(ss) · share / Σ P(ss), % (share: 0..1 of the conditions in which the launch is GO)."""
    total = sum(probability.values())
    if total <= 0.0:
        raise ParameterError('the sea states studied have no probability')
    return 100.0 * sum(probability[k] * workable_share.get(k, 0.0) for k in probability) / total


def _is_go(grid: DecisionGrid, design: str, direction: float, sea_key: str, workable: Sequence[str]) -> bool:
    key = (design, normalise_deg(direction), sea_key)
    if key not in grid:
        raise ParameterError(f'the study has no {design} cell at {normalise_deg(direction):g}° in {sea_key}: '
                             'study that direction (the mirror and heading rules need it)')
    return grid[key] in workable


def workability_at(grid: DecisionGrid, probability: Mapping[str, float], design: str,
                   choices: Sequence[float], workable: Sequence[str] = (Level.GO,)) -> float:
    """Workability (%) when, in each sea state, the crew may launch at the best of the
    relative directions ``choices`` (one direction: the plain polar point)."""
    share = {k: 1.0 if any(_is_go(grid, design, c, k, workable) for c in choices) else 0.0 for k in probability}
    return _weighted(probability, share)


def sector_workability(grid: DecisionGrid, probability: Mapping[str, float], design: str,
                       centre_deg: float, half_width_deg: float,
                       workable: Sequence[str] = (Level.GO,)) -> Dict[str, Any]:
    """A sea whose direction lies anywhere within ``centre ± half_width`` (a weathervaning
    unit: 0 ± 30°): the workability with every studied direction in the sector equally
    likely (``mean``, an ASSUMPTION: the study has no direction statistics) and at its worst
    direction (``worst``)."""
    inside = [d for d in _directions(grid, design)
              if abs((d - centre_deg + 180.0) % 360.0 - 180.0) <= half_width_deg + 1e-9]
    if not inside:
        raise ParameterError(f'no studied direction within {centre_deg:g} ± {half_width_deg:g}°')
    share = {k: sum(_is_go(grid, design, d, k, workable) for d in inside) / len(inside) for k in probability}
    worst = min(workability_at(grid, probability, design, [d], workable) for d in inside)
    return {'directions_deg': inside, 'mean': _weighted(probability, share), 'worst': worst}


def heading_offsets(grid_step_deg: float, reach_deg: float) -> List[float]:
    """Heading offsets within ±``reach_deg`` on the study's direction step (turning the unit
    by δ moves the relative direction by δ)."""
    if reach_deg <= 0.0:
        return [0.0]
    count = int(math.floor(reach_deg / grid_step_deg + 1e-9))
    return [i * grid_step_deg for i in range(-count, count + 1)]


def _grid_step(directions: Sequence[float]) -> float:
    ordered = list(directions)
    steps = sorted({round((b - a) % 360.0, 6) for a, b in zip(ordered, ordered[1:] + ordered[:1])})
    if len(steps) != 1:
        raise ParameterError('the heading choice needs an even direction grid over the full circle')
    return steps[0] if steps[0] > 0 else 360.0


def polar_summary(rows: Iterable[Mapping[str, Any]], heading_reach_deg: float = 30.0,
                  workable: Sequence[str] = (Level.GO,)) -> Dict[str, Dict[str, Any]]:
    """Per design: the polar (workability % against direction) and the derived figures of
    MODEL.md §12.7, all from the study's decisions:

    - ``polar``: direction → workability % (the sea held at that relative direction);
    - ``side_choice``: direction → workability % with a davit on each side, the crew taking
      the better of μ and its mirror −μ in each sea state;
    - ``heading_choice``: direction → workability % when the unit may turn by up to
      ±``heading_reach_deg`` (offsets on the study's step), the best offset per sea state;
    - ``side_and_heading``: both choices together;
    - ``v4_worst_case``: the polar at 90° (beam from the launch side);
    - ``beam_far_side``: at 270° (the launch side in the lee); ``beam_either_side``: a
      spread-moored unit in beam seas with a davit on each side;
    - ``weathervaning``: the sea within ±30° of the bow (:func:`sector_workability`);
    - ``uniform_mean``, ``uniform_mean_side_choice``: averaged over the studied directions,
      each equally likely (an ASSUMPTION: no direction statistics in the model).
    """
    grid, probability = decision_grid(rows)
    out: Dict[str, Dict[str, Any]] = {}
    for design in dict.fromkeys(g for (g, _, _) in grid):
        directions = _directions(grid, design)
        polar = {d: workability_at(grid, probability, design, [d], workable) for d in directions}
        figures: Dict[str, Any] = {'directions_deg': directions, 'polar': polar}
        mirrored = all(mirror_deg(d) in polar for d in directions)
        if mirrored:
            figures['side_choice'] = {d: workability_at(grid, probability, design, [d, mirror_deg(d)], workable)
                                      for d in directions}
        if len(directions) > 1 and heading_reach_deg > 0.0:
            offsets = heading_offsets(_grid_step(directions), heading_reach_deg)
            figures['heading_reach_deg'] = offsets[-1]
            figures['heading_choice'] = {
                d: workability_at(grid, probability, design, [d + o for o in offsets], workable) for d in directions}
            if mirrored:
                figures['side_and_heading'] = {
                    d: workability_at(grid, probability, design,
                                      [d + o for o in offsets] + [mirror_deg(d + o) for o in offsets], workable)
                    for d in directions}
        if BEAM_FROM_LAUNCH_SIDE_DEG in polar:
            figures['v4_worst_case'] = polar[BEAM_FROM_LAUNCH_SIDE_DEG]
        far = mirror_deg(BEAM_FROM_LAUNCH_SIDE_DEG)
        if far in polar:
            figures['beam_far_side'] = polar[far]
            if BEAM_FROM_LAUNCH_SIDE_DEG in polar:
                figures['beam_either_side'] = workability_at(
                    grid, probability, design, [BEAM_FROM_LAUNCH_SIDE_DEG, far], workable)
        try:
            figures['weathervaning'] = sector_workability(grid, probability, design, 0.0,
                                                          WEATHERVANE_HALF_SECTOR_DEG, workable)
        except ParameterError:
            pass   # no direction near the bow studied: no weathervaning figure
        figures['uniform_mean'] = sum(polar.values()) / len(polar)
        if 'side_choice' in figures:
            figures['uniform_mean_side_choice'] = sum(figures['side_choice'].values()) / len(polar)
        out[design] = figures
    return out


def _pct(value: Optional[float]) -> str:
    return '–' if value is None else f'{value:.1f}'


def polar_markdown(rows: Sequence[Mapping[str, Any]], heading_reach_deg: float = 30.0,
                   command: str = '') -> str:
    """The polar as Markdown: per design, the decisions direction × sea state, the
    workability per direction (held, side choice, heading choice) and the derived figures."""
    summary = polar_summary(rows, heading_reach_deg)
    caution = polar_summary(rows, heading_reach_deg, (Level.GO, Level.CAUTION))
    lines = ['# Operability polar (MODEL.md §12.7)', '']
    if command:
        lines += [f'Made by `{command}`.', '']
    lines += ['Direction μ: where the wind sea comes from, relative to the bow, positive towards the launch '
              'side (0 head, 90 beam from the launch side: the v4 case, 180 following, 270 beam from the far '
              'side). Workability: Σ P(sea state) over the sea states whose decision is GO / Σ P(sea state) '
              'studied, %. Side choice: a davit on each side, the better of μ and −μ in each sea state. '
              f'Heading choice: the unit may turn by up to ±{heading_reach_deg:g}° (on the study\'s step), '
              'the best offset in each sea state.', '']
    for design, figures in summary.items():
        mine = [r for r in rows if r['design'] == design and _direction_of(r) is not None]
        seas = list(dict.fromkeys(str(r['sea_key']) for r in mine))
        grid, _ = decision_grid(mine)
        lines += [f'## {design}', '']
        header = ['μ (deg)'] + [s[2:] if s.startswith('ss') else s for s in seas] + \
            ['workability GO %', 'GO or CAUTION %', 'side choice %', 'heading choice %', 'side and heading %']
        lines += ['Decisions per sea state (columns: sea state), and the workability:', '',
                  '| ' + ' | '.join(header) + ' |', '|' + '|'.join(['---'] * len(header)) + '|']
        for d in figures['directions_deg']:
            cells = [f'{d:g}'] + [grid.get((design, d, s), '–') for s in seas]
            cells += [_pct(figures['polar'][d]), _pct(caution[design]['polar'][d]),
                      _pct(figures.get('side_choice', {}).get(d)), _pct(figures.get('heading_choice', {}).get(d)),
                      _pct(figures.get('side_and_heading', {}).get(d))]
            lines.append('| ' + ' | '.join(cells) + ' |')
        lines += ['', '| figure | workability GO % |', '|---|---|']
        named = [('v4 worst case: beam from the launch side (90°)', figures.get('v4_worst_case')),
                 ('beam from the far side (270°, launch side in the lee)', figures.get('beam_far_side')),
                 ('spread-moored in beam seas, davit on each side (best of 90°/270°)',
                  figures.get('beam_either_side'))]
        vane = figures.get('weathervaning')
        if vane:
            sector = ', '.join(f'{d:g}' for d in vane['directions_deg'])
            named += [(f'weathervaning, sea within ±30° of the bow ({sector}°), each equally likely',
                       vane['mean']),
                      ('weathervaning, at the worst of those directions', vane['worst'])]
        named += [('every studied direction equally likely (ASSUMPTION), side held', figures.get('uniform_mean')),
                  ('every studied direction equally likely, side choice', figures.get('uniform_mean_side_choice'))]
        lines += [f'| {label} | {_pct(value)} |' for label, value in named if value is not None]
        lines.append('')
    return '\n'.join(lines) + '\n'
