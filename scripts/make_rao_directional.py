#!/usr/bin/env python3
"""Make the directional FPSO tables (six-DoF RAOs per heading, and the hull's near-field wave).

What this computes
------------------
The box-barge FPSO of ``make_rao_table.py`` (its hull, meshes, lid, roll tuning and
Capytaine work-arounds are imported from there, not copied), now with all six rigid-body
modes about the CoG and regular waves from every direction:

* ``config/rao/generic_fpso_6dof.rao``: surge, sway, heave, roll, pitch and yaw RAOs at
  the CoG for wave directions mu = 0..180 deg every 15 deg (MODEL.md section 12.3; the
  hull is symmetric about its centreplane, so -mu is the mirror: surge, heave and pitch
  equal, sway, roll and yaw change sign; the reader mirrors);
* ``config/rao/generic_fpso_near_field.tf``: the total free-surface elevation (incident +
  diffracted + radiated by the six motions) and the total water velocity along y at the
  surface, at points beside the side shell at the davit station x_d (default -100 m, aft
  of the CoG), on the launch side y = +(B/2 + d) and the far side y = -(B/2 + d), for
  d = 1, 3, 6, 12 m, over the full circle of directions (section 12.4). Every direction is
  COMPUTED (a further diffraction right-hand side costs little once the influence matrix
  of a frequency is factorised); the mirror symmetry is then a check, printed in the header;
* an .npz of the BEM results beside each run (``--save-coefficients``), so that the
  tuning, the mooring and the tables can be re-done in seconds (``--load-coefficients``).

Wave direction: project mu -> Capytaine beta
--------------------------------------------
Project (MODEL.md 12.1): x forward, y towards the launch side, z up; mu is where the waves
come FROM, relative to the bow, positive towards +y: mu = 0 head seas, 90 beam seas from
the launch side, 180 following seas. A wave from mu travels along -(cos mu, sin mu), and
its elevation relative to the CoG is zeta = a cos(w t + eps + k (x cos mu + y sin mu)).
Capytaine (time factor exp(-i w t)) has the incident wave exp(i k (x cos beta + y sin
beta)), elevation Re(...) = cos(w t - k (x cos beta + y sin beta)): a wave travelling
along (cos beta, sin beta). Hence

    beta = mu - 180 deg     (mu = 0 -> beta = -180 deg, 90 -> -90 deg, 180 -> 0 deg),

which at mu = 90 is the beam table's beta = -pi/2. Capytaine's axes and dofs are the
project's: Roll, Pitch, Yaw are right-hand rotations about +x, +y, +z (roll lifts the +y
side, pitch puts the bow down), so no sign changes; a Capytaine amplitude X means
|X| cos(w t - arg X), so the project's phase lead is alpha = -arg X and the project's
complex transfer function is conj(X).

Mass, restoring and the free-floating modes
-------------------------------------------
Closed-form box hydrostatics about the CoG (C33, C44 as the beam table; C55 = rho g
(B L^3/12 + V (z_B - z_G))); roll radius of gyration and added linear roll damping tuned
exactly as the beam table (tune_roll of make_rao_table.py, on the sway-heave-roll block
at mu = 90); pitch and yaw radii of gyration 0.25 L (a tanker-like ASSUMPTION). A box
has no restoring in surge, sway and yaw: a weak linear mooring spring at the CoG (no
turret coupling) puts their undamped natural periods at MOORING_PERIOD_S (300 s, i.e.
above 100 s, as soft as a deep-water turret mooring), with the added mass of the lowest
BEM frequency. It keeps the long-wave limit a finite, well-posed solve and changes the
wave-frequency response by the factor 1/(1 - (w_n/w)^2) of a spring: +4.6 % at 0.1 rad/s,
+1.1 % at 0.2 rad/s, < 0.2 % above 0.5 rad/s.

Near field
----------
With unit incident amplitude at the CoG, the total elevation at a point P is
eta_inc(P) + eta_diff(P) + sum_j X_j eta_rad,j(P), Capytaine's radiation problems being
per unit displacement; the velocity likewise, at z = 0 (the craft floats at the surface).
Tabulated as re/im of the project's transfer function conj(...) RELATIVE TO THE INCIDENT
WAVE AT THE COG, cos(w t + eps + alpha) convention, as the RAOs. (The reader interpolates
the part relative to the incident wave at the point, which varies slowly: see
rescue_craft_sim/vessel/rao.py.)

Meshes (double symmetry, lid against irregular frequencies), and resolution
--------------------------------------------------------------------------
Up to 1.0 rad/s the beam table's 2 m mesh (x-stretch 4), whose 10.1 m panels along the
ship still give 6 per wavelength in head seas at 1.0 rad/s; above, 1.5 m across with
panels only twice as long along x (3.9 m at most), since oblique and head seas vary
along the ship. A (frequency, direction) counts as resolved when the wavelength spans
PANELS_PER_WAVELENGTH of the largest cross-ship panels and of the largest along-ship
panels projected on the wave direction (lambda >= 6 max(cross, along |cos mu|)); the
header lists, per direction, where that ends. Convergence study: ``--convergence``
(docs/rao.md).

Usage
-----
    python scripts/make_rao_directional.py [--quick] [-v] [--out-dir DIR]
        [--save-coefficients NPZ | --load-coefficients NPZ] [--station-x M]
        [--distances D ...] [--mooring-period-s S]
    python scripts/make_rao_directional.py --convergence [-v]

Capytaine is NOT a dependency of the package (see make_rao_table.py); run this from its own
environment, with ``nice`` on a shared machine.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import logging
import math
import shlex
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

sys.path.insert(0, str(Path(__file__).resolve().parent))
import make_rao_table as beam  # noqa: E402  (exits with a clear message without capytaine)

cpt = beam.cpt
from capytaine.bem.airy_waves import (  # noqa: E402
    airy_waves_free_surface_elevation, airy_waves_velocity, froude_krylov_force)

LOG = logging.getLogger("make_rao_directional")

DOF6: tuple[str, ...] = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
ROTATIONS = (3, 4, 5)                     # indices of the rotational dofs (deg/m in the table)
MIRROR_SIGN = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])   # mu -> -mu: sway, roll, yaw flip
TABLE_HEADINGS_DEG = tuple(float(m) for m in range(0, 181, 15))
COMPUTED_HEADINGS_DEG = tuple(float(m) for m in range(0, 360, 15))
STATION_X_M = -100.0                      # MODEL.md 12.1 default davit station (aft of the CoG)
DISTANCES_M = (1.0, 3.0, 6.0, 12.0)       # from the side shell, MODEL.md 12.4
SIDES = (("launch", 1.0), ("far", -1.0))
MOORING_PERIOD_S = 300.0
PITCH_YAW_GYRATION_L = 0.25               # r_yy = r_zz = 0.25 L (assumption)
OUT_DIR = beam.REPO_ROOT / "config" / "rao"
RAO_NAME = "generic_fpso_6dof.rao"
NEAR_FIELD_NAME = "generic_fpso_near_field.tf"
BEAM_TABLE = OUT_DIR / "generic_fpso_beam_seas.rao"

RAO_HEADER = " ".join(["omega_rad_s", "mu_deg"] + [
    f"{d.lower()}_{q}" for d in DOF6 for q in (
        ("amp_deg_per_m" if d in ("Roll", "Pitch", "Yaw") else "amp_m_per_m"), "phase_deg")])
NEAR_FIELD_HEADER = ("omega_rad_s mu_deg side d_m x_m y_m elevation_re elevation_im "
                     "velocity_y_re_m_s_per_m velocity_y_im_m_s_per_m")


def capytaine_wave_direction(mu_deg: float) -> float:
    """Capytaine's beta (rad, in [-pi, pi)) of a wave coming from the project's mu (deg)."""
    beta = math.radians(mu_deg) - math.pi
    return (beta + math.pi) % (2.0 * math.pi) - math.pi


# --------------------------------------------------------------------------
# Inputs
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class DirectionalSettings:
    """Frequencies, directions, meshes and field points of one run."""

    omegas_rad_s: NDArray[np.float64]
    mesh_bands: tuple[beam.MeshBand, ...]
    headings_deg: tuple[float, ...] = COMPUTED_HEADINGS_DEG
    station_x_m: float = STATION_X_M
    distances_m: tuple[float, ...] = DISTANCES_M
    use_lid: bool = True
    lid_z_m: float = -0.1
    label: str = "full"


#: Above the beam table's 2 m band: 1.5 m across, panels only twice as long along the ship.
HIGH_BAND = beam.MeshBand(omega_max_rad_s=10.0, panel_size_m=1.5, x_stretch=2.0)


def default_directional_settings(quick: bool) -> DirectionalSettings:
    if quick:
        return DirectionalSettings(
            omegas_rad_s=beam.quick_frequency_grid(),
            mesh_bands=(beam.MeshBand(omega_max_rad_s=10.0, panel_size_m=6.0, x_stretch=2.0),),
            label="quick")
    beam_low_band = beam.default_settings(False).mesh_bands[0]   # the beam table's own 2 m mesh
    return DirectionalSettings(omegas_rad_s=beam.default_frequency_grid(),
                               mesh_bands=(beam_low_band, HIGH_BAND))


def field_points(hull: beam.HullParameters, station_x_m: float, distances_m: tuple[float, ...]
                 ) -> tuple[NDArray[np.float64], list[tuple[str, float]]]:
    """Surface points (p, 3) beside the side shell at the station, and their (side, d) labels."""
    points, labels = [], []
    for side, sign in SIDES:
        for d in distances_m:
            points.append((station_x_m, sign * (hull.beam_m / 2.0 + d), 0.0))
            labels.append((side, d))
    return np.array(points), labels


def point_labels(hull: beam.HullParameters, points: NDArray[np.float64]) -> list[tuple[str, float]]:
    """(side, d) of stored field points (the inverse of field_points)."""
    return [("launch" if y > 0 else "far", round(abs(float(y)) - hull.beam_m / 2.0, 9)) for y in points[:, 1]]


# --------------------------------------------------------------------------
# BEM
# --------------------------------------------------------------------------
@dataclass
class DirectionalHydro:
    """BEM results in Capytaine's convention, per metre of incident amplitude at the CoG.

    Matrices are indexed [influenced, radiating]; radiation fields are per unit displacement
    (or rotation) amplitude of each dof; fields are the perturbation (without the incident
    wave), at the surface points ``points``.
    """

    omegas_rad_s: NDArray[np.float64]
    headings_deg: NDArray[np.float64]
    added_mass: NDArray[np.float64]              # (n, 6, 6)
    radiation_damping: NDArray[np.float64]       # (n, 6, 6)
    excitation: NDArray[np.complex128]           # (n, h, 6) FK + diffraction
    points: NDArray[np.float64]                  # (p, 3)
    diffraction_elevation: NDArray[np.complex128]  # (n, h, p)
    diffraction_velocity: NDArray[np.complex128]   # (n, h, p, 3)
    radiation_elevation: NDArray[np.complex128]    # (n, 6, p)
    radiation_velocity: NDArray[np.complex128]     # (n, 6, p, 3)
    panel_size_m: NDArray[np.float64]            # (n,)
    cross_edge_m: NDArray[np.float64]            # (n,) largest panel extent across (y, z)
    along_edge_m: NDArray[np.float64]            # (n,) largest panel extent along x
    g_m_s2: float = 9.81
    mesh_info: list[str] = field(default_factory=list)
    provenance: list[str] = field(default_factory=list)   # the BEM run: command, date, runtime

    def resolved(self) -> NDArray[np.bool_]:
        """(n, h): the wavelength spans PANELS_PER_WAVELENGTH panels across and along the wave."""
        lam = 2.0 * np.pi * self.g_m_s2 / self.omegas_rad_s ** 2
        cos_mu = np.abs(np.cos(np.radians(self.headings_deg)))
        need = beam.PANELS_PER_WAVELENGTH * np.maximum(
            self.cross_edge_m[:, None], self.along_edge_m[:, None] * cos_mu[None, :])
        return lam[:, None] >= need

    def heading_index(self, mu_deg: float) -> int:
        hits = np.flatnonzero(np.isclose(self.headings_deg, mu_deg))
        if hits.size == 0:
            raise KeyError(f"direction {mu_deg:g} deg was not computed")
        return int(hits[0])


def build_body6(hull: beam.HullParameters, band: beam.MeshBand, *, use_lid: bool,
                lid_z_m: float) -> "cpt.FloatingBody":
    """The beam table's box mesh (and lid) with all six rigid-body dofs about the CoG."""
    mesh, lid = beam.build_meshes(hull, band, lid_z_m=lid_z_m if use_lid else None)
    cog = (0.0, 0.0, hull.z_cog_m)
    return cpt.FloatingBody(mesh=mesh, lid_mesh=lid,
                            dofs=cpt.rigid_body_dofs(only=list(DOF6), rotation_center=cog),
                            center_of_mass=cog, name=mesh.name)


def solve_bem6(hull: beam.HullParameters, settings: DirectionalSettings) -> DirectionalHydro:
    """Six radiation problems and one diffraction problem per direction, per frequency."""
    omegas = np.asarray(settings.omegas_rad_s, dtype=float)
    headings = np.asarray(settings.headings_deg, dtype=float)
    points, _ = field_points(hull, settings.station_x_m, settings.distances_m)
    n, h, p = omegas.size, headings.size, points.shape[0]
    out = DirectionalHydro(
        omegas_rad_s=omegas, headings_deg=headings,
        added_mass=np.zeros((n, 6, 6)), radiation_damping=np.zeros((n, 6, 6)),
        excitation=np.zeros((n, h, 6), complex), points=points,
        diffraction_elevation=np.zeros((n, h, p), complex),
        diffraction_velocity=np.zeros((n, h, p, 3), complex),
        radiation_elevation=np.zeros((n, 6, p), complex),
        radiation_velocity=np.zeros((n, 6, p, 3), complex),
        panel_size_m=np.zeros(n), cross_edge_m=np.zeros(n), along_edge_m=np.zeros(n),
        g_m_s2=hull.g_m_s2)
    solver = cpt.BEMSolver(method="indirect")   # the indirect method keeps the sources for the field
    surface_points = points[:, :2]

    ppw = beam.PANELS_PER_WAVELENGTH
    for mesh in beam.band_meshes(omegas, settings.mesh_bands,
                                 lambda band: build_body6(hull, band, use_lid=settings.use_lid,
                                                          lid_z_m=settings.lid_z_m)):
        cross_edge, along_edge = mesh.cross_edge_m, mesh.along_edge_m
        w_beam = math.sqrt(2 * math.pi * hull.g_m_s2 / (ppw * cross_edge))
        w_head = math.sqrt(2 * math.pi * hull.g_m_s2 / (ppw * max(cross_edge, along_edge)))
        msg = (f"{mesh.description}; resolved for omega <= {w_beam:.2f} rad/s in beam seas, "
               f"<= {w_head:.2f} rad/s in head and following seas")
        LOG.info(msg)
        out.mesh_info.append(msg)

        def solve_frequency(i: int, omega: float, body: Any = mesh.body, band: beam.MeshBand = mesh.band,
                            edges: tuple[float, float] = (cross_edge, along_edge)) -> None:
            common = dict(body=body, omega=omega, rho=hull.rho_kg_m3, g=hull.g_m_s2)
            for j, dof in enumerate(DOF6):
                res = solver.solve(cpt.RadiationProblem(radiating_dof=dof, **common),
                                   keep_details=True, _check_wavelength=False)
                for k, infl in enumerate(DOF6):
                    out.added_mass[i, k, j] = res.added_mass[infl]
                    out.radiation_damping[i, k, j] = res.radiation_damping[infl]
                out.radiation_elevation[i, j] = solver.compute_free_surface_elevation(surface_points, res)
                out.radiation_velocity[i, j] = solver.compute_velocity(points, res)
            for m, mu in enumerate(headings):
                dpb = cpt.DiffractionProblem(wave_direction=capytaine_wave_direction(mu), **common)
                dres = solver.solve(dpb, keep_details=True, _check_wavelength=False)
                fk = froude_krylov_force(dpb)
                for k, infl in enumerate(DOF6):
                    out.excitation[i, m, k] = complex(dres.forces[infl]) + complex(fk[infl])
                out.diffraction_elevation[i, m] = solver.compute_free_surface_elevation(surface_points, dres)
                out.diffraction_velocity[i, m] = solver.compute_velocity(points, dres)
            out.panel_size_m[i] = band.panel_size_m
            out.cross_edge_m[i], out.along_edge_m[i] = edges

        out.mesh_info.append(beam.solve_band(mesh, omegas, solve_frequency))
    return out


_NPZ_FIELDS = ("omegas_rad_s", "headings_deg", "added_mass", "radiation_damping", "excitation", "points",
               "diffraction_elevation", "diffraction_velocity", "radiation_elevation", "radiation_velocity",
               "panel_size_m", "cross_edge_m", "along_edge_m")


def save_coefficients(path: Path, hydro: DirectionalHydro) -> None:
    """Store the BEM results (numpy .npz) so that the post-processing can be re-run alone."""
    np.savez_compressed(path, **{f: getattr(hydro, f) for f in _NPZ_FIELDS}, g_m_s2=hydro.g_m_s2,
                        mesh_info=np.array(hydro.mesh_info, dtype=str),
                        provenance=np.array(hydro.provenance, dtype=str))


def load_coefficients(path: Path) -> DirectionalHydro:
    with np.load(path) as data:
        return DirectionalHydro(**{f: data[f] for f in _NPZ_FIELDS}, g_m_s2=float(data["g_m_s2"]),
                                mesh_info=[str(x) for x in data["mesh_info"]]
                                + [f"  (BEM results loaded from {path})"],
                                provenance=[str(x) for x in data["provenance"]] if "provenance" in data else [])


# --------------------------------------------------------------------------
# Mass, restoring, tuning and motions
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class SixDofBody:
    """Mass and restoring about the CoG; all matrices 6 x 6 (surge .. yaw)."""

    mass: NDArray[np.float64]
    hydrostatic: NDArray[np.float64]
    mooring: NDArray[np.float64]
    external_damping: NDArray[np.float64]
    tuning: beam.RollTuning
    pitch_stiffness_nm_rad: float
    gyration_radii_m: tuple[float, float, float]
    mooring_period_s: float


def hydro_block3(hydro: DirectionalHydro) -> beam.HydroCoefficients:
    """The sway-heave-roll block at mu = 90 deg: exactly what the beam table was tuned on."""
    sel = [1, 2, 3]
    m90 = hydro.heading_index(90.0)
    return beam.HydroCoefficients(
        omegas_rad_s=hydro.omegas_rad_s, added_mass=hydro.added_mass[:, sel][:, :, sel],
        radiation_damping=hydro.radiation_damping[:, sel][:, :, sel],
        excitation=hydro.excitation[:, m90, sel], panel_size_m=hydro.panel_size_m,
        min_wavelength_ok_m=beam.PANELS_PER_WAVELENGTH * hydro.cross_edge_m, g_m_s2=hydro.g_m_s2)


def make_body(hull: beam.HullParameters, hydro: DirectionalHydro, mooring_period_s: float,
              targets: beam.TuningTargets | None = None, tuning: beam.RollTuning | None = None) -> SixDofBody:
    """Mass, restoring, mooring and roll damping; the roll tuned as the beam table unless ``tuning`` is given
    (fixed trial values, so that a mesh comparison changes only the mesh)."""
    rigid = beam.RigidBodyData.of_box(hull)
    if tuning is None:
        tuning = beam.tune_roll(hull, rigid, hydro_block3(hydro), targets or beam.TuningTargets())
    m = rigid.mass_kg
    r_xx = tuning.roll_gyration_radius_m
    r_yy = r_zz = PITCH_YAW_GYRATION_L * hull.length_m
    mass = np.diag([m, m, m, m * r_xx ** 2, m * r_yy ** 2, m * r_zz ** 2])
    c55 = hull.rho_kg_m3 * hull.g_m_s2 * (hull.beam_m * hull.length_m ** 3 / 12.0
                                           + rigid.displaced_volume_m3 * (rigid.z_buoyancy_m - hull.z_cog_m))
    hydrostatic = np.diag([0.0, 0.0, rigid.heave_stiffness_n_m, rigid.roll_stiffness_nm_rad, c55, 0.0])
    w_n = 2.0 * math.pi / mooring_period_s
    a0 = hydro.added_mass[0]   # lowest BEM frequency: the nearest to w_n
    mooring = np.zeros((6, 6))
    for j in (0, 1, 5):
        mooring[j, j] = (mass[j, j] + a0[j, j]) * w_n ** 2
    ext = np.zeros((6, 6))
    ext[3, 3] = tuning.roll_damping_ext_nms_rad
    return SixDofBody(mass, hydrostatic, mooring, ext, tuning, float(c55), (r_xx, r_yy, r_zz), mooring_period_s)


def solve_motions6(hydro: DirectionalHydro, body: SixDofBody, *, with_mooring: bool = True
                   ) -> NDArray[np.complex128]:
    """Capytaine motion amplitudes (n, h, 6) per metre of wave amplitude at the CoG."""
    w = hydro.omegas_rad_s[:, None, None]
    stiffness = body.hydrostatic + (body.mooring if with_mooring else 0.0)
    impedance = (-w ** 2 * (body.mass + hydro.added_mass)
                 - 1j * w * (hydro.radiation_damping + body.external_damping) + stiffness)
    # (n, 6, 6) solved against (n, 6, h)
    return np.linalg.solve(impedance, np.swapaxes(hydro.excitation, 1, 2)).swapaxes(1, 2)


def near_field_totals(hydro: DirectionalHydro, motions: NDArray[np.complex128], rho_g: tuple[float, float]
                      ) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Total elevation (n, h, p) and velocity (n, h, p, 3), Capytaine convention."""
    rho, g = rho_g
    n, h = motions.shape[:2]
    elevation = hydro.diffraction_elevation + np.einsum("nhj,njp->nhp", motions, hydro.radiation_elevation)
    velocity = hydro.diffraction_velocity + np.einsum("nhj,njpc->nhpc", motions, hydro.radiation_velocity)
    for i, omega in enumerate(hydro.omegas_rad_s):
        for m, mu in enumerate(hydro.headings_deg):
            pb = cpt.DiffractionProblem(omega=float(omega), wave_direction=capytaine_wave_direction(mu),
                                        rho=rho, g=g)
            elevation[i, m] += airy_waves_free_surface_elevation(hydro.points[:, :2], pb)
            velocity[i, m] += airy_waves_velocity(hydro.points, pb)
    return elevation, velocity


# --------------------------------------------------------------------------
# Tables
# --------------------------------------------------------------------------
def project_rao_amp_phase(motions: NDArray[np.complex128]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(n, h, 6) Capytaine amplitudes -> amplitude (m/m, deg/m) and phase lead (deg, continuous in omega)."""
    amp = np.abs(motions)
    amp[..., ROTATIONS] = np.degrees(amp[..., ROTATIONS])
    phase = -np.degrees(np.unwrap(np.angle(motions), axis=0))
    shift = 360.0 * np.round(phase[:1] / 360.0)   # lowest frequency in (-180, 180]
    return amp, phase - shift


def write_rao6(path: Path, hydro: DirectionalHydro, motions: NDArray[np.complex128], comments: list[str]) -> int:
    amp, phase = project_rao_amp_phase(motions)
    lines = [f"# {c}".rstrip() if c else "#" for c in comments] + [RAO_HEADER]
    rows = 0
    for mu in TABLE_HEADINGS_DEG:
        m = hydro.heading_index(mu)
        for i, w in enumerate(hydro.omegas_rad_s):
            values = [w, mu] + [v for j in range(6) for v in (amp[i, m, j], phase[i, m, j])]
            lines.append(" ".join(f"{v:.6g}" for v in values))
            rows += 1
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return rows


def write_near_field(path: Path, hydro: DirectionalHydro, labels: list[tuple[str, float]],
                     elevation: NDArray[np.complex128], velocity: NDArray[np.complex128],
                     comments: list[str]) -> int:
    """Project transfer functions conj(.) relative to the incident wave at the CoG, re/im."""
    lines = [f"# {c}".rstrip() if c else "#" for c in comments] + [NEAR_FIELD_HEADER]
    rows = 0
    for m, mu in enumerate(hydro.headings_deg):
        for q, (side, d) in enumerate(labels):
            x, y = hydro.points[q, 0], hydro.points[q, 1]
            for i, w in enumerate(hydro.omegas_rad_s):
                e = np.conj(elevation[i, m, q])
                v = np.conj(velocity[i, m, q, 1])
                lines.append(f"{w:.6g} {mu:g} {side} {d:g} {x:g} {y:g} "
                             f"{e.real:.6g} {e.imag:.6g} {v.real:.6g} {v.imag:.6g}")
                rows += 1
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return rows


# --------------------------------------------------------------------------
# Checks
# --------------------------------------------------------------------------
def read_beam_table(path: Path) -> NDArray[np.float64]:
    """The shipped beam table as an array (n, 7): omega, sway amp/phase, heave amp/phase, roll amp/phase."""
    lines = [ln for ln in path.read_text(encoding="utf-8").splitlines() if ln.strip() and not ln.startswith("#")]
    if lines[0].split() != beam.HEADER.split():
        raise RuntimeError(f"{path}: unexpected header")
    return np.array([[float(t) for t in ln.split()] for ln in lines[1:]])


def _wrap(deg: float) -> float:
    return (deg + 180.0) % 360.0 - 180.0


def sanity_checks(hydro: DirectionalHydro, body: SixDofBody, motions: NDArray[np.complex128],
                  elevation: NDArray[np.complex128], velocity: NDArray[np.complex128],
                  labels: list[tuple[str, float]], hull: beam.HullParameters, quick: bool
                  ) -> list[beam.SanityCheck]:
    """Limits and symmetries that pin the signs, directions and the near field (MODEL.md 12.8)."""
    checks: list[beam.SanityCheck] = []
    chk = beam.SanityCheck
    w0 = float(hydro.omegas_rad_s[0])
    k0 = w0 ** 2 / hull.g_m_s2
    amp, phase = project_rao_amp_phase(motions)
    ref = 1.0 / (1.0 - (2 * math.pi / body.mooring_period_s / w0) ** 2)   # the spring's long-wave factor
    for mu in (0.0, 45.0, 90.0, 135.0, 180.0):
        m = hydro.heading_index(mu)
        c, s = math.cos(math.radians(mu)), math.sin(math.radians(mu))
        checks.append(chk(f"heave amplitude at {w0:g} rad/s, mu {mu:g}", amp[0, m, 2], 1.0, 0.03, "m/m"))
        # particle orbit: surge -> cos(mu) e^{+i90}, sway -> sin(mu) e^{+i90}; pitch -> -slope_x, roll -> slope_y
        h = np.conj(motions[0, m])
        checks.append(chk(f"surge / (cos mu e^i90) at {w0:g} rad/s, mu {mu:g}",
                          (h[0] / 1j).real if abs(c) < 1e-9 else (h[0] / (1j * c)).real,
                          ref if abs(c) > 1e-9 else 0.0, 0.10, "-"))
        checks.append(chk(f"sway / (sin mu e^i90) at {w0:g} rad/s, mu {mu:g}",
                          (h[1] / 1j).real if abs(s) < 1e-9 else (h[1] / (1j * s)).real,
                          ref if abs(s) > 1e-9 else 0.0, 0.10, "-"))
        if abs(s) > 0.5:
            checks.append(chk(f"roll / (k sin mu e^i90) at {w0:g} rad/s, mu {mu:g}",
                              (h[3] / (1j * k0 * s)).real, 1.0, 0.10, "-"))
        if abs(c) > 0.5:
            checks.append(chk(f"pitch / (k cos mu e^-i90) at {w0:g} rad/s, mu {mu:g}",
                              (h[4] / (-1j * k0 * c)).real, 1.0, 0.10, "-"))
    # symmetric hull: no sway, roll, yaw in head and following seas; no surge, pitch, yaw in beam seas
    scale = np.abs(motions[:, hydro.heading_index(90.0)]).max(axis=0)   # each dof's beam-sea maximum
    scale[[0, 4, 5]] = np.abs(motions[:, hydro.heading_index(0.0), [0, 4, 5]]).max(axis=0)
    scale[5] = np.abs(motions[..., 5]).max()
    for mu, dofs in ((0.0, (1, 3, 5)), (180.0, (1, 3, 5)), (90.0, (0, 4, 5))):
        m = hydro.heading_index(mu)
        worst = max(float(np.abs(motions[:, m, j]).max() / scale[j]) for j in dofs)
        names = "/".join(DOF6[j].lower() for j in dofs)
        checks.append(chk(f"max |{names}| at mu {mu:g}, relative to each dof's max", worst, 0.0, 1e-3, "-"))
    # the computed mirror directions against mu -> -mu (RAOs and near field)
    worst_rao = worst_field = 0.0
    side_of = {lab: q for q, lab in enumerate(labels)}
    mirror_q = [side_of[("far" if s == "launch" else "launch", d)] for s, d in labels]
    for m, mu in enumerate(hydro.headings_deg):
        mm = int(np.flatnonzero(np.isclose(hydro.headings_deg, (360.0 - mu) % 360.0))[0])
        worst_rao = max(worst_rao, float((np.abs(motions[:, m] - MIRROR_SIGN * motions[:, mm]) / scale).max()))
        worst_field = max(worst_field, float(np.abs(elevation[:, m] - elevation[:, mm][:, mirror_q]).max()),
                          float(np.abs(velocity[:, m, :, 1] + velocity[:, mm][:, mirror_q, 1]).max()
                                / hydro.omegas_rad_s.max()))
    checks.append(chk("mirror mu -> -mu, RAOs: max deviation / dof max", worst_rao, 0.0, 1e-6, "-"))
    checks.append(chk("mirror mu -> -mu, near field: max |dT| (elevation m/m; velocity /omega_max)",
                      worst_field, 0.0, 1e-6, "-"))
    # near-field limits (section 12.4)
    for q, (side, d) in enumerate(labels):
        checks.append(chk(f"|T| at {w0:g} rad/s, {side} side, d {d:g} m, mu 90",
                          abs(elevation[0, hydro.heading_index(90.0), q]), 1.0, 0.05, "m/m"))
    if not quick:
        i_short = int(np.argmin(np.abs(hydro.omegas_rad_s - 1.5)))
        w_s = float(hydro.omegas_rad_s[i_short])
        k_s = w_s ** 2 / hull.g_m_s2
        m90 = hydro.heading_index(90.0)
        q_launch, q_far = side_of[("launch", DISTANCES_M[0])], side_of[("far", DISTANCES_M[0])]
        d1 = DISTANCES_M[0]
        standing = 2.0 * abs(math.cos(k_s * d1))   # full reflection at a wall d1 away
        checks.append(chk(f"|T| at {w_s:g} rad/s, launch side (weather), d {d1:g} m, mu 90 "
                          f"(wall standing wave 2|cos kd| = {standing:.3f})",
                          abs(elevation[i_short, m90, q_launch]), standing, 0.25, "m/m"))
        checks.append(chk(f"|T| at {w_s:g} rad/s, far side (lee), d {d1:g} m, mu 90",
                          abs(elevation[i_short, m90, q_far]), 0.0, 0.25, "m/m"))
    for mu in (0.0, 180.0):
        m = hydro.heading_index(mu)
        dev = float(np.abs(elevation[:, m] - elevation[:, m][:, mirror_q]).max())
        checks.append(chk(f"launch side - far side, max |dT| over omega and d, mu {mu:g}", dev, 0.0, 1e-6, "m/m"))
    return checks


def compare_with_beam_table(hydro: DirectionalHydro, body: SixDofBody) -> list[str]:
    """The 90 deg column (without the mooring, and with it) against the shipped beam table.

    Up to the beam table's first mesh band the BEM problems are the same, so only the mooring and
    the tables' 6 digits differ; above it the mesh differs, so the difference is the mesh's, measured
    against each dof's largest response (the responses there are small).
    """
    table = read_beam_table(BEAM_TABLE)
    same_mesh_max = beam.default_settings(False).mesh_bands[0].omega_max_rad_s
    m90 = hydro.heading_index(90.0)
    rows = [(int(np.flatnonzero(np.isclose(hydro.omegas_rad_s, r[0]))[0]), r) for r in table
            if np.isclose(hydro.omegas_rad_s, r[0]).any()]
    lines = []
    for label, moored in (("without the mooring", False), ("with the mooring", True)):
        x = np.conj(solve_motions6(hydro, body, with_mooring=moored)[:, m90])
        parts = []
        for name, j, col, unit in (("sway", 1, 1, 1.0), ("heave", 2, 3, 1.0), ("roll", 3, 5, math.pi / 180)):
            ref = np.array([r[col] * unit * np.exp(1j * math.radians(r[col + 1])) for _, r in rows])
            got = np.array([x[i, j] for i, _ in rows])
            w = np.array([r[0] for _, r in rows])
            low = w <= same_mesh_max + 1e-9
            rel = np.abs(got - ref) / np.abs(ref)
            above = np.abs(got - ref)[~low].max() / np.abs(ref).max() if (~low).any() else float("nan")
            parts.append(f"{name} {rel[low].max():.2g} (at {w[low][np.argmax(rel[low])]:g} rad/s; "
                         f"{rel[low & (w >= 0.3)].max():.2g} from 0.3 rad/s), above {above:.2g}")
        lines.append(f"90 deg column {label} vs {BEAM_TABLE.name}: max |H - H_beam| / |H_beam| up to "
                     f"{same_mesh_max:g} rad/s (same mesh); above (other mesh), max |H - H_beam| / max |H_beam|:")
        lines.append("  " + "; ".join(parts))
    return lines


# --------------------------------------------------------------------------
# Convergence study
# --------------------------------------------------------------------------
CONVERGENCE_MESHES = (
    ("3 m x2", beam.MeshBand(10.0, 3.0, x_stretch=2.0)),
    ("2 m x4 (used <= 1 rad/s)", beam.MeshBand(10.0, 2.0, x_stretch=4.0)),
    ("2 m x2", beam.MeshBand(10.0, 2.0, x_stretch=2.0)),
    ("1.5 m x2 (used > 1 rad/s)", HIGH_BAND),
    ("1.25 m x1.6", beam.MeshBand(10.0, 1.25, x_stretch=1.6)),
)
CONVERGENCE_OMEGAS = (0.48, 0.8, 1.0, 1.2, 1.6)


def convergence(hull: beam.HullParameters, names: list[str] | None, omegas: tuple[float, ...]) -> None:
    """Print RAOs and near-field |T| on several meshes, at fixed trial mass and damping."""
    trial = beam.RollTuning(15.389, 1.1693e10, 0, 0, 0, 0, 0, 0, 0)   # the beam table's tuning, fixed
    print("mesh | omega | surge0 heave0 pitch0 | sway45 roll45 yaw45 | sway90 heave90 roll90 | "
          "|T| 90: launch d1 far d1 launch d6 far d6 | 45: launch d1 far d1 | 0: d1 | panels | s")
    for name, band in CONVERGENCE_MESHES:
        if names and not any(name.startswith(n) for n in names):
            continue
        settings = DirectionalSettings(omegas_rad_s=np.array(omegas), mesh_bands=(band,),
                                       headings_deg=(0.0, 45.0, 90.0, 315.0, 270.0), label="convergence")
        t0 = time.perf_counter()
        hydro = solve_bem6(hull, settings)
        seconds = time.perf_counter() - t0
        body = make_body(hull, hydro, MOORING_PERIOD_S, tuning=trial)
        x = solve_motions6(hydro, body)
        elev, _ = near_field_totals(hydro, x, (hull.rho_kg_m3, hull.g_m_s2))
        labels = point_labels(hull, hydro.points)
        q = {lab: i for i, lab in enumerate(labels)}
        a = np.abs(x)
        a[..., ROTATIONS] = np.degrees(a[..., ROTATIONS])
        t = np.abs(elev)
        for i, w in enumerate(omegas):
            print(f"{name} | {w:g} | {a[i, 0, 0]:.4f} {a[i, 0, 2]:.4f} {a[i, 0, 4]:.4f} | "
                  f"{a[i, 1, 1]:.4f} {a[i, 1, 3]:.4f} {a[i, 1, 5]:.4f} | {a[i, 2, 1]:.4f} {a[i, 2, 2]:.4f} "
                  f"{a[i, 2, 3]:.4f} | {t[i, 2, q['launch', 1.0]]:.3f} {t[i, 2, q['far', 1.0]]:.3f} "
                  f"{t[i, 2, q['launch', 6.0]]:.3f} {t[i, 2, q['far', 6.0]]:.3f} | "
                  f"{t[i, 1, q['launch', 1.0]]:.3f} {t[i, 1, q['far', 1.0]]:.3f} | {t[i, 0, q['launch', 1.0]]:.3f} | "
                  f"{hydro.mesh_info[0].split(': ')[1].split(',')[0]} | {seconds:.0f}", flush=True)


# --------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------
def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out-dir", type=Path, default=None,
                   help=f"directory of the two tables (default: {OUT_DIR.relative_to(beam.REPO_ROOT)}; "
                        "with --quick: the current directory, names ending in _quick)")
    p.add_argument("--quick", action="store_true", help="coarse mesh and few frequencies (smoke test)")
    p.add_argument("--save-coefficients", type=Path, default=None, metavar="NPZ",
                   help="also store the BEM results in this .npz file")
    p.add_argument("--load-coefficients", type=Path, default=None, metavar="NPZ",
                   help="skip the BEM and re-use results stored by --save-coefficients")
    p.add_argument("--station-x", type=float, default=STATION_X_M, metavar="M",
                   help="davit station along the hull from the CoG, m (default -100: aft)")
    p.add_argument("--distances", type=float, nargs="+", default=list(DISTANCES_M), metavar="D",
                   help="distances of the near-field points from the side shell, m (default 1 3 6 12)")
    p.add_argument("--mooring-period-s", type=float, default=MOORING_PERIOD_S, metavar="S",
                   help="undamped natural period of surge, sway and yaw on the weak mooring (default 300)")
    p.add_argument("--convergence", action="store_true",
                   help="print the mesh-convergence comparison instead of writing tables")
    p.add_argument("--convergence-meshes", nargs="+", default=None, metavar="NAME",
                   help="only the convergence meshes whose name starts with one of these (e.g. '3 m')")
    p.add_argument("--convergence-omegas", type=float, nargs="+", default=list(CONVERGENCE_OMEGAS))
    p.add_argument("-v", "--verbose", action="store_true", help="log every frequency")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    beam.configure_logging(args.verbose)
    hull = beam.HullParameters()
    if args.convergence:
        convergence(hull, args.convergence_meshes, tuple(args.convergence_omegas))
        return 0
    if not (args.mooring_period_s > 100.0 and math.isfinite(args.mooring_period_s)):
        print("--mooring-period-s: must be a number above 100 s (a weak mooring)", file=sys.stderr)
        return 2
    if any(not (d > 0 and math.isfinite(d)) for d in args.distances):
        print("--distances: each distance from the side shell must be a positive number of metres",
              file=sys.stderr)
        return 2
    t_start = time.perf_counter()
    settings = default_directional_settings(args.quick)
    settings = replace(settings, station_x_m=args.station_x, distances_m=tuple(sorted(args.distances)))
    suffix = "_quick" if args.quick else ""
    out_dir = args.out_dir if args.out_dir is not None else (Path(".") if args.quick else OUT_DIR)
    out_dir.mkdir(parents=True, exist_ok=True)
    rao_path = out_dir / RAO_NAME.replace(".rao", f"{suffix}.rao")
    nf_path = out_dir / NEAR_FIELD_NAME.replace(".tf", f"{suffix}.tf")

    command = "python scripts/make_rao_directional.py" + "".join(
        f" {shlex.quote(a)}" for a in (argv if argv is not None else sys.argv[1:]))
    if args.load_coefficients is not None:
        hydro = load_coefficients(args.load_coefficients)
    else:
        hydro = solve_bem6(hull, settings)
        hydro.provenance = [
            f"BEM run: {command}",
            f"  finished {_dt.datetime.now(_dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} after "
            f"{time.perf_counter() - t_start:.0f} s; capytaine {cpt.__version__}, numpy {np.__version__}"]
        if args.save_coefficients is not None:
            save_coefficients(args.save_coefficients, hydro)
    labels = point_labels(hull, hydro.points)
    body = make_body(hull, hydro, args.mooring_period_s)
    motions = solve_motions6(hydro, body)
    elevation, velocity = near_field_totals(hydro, motions, (hull.rho_kg_m3, hull.g_m_s2))
    checks = sanity_checks(hydro, body, motions, elevation, velocity, labels, hull, args.quick)
    beam_lines = [] if args.quick else compare_with_beam_table(hydro, body)
    runtime_s = time.perf_counter() - t_start

    rigid = beam.RigidBodyData.of_box(hull)
    tuning = body.tuning
    resolved = hydro.resolved()
    limits = []
    for m, mu in enumerate(hydro.headings_deg):
        if mu > 180:
            continue
        bad = hydro.omegas_rad_s[~resolved[:, m]]
        limits.append(f"{mu:g}: {bad[0]:g}" if bad.size else f"{mu:g}: none")
    moor = np.diag(body.mooring)
    common = [
        f"Made by: {command}   ({'QUICK SMOKE RUN - not for use' if args.quick else 'full run'})",
        f"Date: {_dt.datetime.now(_dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}; "
        f"capytaine {cpt.__version__}, numpy {np.__version__}; runtime {runtime_s:.0f} s. See docs/rao.md.",
        *hydro.provenance,
        "",
        "Method: Capytaine linear potential-flow BEM (deep water) of a box barge; six radiation problems",
        "about the CoG and one diffraction problem per direction; closed-form hydrostatics and mass; the",
        "beam table's roll tuning; a weak mooring in surge, sway and yaw; 6-DoF equations solved per",
        "frequency and direction.",
        f"Hull (box): L = {hull.length_m:g} m (assumption), B = {hull.beam_m:g} m, T = {hull.draft_m:g} m, "
        f"z_G = {hull.z_cog_m:g} m; rho = {hull.rho_kg_m3:g} kg/m3, g = {hull.g_m_s2:g} m/s2; "
        f"mass {rigid.mass_kg:.6g} kg.",
        f"Radii of gyration about the CoG: r_xx = {tuning.roll_gyration_radius_m:.3f} m (tuned: roll peak "
        f"{tuning.peak_roll_deg_per_m:.4g} deg/m at {tuning.peak_omega_rad_s:.4f} rad/s in beam seas),",
        f"  r_yy = r_zz = {body.gyration_radii_m[1]:g} m = {PITCH_YAW_GYRATION_L:g} L (assumption). "
        f"Added roll damping B44_ext = {tuning.roll_damping_ext_nms_rad:.5g} N m s/rad "
        f"({beam.TuningTargets().roll_damping_ratio:.0%} of critical at the peak).",
        f"Restoring: C33 = {rigid.heave_stiffness_n_m:.5g} N/m, C44 = {rigid.roll_stiffness_nm_rad:.5g} N m/rad, "
        f"C55 = {body.pitch_stiffness_nm_rad:.5g} N m/rad; mooring (weak spring at the CoG, no turret",
        f"  coupling) C11 = {moor[0]:.4g} N/m, C22 = {moor[1]:.4g} N/m, C66 = {moor[5]:.4g} N m/rad: undamped "
        f"natural periods {body.mooring_period_s:g} s in surge, sway and yaw "
        f"(added mass at {hydro.omegas_rad_s[0]:g} rad/s).",
        "Directions: Capytaine beta = mu - 180 deg (mu = where the waves come FROM, from the bow, + towards "
        "the launch side +y).",
        "Mesh (double symmetry, lid at z = -0.1 m against irregular frequencies):",
        *[f"  {s}" for s in hydro.mesh_info],
        "First frequency (rad/s) per direction below the mesh-resolution limit (lambda < "
        f"{beam.PANELS_PER_WAVELENGTH:g} max(cross, along |cos mu|); rows from there on are indicative):",
        "  " + "; ".join(limits),
        "",
        "Sanity checks (long-wave limits, symmetries, near-field limits):",
        *[f"  {c.line()}" for c in checks],
        *[f"  {s}" for s in beam_lines],
        "",
    ]
    rao_comments = [
        "FPSO RAOs in six degrees of freedom per wave direction: generic turret-moored VLCC-size FPSO.",
        *common,
        "Conventions (MODEL.md 1, 12.1): x forward, y towards the launch side, z up; motions at the CoG:",
        "surge, sway, heave along x, y, z; roll, pitch, yaw right-hand about x, y, z (roll lifts the launch",
        "side, pitch puts the bow down). mu_deg = direction the waves come FROM, from the bow, positive",
        "towards the launch side (0 head, 90 beam from the launch side, 180 following). Directions 0..180",
        "only: the hull is symmetric, -mu mirrors (surge, heave, pitch equal; sway, roll, yaw change sign).",
        "Wave at the CoG zeta = a cos(w t + eps); response eta_j = |H_j| a cos(w t + eps + phase_j):",
        "phases are LEADS in degrees (continuous in omega within a direction). Units: omega rad/s;",
        "surge, sway, heave m per m of wave amplitude; roll, pitch, yaw deg per m of wave amplitude.",
        "Rows: blocks per direction, omega increasing. Interpolate on real and imaginary parts.",
    ]
    nf_comments = [
        "FPSO near-field wave transfer functions beside the side shell at the davit station.",
        *common,
        f"Points at the still water surface z = 0, station x = {hydro.points[0, 0]:g} m from the CoG, y = +-(B/2 + d)"
        f" (side 'launch': y > 0, 'far': y < 0), d = " + ", ".join(f"{d:g}" for d in sorted({d for _, d in labels}))
        + " m.",
        "Quantities: total free-surface elevation (incident + diffracted + radiated by the six motions of the",
        "6-DoF table) and total water velocity along +y (outboard) at the surface, per m of incident wave",
        "amplitude, as complex transfer functions T = |T| e^{i alpha} RELATIVE TO THE INCIDENT WAVE AT THE COG",
        "(zeta(P, t) = |T| a cos(w t + eps + alpha), the RAOs' convention): elevation m/m, velocity (m/s)/m.",
        "T includes the incident wave's propagation phase k (x cos mu + y sin mu) from the CoG to the point;",
        "interpolate T exp(-i k (x cos mu + y sin mu)), which varies slowly, and restore that factor.",
        "Incident wave alone: elevation 1, velocity_y -omega sin(mu) (relative to the wave at the point).",
        "All 24 directions 0..345 were computed; the mirror symmetry mu -> -mu is checked above.",
        "Rows: blocks per direction, then per point, omega increasing.",
    ]
    n_rao = write_rao6(rao_path, hydro, motions, rao_comments)
    n_nf = write_near_field(nf_path, hydro, labels, elevation, velocity, nf_comments)
    print(f"wrote {rao_path} ({n_rao} rows) and {nf_path} ({n_nf} rows) in {runtime_s:.0f} s")
    print(f"r_xx = {tuning.roll_gyration_radius_m:.3f} m, B44_ext = {tuning.roll_damping_ext_nms_rad:.5g} N m s/rad, "
          f"roll peak {tuning.peak_roll_deg_per_m:.4g} deg/m at {tuning.peak_omega_rad_s:.4f} rad/s")
    for line in hydro.mesh_info + beam_lines:
        print(line)
    for c in checks:
        print(c.line())
    return 0 if all(c.ok for c in checks) else 1


if __name__ == "__main__":
    sys.exit(main())
