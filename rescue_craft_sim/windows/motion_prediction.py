"""Motion-only short-term prediction of the FPSO (MODEL.md §11): autoregressive models.

Each channel (sway, heave, roll at the CoG) gets its own AR(p) model, fitted by least
squares to the measured history resampled to ``step_s``; the order minimises Akaike's
criterion (AIC) over ``1..max_order``. The mean forecast is the AR recursion with zero
innovations; an ensemble member adds innovations of the fitted variance, so the spread
grows with the lead exactly as the model says.

The horizon is estimated honestly, on data the fit has not seen: the models are fitted
to the first ``train_fraction`` of the history, forecasts are made from every origin of
the rest, and the horizon of a channel is the longest lead up to which the correlation
between forecast and truth stays at or above ``min_correlation``. (The roll, a narrow-band
resonance, predicts furthest.) The final models are then refitted on the whole history.

Limitations: the channels are modelled independently (their coherence through the waves
is lost beyond the horizon); the wave at the craft cannot be forecast from the motion, so
with this source the splash zone stays statistical.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from rescue_craft_sim.settings.config_io import load_settings, integer, num
from rescue_craft_sim.vessel.fpso_motion import RigidMotion, smooth_ramp

CHANNELS = ('sway', 'heave', 'roll')


@dataclass(frozen=True)
class MotionPredictionSettings:
    """AR predictor settings (config/motion_prediction.yaml)."""

    step_s: float = num(0.5, 's', 'assumption: 26 samples per 13 s roll period', lo=0.01)
    max_order: int = integer(40, 'assumption: 20 s of memory at 0.5 s', lo=1, hi=400)
    history_s: float = num(600.0, 's', 'assumption: 10 min of motion', lo=10.0)
    train_fraction: float = num(0.7, '-', 'held-out share for the horizon: 30 %', lo=0.3, hi=0.95)
    min_correlation: float = num(0.8, '-', 'assumption: horizon where corr(forecast, truth) < 0.8',
                                 lo=0.0, hi=1.0)
    max_lead_s: float = num(120.0, 's', 'longest lead examined', lo=1.0)


def load_motion_prediction_settings(path: Optional[Path | str] = None,
                                    overrides: Optional[Dict[str, Any]] = None) -> MotionPredictionSettings:
    return load_settings(MotionPredictionSettings, 'motion_prediction.yaml', path, overrides)


@dataclass(frozen=True)
class ArModel:
    """``x_t - μ = Σ_i φ_i (x_{t-i} - μ) + e_t``, ``e ~ N(0, σ²)``, at ``step_s``."""

    coefficients: np.ndarray
    mean: float
    innovation_std: float
    step_s: float
    aic: float

    @property
    def order(self) -> int:
        return int(self.coefficients.size)

    def forecast(self, past: np.ndarray, n_steps: int,
                 innovations: Optional[np.ndarray] = None) -> np.ndarray:
        """``n_steps`` values after ``past`` (oldest first; at least ``order`` values).
        ``innovations`` (n_steps,) in units of σ adds noise (a member), None the mean."""
        p = self.order
        buffer = np.empty(p + n_steps)
        buffer[:p] = np.asarray(past, dtype=float)[-p:] - self.mean
        reversed_phi = self.coefficients[::-1]
        for i in range(n_steps):
            value = float(buffer[i:i + p] @ reversed_phi)
            if innovations is not None:
                value += self.innovation_std * innovations[i]
            buffer[p + i] = value
        return buffer[p:] + self.mean


def _lagged(x: np.ndarray, order: int) -> Tuple[np.ndarray, np.ndarray]:
    rows = x.size - order
    lags = np.stack([x[order - i - 1:order - i - 1 + rows] for i in range(order)], axis=1)
    return lags, x[order:]


def fit_ar(x: np.ndarray, step_s: float, max_order: int) -> ArModel:
    """The AIC-best AR model of ``x`` (least squares on a common sample for every order)."""
    x = np.asarray(x, dtype=float)
    mean = float(np.mean(x))
    centred = x - mean
    max_order = min(max_order, max(1, centred.size // 4))
    lags, target = _lagged(centred, max_order)   # same rows for every order: AICs comparable
    n = target.size
    best = None
    for order in range(1, max_order + 1):
        phi, *_ = np.linalg.lstsq(lags[:, :order], target, rcond=None)
        residual = target - lags[:, :order] @ phi
        sigma2 = max(float(residual @ residual) / n, 1e-300)
        aic = n * math.log(sigma2) + 2.0 * order
        if best is None or aic < best.aic:
            best = ArModel(phi, mean, math.sqrt(sigma2), step_s, aic)
    assert best is not None, 'max_order >= 1, so at least one order was fitted'
    return best


def resample(motion_time_s: np.ndarray, values: np.ndarray, step_s: float, end_s: float,
             duration_s: float) -> Tuple[np.ndarray, np.ndarray]:
    """Samples of ``values`` at ``end_s - k·step_s`` over ``duration_s`` (oldest first),
    linear interpolation (the FPSO record is sampled far finer than ``step_s``)."""
    n = int(math.floor(min(duration_s, end_s - motion_time_s[0]) / step_s + 1e-9)) + 1
    t = end_s - step_s * np.arange(n)[::-1]
    return t, np.interp(t, motion_time_s, values)


def forecast_many(model: ArModel, series: np.ndarray, origins: np.ndarray, n_steps: int) -> np.ndarray:
    """Mean forecasts (len(origins), n_steps) of ``series`` from each origin index (the
    forecast of origin o starts after ``series[o - 1]``), all origins at once."""
    p = model.order
    buffer = np.empty((origins.size, p + n_steps))
    centred = series - model.mean
    for i in range(p):
        buffer[:, i] = centred[origins - p + i]
    reversed_phi = model.coefficients[::-1]
    for i in range(n_steps):
        buffer[:, p + i] = buffer[:, i:i + p] @ reversed_phi
    return buffer[:, p:] + model.mean


def lead_skill(model: ArModel, series: np.ndarray, first_origin: int, max_steps: int) -> Dict[str, np.ndarray]:
    """Correlation and normalised RMS error of forecasts against ``series`` per lead, from
    every origin ``>= first_origin`` that leaves ``max_steps`` of truth."""
    origins = np.arange(max(first_origin, model.order), series.size - max_steps + 1)
    if origins.size < 3:
        return {'lead_s': np.zeros(0), 'correlation': np.zeros(0), 'nrmse': np.zeros(0)}
    f = forecast_many(model, series, origins, max_steps)
    tr = np.stack([series[o:o + max_steps] for o in origins])
    std = float(np.std(series)) or 1.0
    corr = np.array([np.corrcoef(f[:, j], tr[:, j])[0, 1] if np.std(f[:, j]) > 0 else 0.0
                     for j in range(max_steps)])
    nrmse = np.sqrt(np.mean((f - tr) ** 2, axis=0)) / std
    return {'lead_s': model.step_s * np.arange(1, max_steps + 1), 'correlation': corr, 'nrmse': nrmse}


def horizon_from_skill(skill: Dict[str, np.ndarray], min_correlation: float) -> float:
    """The longest lead before the correlation first drops below ``min_correlation``."""
    below = np.flatnonzero(~(skill['correlation'] >= min_correlation))
    if skill['lead_s'].size == 0:
        return 0.0
    if below.size == 0:
        return float(skill['lead_s'][-1])
    return float(skill['lead_s'][below[0] - 1]) if below[0] > 0 else 0.0


@dataclass(frozen=True)
class MotionForecaster:
    """Fitted AR models of the three channels, their held-out horizons and the history."""

    models: Dict[str, ArModel]
    horizons_s: Dict[str, float]
    skill: Dict[str, Dict[str, np.ndarray]]
    time_s: np.ndarray                 # the resampled history's times (oldest first)
    history: np.ndarray                # (3, n) resampled history
    settings: MotionPredictionSettings

    @property
    def now_s(self) -> float:
        return float(self.time_s[-1])

    @property
    def horizon_s(self) -> float:
        """The shortest channel horizon (what the window search trusts)."""
        return min(self.horizons_s.values())

    def forecast(self, n_steps: int, rng: Optional[np.random.Generator] = None) -> np.ndarray:
        """(3, n_steps) values at now + k·step (k = 1..n): the mean, or one member with ``rng``."""
        out = np.empty((3, n_steps))
        for j, name in enumerate(CHANNELS):
            noise = None if rng is None else rng.standard_normal(n_steps)
            out[j] = self.models[name].forecast(self.history[j], n_steps, noise)
        return out


def fit_motion_forecaster(motion: RigidMotion, now_s: Optional[float] = None,
                          settings: Optional[MotionPredictionSettings] = None) -> MotionForecaster:
    """Fit the channels of the measured ``motion`` up to ``now_s`` (default its end)."""
    settings = settings or MotionPredictionSettings()
    end = float(motion.time_s[-1]) if now_s is None else float(now_s)
    if not np.all(np.isfinite(motion.displacement)):
        raise ValueError('motion prediction: the measured history holds non-finite values')
    models, horizons, skill, rows = {}, {}, {}, []
    t = None
    max_steps = int(round(settings.max_lead_s / settings.step_s))
    for j, name in enumerate(CHANNELS):
        t, x = resample(motion.time_s, motion.displacement[j], settings.step_s, end, settings.history_s)
        if x.size < 4 * settings.max_order // 2 + max_steps // 4:
            raise ValueError(f'motion prediction: {x.size} samples of history are too few')
        split = int(settings.train_fraction * x.size)
        trial = fit_ar(x[:split], settings.step_s, settings.max_order)
        steps = min(max_steps, max(1, (x.size - split) // 2))
        skill[name] = lead_skill(trial, x, split, steps)
        horizons[name] = horizon_from_skill(skill[name], settings.min_correlation)
        models[name] = fit_ar(x, settings.step_s, settings.max_order)
        rows.append(x)
    assert t is not None, 'CHANNELS is not empty'
    return MotionForecaster(models, horizons, skill, t, np.array(rows), settings)


def forecast_skill(forecaster: MotionForecaster) -> List[Dict[str, Any]]:
    """Per channel: order, innovation std, horizon (for reports)."""
    return [{'channel': name, 'order': forecaster.models[name].order,
             'innovation_std': forecaster.models[name].innovation_std,
             'horizon_s': forecaster.horizons_s[name]} for name in CHANNELS]


def blend_weight(tau_s: np.ndarray, horizon_s: float, blend_s: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Weight of the forecast against statistics, 1 up to the horizon then a smooth taper
    (10x³-15x⁴+6x⁵ reversed) to 0 over ``blend_s``; returns (w, dw/dt, d²w/dt²)."""
    r, dr, ddr = smooth_ramp(np.asarray(tau_s, dtype=float) - horizon_s, blend_s)
    return 1.0 - r, -dr, -ddr


def blended_motion(time_s: np.ndarray, forecast_t_s: np.ndarray, forecast: np.ndarray,
                   statistical: RigidMotion, now_s: float, horizon_s: float,
                   blend_s: float = 10.0) -> RigidMotion:
    """A motion record on ``time_s`` that follows the forecast samples (``forecast_t_s``,
    (3, n), history included) up to the horizon and the statistical motion after it, with
    exact derivatives of the blend (forecast derivatives from a cubic spline)."""
    # lazy: scipy.interpolate (~0.8 s of import) only for a motion-source forecast
    from scipy.interpolate import CubicSpline
    spline = CubicSpline(forecast_t_s, forecast, axis=1)
    a = spline(time_s)
    da, dda = spline(time_s, 1), spline(time_s, 2)
    w, dw, ddw = blend_weight(time_s - now_s, horizon_s, blend_s)
    s, ds, dds = statistical.displacement, statistical.velocity, statistical.acceleration
    disp = w * a + (1.0 - w) * s
    vel = dw * (a - s) + w * da + (1.0 - w) * ds
    acc = ddw * (a - s) + 2.0 * dw * (da - ds) + w * dda + (1.0 - w) * dds
    return RigidMotion(np.asarray(time_s, dtype=float), disp, vel, acc)
