"""Shared fixtures. Keep this file small: put helpers that only one test file needs there."""
from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
import pytest

from domain_ids import xdist_group

REPO_ROOT = Path(__file__).resolve().parent.parent
VENV_BIN = Path(sys.executable).parent  # the interpreter running pytest is the venv's

# A warm worker the user left running must not serve the commands the tests start: they test
# the command's own process (test/test_warm_worker.py turns it on where it is the subject).
os.environ['RESCUE_CRAFT_SIM_WORKER'] = 'off'


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Each test's xdist group: its module's, or one of the two DDS groups (test/domain_ids.py)."""
    for item in items:
        item.add_marker(pytest.mark.xdist_group(xdist_group(Path(item.path))))


RAO_HEADER = ('omega_rad_s', 'sway_amp_m_per_m', 'sway_phase_deg', 'heave_amp_m_per_m',
              'heave_phase_deg', 'roll_amp_deg_per_m', 'roll_phase_deg')


@pytest.fixture
def repo_root() -> Path:
    return REPO_ROOT


@pytest.fixture
def venv_bin() -> Path:
    """The venv's bin/ (console scripts such as ``rescue-craft-sim`` and ``colcon``)."""
    return VENV_BIN


@pytest.fixture
def write_rao(tmp_path: Path) -> Callable[..., Path]:
    """``write_rao(rows, header=RAO_HEADER, name='t.rao')`` writes a small RAO table file.

    ``rows`` are sequences of numbers or of raw strings (to plant malformed tokens); the
    file starts with two comment lines, so the header is line 3 and row k is line 3 + k.
    """
    def write(rows: Sequence[Sequence], header: Sequence[str] = RAO_HEADER,
              name: str = 't.rao') -> Path:
        lines = ['# synthetic RAO table written by a test', '# (units in the column names)',
                 ' '.join(header)]
        lines += [' '.join(str(value) for value in row) for row in rows]
        path = tmp_path / name
        path.write_text('\n'.join(lines) + '\n', encoding='utf-8')
        return path
    return write


def _mean_phasor_magnitude(omega_rad_s: np.ndarray, n_samples: int, step_s: float) -> np.ndarray:
    """``|mean_k exp(i Ω t_k)|`` over n uniform samples (the discrete Dirichlet kernel)."""
    half = 0.5 * np.asarray(omega_rad_s) * step_s
    denominator = n_samples * np.sin(half)
    with np.errstate(divide='ignore', invalid='ignore'):
        ratio = np.abs(np.sin(n_samples * half) / denominator)
    return np.where(np.abs(denominator) < 1e-12 * n_samples, 1.0, ratio)


def variance_sampling(amplitude_m: np.ndarray, omega_rad_s: np.ndarray,
                      time_s: np.ndarray) -> tuple:
    """Mean and standard deviation of the sample variance (``np.var``) of
    ``ζ(t) = Σ a_i cos(ω_i t + ε_i)`` over uniform samples ``time_s``, the phases ε_i being
    independent and uniform, the amplitudes and frequencies fixed (a random-phase realisation).

    Derivation: ``ζ² = Σ_i a_i²/2 (1 + cos 2θ_i) + Σ_{i<j} a_i a_j [cos(θ_i-θ_j) + cos(θ_i+θ_j)]``,
    ``θ_i = ω_i t + ε_i``. The record average of ``cos(Ω t + φ)`` with φ uniform has mean 0 and
    variance ``|M(Ω)|²/2``, ``M(Ω) = mean_k exp(iΩ t_k)``, and distinct phase combinations are
    uncorrelated, so

        Var = Σ_i (a_i²/2)² |M(2ω_i)|²/2 + Σ_{i<j} (a_i a_j)² (|M(ω_i-ω_j)|² + |M(ω_i+ω_j)|²)/2,

    and removing the record mean lowers the expectation by ``Σ a_i²/2 |M(ω_i)|²``.
    The record length enters through M (pairs closer than ~2π/T in frequency beat within
    the record), the number of components through the number of pairs.
    """
    a = np.asarray(amplitude_m, dtype=float)
    omega = np.asarray(omega_rad_s, dtype=float)
    t = np.asarray(time_s, dtype=float)
    n, step = t.size, (t[-1] - t[0]) / (t.size - 1)
    energy = 0.5 * a**2
    mean = float(np.sum(energy * (1.0 - _mean_phasor_magnitude(omega, n, step) ** 2)))
    upper = np.triu_indices(omega.size, 1)
    diff = (omega[:, None] - omega[None, :])[upper]
    total = (omega[:, None] + omega[None, :])[upper]
    pair_weight = np.outer(a**2, a**2)[upper]
    variance = np.sum(energy**2 * _mean_phasor_magnitude(2.0 * omega, n, step) ** 2 / 2.0) \
        + np.sum(pair_weight * (_mean_phasor_magnitude(diff, n, step) ** 2
                                + _mean_phasor_magnitude(total, n, step) ** 2) / 2.0)
    return mean, float(np.sqrt(variance))


@pytest.fixture
def sample_variance_stats() -> Callable[[np.ndarray, np.ndarray, np.ndarray], tuple]:
    """The :func:`variance_sampling` helper, as a fixture (mean, std of ``np.var`` of a record)."""
    return variance_sampling


SAMPLING_SIGMAS = 4.0
"""Tolerance, in standard deviations of the sampling error, of the statistical checks.
The seeds are fixed, so a test either always passes or always fails; 4 σ keeps a correct
implementation well clear of the edge while a wrong factor (e.g. a missing √2) fails."""


@pytest.fixture
def sampling_sigmas() -> float:
    return SAMPLING_SIGMAS

