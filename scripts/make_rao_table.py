#!/usr/bin/env python3
"""Make the default FPSO RAO table (beam seas) with the Capytaine panel method.

What this computes
------------------
A generic turret-moored VLCC-size FPSO in beam seas, modelled as a rectangular
box barge (length 300 m -- an assumption --, beam 58 m, draft 20 m, centre of
gravity 5 m below the still waterline). Capytaine 3.x (linear potential flow,
boundary-element method, deep water) gives, for the sway, heave and roll
degrees of freedom about the CoG:

* the added mass and radiation damping matrices,
* the excitation force (Froude-Krylov + diffraction) of a regular beam wave,

with the double reflection symmetry of the box and an internal lid for the
removal of irregular frequencies. Hydrostatics and the rigid-body mass matrix
are computed in closed form for the box (the body is freely floating at its
displacement, mass = rho * V). A linear roll damping (the viscous / bilge-keel
part that potential flow misses) is added, and the 3-DoF equations

    [-w^2 (M + A(w)) - i w (B(w) + B_ext) + C] X(w) = F(w)

are solved per frequency (sway and roll are coupled; heave is decoupled for
this port-starboard symmetric hull).

Tuning (all post-processing: the BEM coefficients do not depend on it):

* the roll radius of gyration about the CoG, r_xx, is tuned so that the roll
  RAO peaks at 0.48 rad/s (natural roll period about 13 s, MODEL.md section 3);
* the added linear roll damping B_ext is chosen so that the total roll damping
  (radiation + added) is 10 % of critical at 0.48 rad/s, with critical damping
  2 sqrt((I44 + A44(w)) C44), all about the CoG.

Conventions (MODEL.md section 1)
--------------------------------
Project frame: y horizontal, positive outboard (launch side), z up, still water
at z = 0; x along the ship so that (x, y, z) is right-handed. Waves travel
towards -y. Roll is positive when the +y side goes up (right-hand rotation
about +x). The wave at the CoG (y = 0) is zeta(0, t) = a cos(w t + eps) and
the response is eta_j(t) = |H_j| a cos(w t + eps + alpha_j): the tabulated
phases are leads on the wave elevation at the CoG.

Capytaine uses complex amplitudes with the time factor exp(-i w t) and an
incident wave exp(i k (x cos beta + y sin beta)) of unit real amplitude at the
origin. beta = -pi/2 is a wave travelling towards -y, whose elevation is
Re(exp(-i k y) exp(-i w t)) = cos(w t + k y), i.e. exactly the project's wave
with eps = 0. A Capytaine motion amplitude X means |X| cos(w t - arg X), so
alpha = -arg(X). Capytaine's y and roll axes coincide with the project's.

Output format
-------------
Plain UTF-8 text: '#' comment lines (provenance), then the header line

    omega_rad_s sway_amp_m_per_m sway_phase_deg heave_amp_m_per_m
    heave_phase_deg roll_amp_deg_per_m roll_phase_deg

(on one line) and one row per frequency, omega strictly increasing.

Mesh and numerics (details and the convergence study in docs/rao.md)
--------------------------------------------------------------------
Only a quarter of the wetted box is panelled (Capytaine exploits the x = 0 and
y = 0 reflection symmetries). Panels are graded towards the bilge edges, the
waterline and the ends, and are longer along the ship than across it, since in
beam seas the flow varies mainly across the ship. Two meshes are used: 2 m
cross-ship panels up to 1 rad/s and 1.25 m above. A frequency counts as
resolved when the wavelength spans PANELS_PER_WAVELENGTH of the largest
cross-ship panels; the (tiny) responses above that limit are written but
flagged in the header as indicative. The script also works around a
Capytaine 3.0.0 memory leak (see _release_capytaine_matrix_cache).

Usage
-----
    python scripts/make_rao_table.py [--out PATH] [--quick] [-v]
        [--save-coefficients NPZ | --load-coefficients NPZ] [--no-lid]

Capytaine is NOT a dependency of the package; run this script from its own
environment, e.g.::

    python3 -m venv /tmp/capy-venv
    /tmp/capy-venv/bin/pip install capytaine numpy scipy
    /tmp/capy-venv/bin/python scripts/make_rao_table.py

``--quick`` runs a coarse mesh and few frequencies (a smoke test of a few
seconds); the numbers it writes are not the shipped table. The full run takes
about 11 minutes on 2 free cores (24 minutes when they are shared).
``--load-coefficients`` re-does only the tuning and the motion solve from BEM
results stored by ``--save-coefficients`` (seconds).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import logging
import math
import shlex
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq, minimize_scalar

try:
    import capytaine as cpt
    from capytaine.bem.airy_waves import froude_krylov_force
except ImportError as _exc:  # pragma: no cover - environment message
    sys.exit(
        "make_rao_table.py needs capytaine (>= 3.0), which is not a dependency of the "
        "package. Install it in a separate venv, e.g.\n"
        "  python3 -m venv /tmp/capy-venv && /tmp/capy-venv/bin/pip install capytaine numpy scipy\n"
        f"(import error: {_exc})"
    )

LOG = logging.getLogger("make_rao_table")

DOF_NAMES: tuple[str, str, str] = ("Sway", "Heave", "Roll")
#: Resolution criterion: a wavelength must span this many of the largest cross-ship panels.
PANELS_PER_WAVELENGTH: float = 6.0
#: Capytaine wave direction of a wave travelling towards -y (from the launch side).
WAVE_DIRECTION_RAD: float = -math.pi / 2
REPO_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_OUT = REPO_ROOT / "config" / "rao" / "generic_fpso_beam_seas.rao"
HEADER = ("omega_rad_s sway_amp_m_per_m sway_phase_deg heave_amp_m_per_m "
          "heave_phase_deg roll_amp_deg_per_m roll_phase_deg")


# --------------------------------------------------------------------------
# Inputs
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class HullParameters:
    """Box-barge FPSO hull and environment (SI units)."""

    length_m: float = 300.0       # assumption (VLCC-size FPSO, ~300-330 m)
    beam_m: float = 58.0          # MODEL.md section 3
    draft_m: float = 20.0         # MODEL.md section 3
    z_cog_m: float = -5.0         # CoG 5 m below the still waterline
    rho_kg_m3: float = 1025.0     # sea water (MODEL.md section 4)
    g_m_s2: float = 9.81          # MODEL.md section 1


@dataclass(frozen=True)
class TuningTargets:
    """What the roll response is tuned to."""

    roll_peak_omega_rad_s: float = 0.48      # MODEL.md section 3
    roll_damping_ratio: float = 0.10         # total roll damping / critical, at the peak
    gyration_search_range_beam: tuple[float, float] = (0.25, 0.50)  # r_xx / B bracket


@dataclass(frozen=True)
class MeshBand:
    """One BEM mesh used for all frequencies up to ``omega_max_rad_s``."""

    omega_max_rad_s: float
    panel_size_m: float       # mean panel edge across the ship (y and z), before grading
    x_stretch: float = 1.0    # panel length along the ship / panel_size_m
    grading: float = 0.5      # 0 uniform, 1 cosine clustering to edges and waterline


@dataclass(frozen=True)
class RunSettings:
    """Frequencies and meshes of one run."""

    omegas_rad_s: NDArray[np.float64]
    mesh_bands: tuple[MeshBand, ...]
    use_lid: bool = True
    lid_z_m: float = -0.1     # lid just below the free surface (see docs/rao.md)
    bem_method: str = "indirect"   # Capytaine boundary integral equation: "direct" or "indirect"
    label: str = "full"


def default_frequency_grid() -> NDArray[np.float64]:
    """0.10 to 3.20 rad/s, 0.01 rad/s steps between 0.40 and 0.60 (roll and heave peaks)."""
    parts = [
        np.arange(0.10, 0.40 - 1e-9, 0.02),   # 0.10 .. 0.38
        np.arange(0.40, 0.60 + 1e-9, 0.01),   # 0.40 .. 0.60 (roll peak 0.48)
        np.arange(0.62, 1.00 + 1e-9, 0.02),   # 0.62 .. 1.00 (first irregular freq ~0.82)
        np.arange(1.05, 1.60 + 1e-9, 0.05),   # 1.05 .. 1.60
        np.arange(1.70, 3.20 + 1e-9, 0.10),   # 1.70 .. 3.20 (tiny responses)
    ]
    return np.round(np.concatenate(parts), 4)


def quick_frequency_grid() -> NDArray[np.float64]:
    """A smoke-test grid that still brackets the roll peak."""
    return np.round(np.concatenate([
        [0.10, 0.25], np.arange(0.40, 0.60 + 1e-9, 0.02), [0.80, 1.20, 2.00, 3.20]]), 4)


def default_settings(quick: bool) -> RunSettings:
    if quick:
        return RunSettings(omegas_rad_s=quick_frequency_grid(),
                           mesh_bands=(MeshBand(omega_max_rad_s=10.0, panel_size_m=6.0, x_stretch=2.0),),
                           label="quick")
    # Mesh sizes from a convergence study (docs/rao.md): the roll RAO at 0.48 rad/s moves by
    # 0.3 % from 2 m to 1.5 m panels; above 1 rad/s a finer cross-section is needed.
    return RunSettings(
        omegas_rad_s=default_frequency_grid(),
        mesh_bands=(
            MeshBand(omega_max_rad_s=1.0, panel_size_m=2.0, x_stretch=4.0),
            MeshBand(omega_max_rad_s=10.0, panel_size_m=1.25, x_stretch=5.0),
        ),
        label="full",
    )


# --------------------------------------------------------------------------
# Hydrostatics and mass (closed form for a box)
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class RigidBodyData:
    """Closed-form hydrostatics and mass of the freely floating box, about the CoG."""

    displaced_volume_m3: float
    mass_kg: float
    waterplane_area_m2: float
    z_buoyancy_m: float
    metacentric_radius_m: float       # BM = I_wp / V
    metacentric_height_m: float       # GM = z_B + BM - z_G
    heave_stiffness_n_m: float        # C33 = rho g A_wp
    roll_stiffness_nm_rad: float      # C44 = rho g V GM (about the CoG)

    @staticmethod
    def of_box(hull: HullParameters) -> "RigidBodyData":
        volume = hull.length_m * hull.beam_m * hull.draft_m
        area = hull.length_m * hull.beam_m
        inertia_wp = hull.length_m * hull.beam_m ** 3 / 12.0
        z_b = -hull.draft_m / 2.0
        bm = inertia_wp / volume
        gm = z_b + bm - hull.z_cog_m
        return RigidBodyData(
            displaced_volume_m3=volume,
            mass_kg=hull.rho_kg_m3 * volume,
            waterplane_area_m2=area,
            z_buoyancy_m=z_b,
            metacentric_radius_m=bm,
            metacentric_height_m=gm,
            heave_stiffness_n_m=hull.rho_kg_m3 * hull.g_m_s2 * area,
            roll_stiffness_nm_rad=hull.rho_kg_m3 * hull.g_m_s2 * volume * gm,
        )

    def stiffness_matrix(self) -> NDArray[np.float64]:
        """3x3 hydrostatic stiffness (sway, heave, roll), freely floating (no mooring)."""
        return np.diag([0.0, self.heave_stiffness_n_m, self.roll_stiffness_nm_rad])

    def mass_matrix(self, roll_gyration_radius_m: float) -> NDArray[np.float64]:
        """3x3 rigid-body mass matrix about the CoG (no sway-roll coupling there)."""
        m = self.mass_kg
        return np.diag([m, m, m * roll_gyration_radius_m ** 2])


# --------------------------------------------------------------------------
# BEM
# --------------------------------------------------------------------------
def _graded_nodes(n_panels: int, grading: float, *, cluster_both_ends: bool) -> NDArray[np.float64]:
    """Node parameters in [0, 1]: a blend of uniform and cosine spacing.

    ``grading`` = 0 is uniform; 1 is full cosine spacing. Panels are clustered
    at 0 (and at 1 if ``cluster_both_ends``): towards the bilge edges, the
    waterline and the ship's ends, where the flow varies fastest.
    """
    u = np.linspace(0.0, 1.0, n_panels + 1)
    cosine = 0.5 * (1.0 - np.cos(np.pi * u)) if cluster_both_ends else 1.0 - np.cos(0.5 * np.pi * u)
    return (1.0 - grading) * u + grading * cosine


def _quad_grid(origin: NDArray[np.float64], edge_1: NDArray[np.float64], edge_2: NDArray[np.float64],
               s_1: NDArray[np.float64], s_2: NDArray[np.float64]) -> "cpt.Mesh":
    """Quadrilateral panels origin + s_1 edge_1 + s_2 edge_2; normal along edge_1 x edge_2."""
    points = origin + s_1[:, None, None] * edge_1 + s_2[None, :, None] * edge_2
    n_1, n_2 = s_1.size, s_2.size
    faces = [(i * n_2 + j, (i + 1) * n_2 + j, (i + 1) * n_2 + j + 1, i * n_2 + j + 1)
             for i in range(n_1 - 1) for j in range(n_2 - 1)]
    return cpt.Mesh(points.reshape(-1, 3), np.array(faces))


def _double_symmetric(quarter: "cpt.Mesh", name: str) -> "cpt.ReflectionSymmetricMesh":
    return cpt.ReflectionSymmetricMesh(cpt.ReflectionSymmetricMesh(quarter, plane="yOz"),
                                       plane="xOz", name=name)


def build_meshes(hull: HullParameters, band: "MeshBand", *, lid_z_m: float | None
                 ) -> tuple["cpt.ReflectionSymmetricMesh", "cpt.ReflectionSymmetricMesh | None"]:
    """Wetted box surface (bottom, sides, ends; no deck) and optional lid, double symmetry.

    Only the quarter x <= 0, y <= 0 is built; panels are graded towards the
    bilge edges, the waterline and the ends, and are ``band.x_stretch`` times
    longer along the ship than across it (beam seas vary slowly along x).
    """
    d = band.panel_size_m
    length, beam, draft = hull.length_m, hull.beam_m, hull.draft_m
    n_x = max(1, math.ceil(length / 2.0 / (band.x_stretch * d)))
    n_y = max(1, math.ceil(beam / 2.0 / d))
    n_z = max(1, math.ceil(draft / d))
    s_x = _graded_nodes(n_x, band.grading, cluster_both_ends=False)  # 0 at x = -L/2
    s_y = _graded_nodes(n_y, band.grading, cluster_both_ends=False)  # 0 at y = -B/2
    s_z = _graded_nodes(n_z, band.grading, cluster_both_ends=True)   # bilge and waterline
    corner = np.array([-length / 2.0, -beam / 2.0, -draft])
    ex, ey, ez = np.array([length / 2.0, 0, 0]), np.array([0, beam / 2.0, 0]), np.array([0, 0, draft])
    bottom = _quad_grid(corner, ey, ex, s_y, s_x)   # normal -z
    side = _quad_grid(corner, ex, ez, s_x, s_z)     # normal -y
    end = _quad_grid(corner, ez, ey, s_z, s_y)      # normal -x
    quarter = bottom.join_meshes(side, end)
    name = f"fpso_box_{d:g}m"
    hull_mesh = _double_symmetric(quarter, name)
    if lid_z_m is None:
        return hull_mesh, None
    lid_corner = np.array([-length / 2.0, -beam / 2.0, lid_z_m])
    lid_quarter = _quad_grid(lid_corner, ey, ex, s_y, s_x)   # same plan grid as the bottom, normal -z
    return hull_mesh, _double_symmetric(lid_quarter, f"lid_of_{name}")


def build_body(hull: HullParameters, band: "MeshBand", *, use_lid: bool,
               lid_z_m: float) -> "cpt.FloatingBody":
    """Capytaine body with sway, heave and roll about the CoG."""
    mesh, lid = build_meshes(hull, band, lid_z_m=lid_z_m if use_lid else None)
    cog = (0.0, 0.0, hull.z_cog_m)
    return cpt.FloatingBody(
        mesh=mesh,
        lid_mesh=lid,
        dofs=cpt.rigid_body_dofs(only=list(DOF_NAMES), rotation_center=cog),
        center_of_mass=cog,
        name=mesh.name,
    )


@dataclass(frozen=True)
class BandMesh:
    """One mesh band's body and the frequencies it solves."""

    band: MeshBand
    indices: NDArray[np.intp]   # frequencies (indices into the grid) this mesh solves
    body: Any                   # capytaine FloatingBody
    cross_edge_m: float         # largest panel edge across the ship
    along_edge_m: float         # largest panel edge along the ship
    description: str            # panels, edges and frequency range, for the log and mesh_info


def band_meshes(omegas: NDArray[np.float64], mesh_bands: Iterable[MeshBand],
                build: Callable[[MeshBand], Any]) -> Iterator[BandMesh]:
    """The bands' meshes in frequency order, each with the frequencies up to its ``omega_max``
    (bands with no frequency are skipped, their mesh never built)."""
    lower = 0.0
    for band in mesh_bands:
        idx = np.nonzero((omegas > lower) & (omegas <= band.omega_max_rad_s))[0]
        lower = band.omega_max_rad_s
        if idx.size == 0:
            continue
        body = build(band)
        n_hull = body.mesh.nb_faces
        n_lid = 0 if body.lid_mesh is None else body.lid_mesh.nb_faces
        cross_edge, along_edge = _largest_edges(body.mesh)
        description = (f"mesh {band.panel_size_m:g} m (x stretch {band.x_stretch:g}, grading {band.grading:g}): "
                       f"{n_hull} hull + {n_lid} lid panels, largest edge {cross_edge:.2f} m across, "
                       f"{along_edge:.2f} m along; omega {omegas[idx[0]]:.3f}-{omegas[idx[-1]]:.3f} rad/s "
                       f"({idx.size} freqs)")
        yield BandMesh(band, idx, body, cross_edge, along_edge, description)


def solve_band(mesh: BandMesh, omegas: NDArray[np.float64], solve_frequency: Callable[[int, float], None]) -> str:
    """Solve each of the band's frequencies, releasing capytaine's matrix cache after each (the
    band's matrices would otherwise stay in memory) and logging its time; returns the band's
    total time as a mesh_info line."""
    t_band = time.perf_counter()
    for count, i in enumerate(mesh.indices, start=1):
        omega = float(omegas[i])
        t0 = time.perf_counter()
        solve_frequency(int(i), omega)
        _release_capytaine_matrix_cache()
        LOG.info("  [%d/%d] omega=%.3f rad/s solved in %.1f s", count, mesh.indices.size, omega,
                 time.perf_counter() - t0)
    return f"  band solved in {time.perf_counter() - t_band:.0f} s"


@dataclass
class HydroCoefficients:
    """BEM results on a frequency grid; matrices indexed [influenced, radiating]."""

    omegas_rad_s: NDArray[np.float64]
    added_mass: NDArray[np.float64]           # (n, 3, 3), kg, kg m, kg m^2
    radiation_damping: NDArray[np.float64]    # (n, 3, 3)
    excitation: NDArray[np.complex128]        # (n, 3), N or N m per metre of wave amplitude
    panel_size_m: NDArray[np.float64]         # (n,) mesh used at each frequency
    min_wavelength_ok_m: NDArray[np.float64]  # (n,) PANELS_PER_WAVELENGTH x largest cross-ship edge
    g_m_s2: float = 9.81
    mesh_info: list[str] = field(default_factory=list)

    @property
    def resolved(self) -> NDArray[np.bool_]:
        """True where the wavelength spans at least PANELS_PER_WAVELENGTH cross-ship panels."""
        wavelength = 2.0 * np.pi * self.g_m_s2 / self.omegas_rad_s ** 2
        return wavelength >= self.min_wavelength_ok_m


def solve_bem(hull: HullParameters, settings: RunSettings) -> HydroCoefficients:
    """Radiation (sway, heave, roll) and diffraction problems on all frequencies."""
    omegas = np.asarray(settings.omegas_rad_s, dtype=float)
    n = omegas.size
    added_mass = np.zeros((n, 3, 3))
    damping = np.zeros((n, 3, 3))
    excitation = np.zeros((n, 3), dtype=complex)
    panel = np.zeros(n)
    lam_ok = np.zeros(n)
    info: list[str] = []
    solver = cpt.BEMSolver(method=settings.bem_method)

    for mesh in band_meshes(omegas, settings.mesh_bands,
                            lambda band: build_body(hull, band, use_lid=settings.use_lid, lid_z_m=settings.lid_z_m)):
        lam_min = PANELS_PER_WAVELENGTH * mesh.cross_edge_m
        msg = (f"{mesh.description}; resolved (lambda >= {PANELS_PER_WAVELENGTH:g} x {mesh.cross_edge_m:.2f} m) "
               f"for omega <= {math.sqrt(2 * math.pi * hull.g_m_s2 / lam_min):.2f} rad/s")
        LOG.info(msg)
        info.append(msg)

        def solve_frequency(i: int, omega: float, body: Any = mesh.body, band: MeshBand = mesh.band,
                            lam_min: float = lam_min) -> None:
            common = dict(body=body, omega=omega, rho=hull.rho_kg_m3, g=hull.g_m_s2)
            for j, dof in enumerate(DOF_NAMES):
                res = solver.solve(cpt.RadiationProblem(radiating_dof=dof, **common),
                                   keep_details=False, _check_wavelength=False)
                for k, infl in enumerate(DOF_NAMES):
                    added_mass[i, k, j] = res.added_mass[infl]
                    damping[i, k, j] = res.radiation_damping[infl]
            dpb = cpt.DiffractionProblem(wave_direction=WAVE_DIRECTION_RAD, **common)
            dres = solver.solve(dpb, keep_details=False, _check_wavelength=False)
            fk = froude_krylov_force(dpb)
            for k, infl in enumerate(DOF_NAMES):
                excitation[i, k] = complex(dres.forces[infl]) + complex(fk[infl])
            panel[i] = band.panel_size_m
            lam_ok[i] = lam_min

        info.append(solve_band(mesh, omegas, solve_frequency))
    return HydroCoefficients(omegas, added_mass, damping, excitation, panel, lam_ok,
                             hull.g_m_s2, info)


def save_coefficients(path: Path, hydro: HydroCoefficients) -> None:
    """Store the BEM results (numpy .npz) so that the post-processing can be re-run alone."""
    np.savez_compressed(path, omegas_rad_s=hydro.omegas_rad_s, added_mass=hydro.added_mass,
                        radiation_damping=hydro.radiation_damping, excitation=hydro.excitation,
                        panel_size_m=hydro.panel_size_m, min_wavelength_ok_m=hydro.min_wavelength_ok_m,
                        g_m_s2=hydro.g_m_s2, mesh_info=np.array(hydro.mesh_info, dtype=str))


def load_coefficients(path: Path) -> HydroCoefficients:
    with np.load(path) as data:
        return HydroCoefficients(
            omegas_rad_s=data["omegas_rad_s"], added_mass=data["added_mass"],
            radiation_damping=data["radiation_damping"], excitation=data["excitation"],
            panel_size_m=data["panel_size_m"], min_wavelength_ok_m=data["min_wavelength_ok_m"],
            g_m_s2=float(data["g_m_s2"]),
            mesh_info=[str(x) for x in data["mesh_info"]] + [f"  (BEM results loaded from {path})"],
        )


def _release_capytaine_matrix_cache() -> None:
    """Work around a memory leak in Capytaine 3.0.0.

    ``NestedBlockCirculantMatrix.to_BlockCirculantMatrix`` is decorated with
    ``functools.lru_cache`` (maxsize 128), which keeps the influence matrices of
    every frequency alive: about 0.3 GB per frequency with the 2 m mesh, so a
    full run was killed by the out-of-memory killer at 23 GB. Clearing that
    cache after each frequency keeps the memory flat (the solver's own
    one-frequency cache is not affected).
    """
    try:
        from capytaine.tools.block_circulant_matrices import NestedBlockCirculantMatrix
    except ImportError:  # other Capytaine versions
        return
    cached = getattr(NestedBlockCirculantMatrix.to_BlockCirculantMatrix, "cache_clear", None)
    if cached is not None:
        cached()


def _largest_edges(mesh: "cpt.ReflectionSymmetricMesh") -> tuple[float, float]:
    """Largest panel extent across the ship (max of y and z extents) and along it (x)."""
    full = mesh.merged() if hasattr(mesh, "merged") else mesh
    corners = full.vertices[full.faces]            # (n_faces, 4, 3)
    extent = corners.max(axis=1) - corners.min(axis=1)
    return float(extent[:, 1:].max()), float(extent[:, 0].max())


# --------------------------------------------------------------------------
# Motions
# --------------------------------------------------------------------------
def solve_motions(omegas_rad_s: NDArray[np.float64], added_mass: NDArray[np.float64],
                  radiation_damping: NDArray[np.float64], excitation: NDArray[np.complex128],
                  mass: NDArray[np.float64], stiffness: NDArray[np.float64],
                  roll_damping_ext_nms_rad: float) -> NDArray[np.complex128]:
    """Complex motion amplitudes (Capytaine convention) per metre of wave amplitude, (n, 3)."""
    ext = np.diag([0.0, 0.0, roll_damping_ext_nms_rad])
    w = omegas_rad_s[:, None, None]
    impedance = -w ** 2 * (mass + added_mass) - 1j * w * (radiation_damping + ext) + stiffness
    return np.linalg.solve(impedance, excitation[..., None])[..., 0]


@dataclass(frozen=True)
class RollTuning:
    roll_gyration_radius_m: float
    roll_damping_ext_nms_rad: float
    radiation_roll_damping_nms_rad: float    # B44 (about CoG) at the target frequency
    roll_added_inertia_kgm2: float           # A44 (about CoG) at the target frequency
    critical_roll_damping_nms_rad: float
    peak_omega_rad_s: float                  # peak of the continuous (interpolated) roll RAO
    peak_roll_deg_per_m: float
    uncoupled_natural_omega_rad_s: float     # sqrt(C44 / (I44 + A44)) solved self-consistently
    half_power_damping_ratio: float          # (w2 - w1) / (2 w_peak) of the coupled roll RAO


class _Interpolated:
    """Cubic-spline interpolation of the BEM coefficients inside the tuning band."""

    def __init__(self, hydro: HydroCoefficients, lo: float, hi: float) -> None:
        sel = (hydro.omegas_rad_s >= lo - 1e-9) & (hydro.omegas_rad_s <= hi + 1e-9)
        w = hydro.omegas_rad_s[sel]
        if w.size < 4:
            raise RuntimeError("need at least 4 BEM frequencies in the roll tuning band")
        self.lo, self.hi = float(w[0]), float(w[-1])
        self._a = CubicSpline(w, hydro.added_mass[sel], axis=0)
        self._b = CubicSpline(w, hydro.radiation_damping[sel], axis=0)
        self._f = CubicSpline(w, hydro.excitation[sel], axis=0)

    def __call__(self, w: NDArray[np.float64]
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.complex128]]:
        """Added mass, radiation damping and excitation at ``w``."""
        return self._a(w), self._b(w), self._f(w)


def tune_roll(hull: HullParameters, rigid: RigidBodyData, hydro: HydroCoefficients,
              targets: TuningTargets) -> RollTuning:
    """Radius of gyration for a roll peak at the target, damping for the target ratio."""
    w_t = targets.roll_peak_omega_rad_s
    interp = _Interpolated(hydro, w_t - 0.08, w_t + 0.12)
    c44 = rigid.roll_stiffness_nm_rad
    stiffness = rigid.stiffness_matrix()
    a_t, b_t, _ = interp(np.array([w_t]))
    a44_t, b44_t = float(a_t[0, 2, 2]), float(b_t[0, 2, 2])

    def ext_damping(r_xx: float) -> float:
        b_crit = 2.0 * math.sqrt((rigid.mass_kg * r_xx ** 2 + a44_t) * c44)
        return targets.roll_damping_ratio * b_crit - b44_t

    def roll_amp(w: float, r_xx: float) -> float:
        a, b, f = interp(np.array([w]))
        x = solve_motions(np.array([w]), a, b, f, rigid.mass_matrix(r_xx), stiffness, ext_damping(r_xx))
        return float(abs(x[0, 2]))

    def peak(r_xx: float) -> tuple[float, float]:
        res = minimize_scalar(lambda w: -roll_amp(w, r_xx), bounds=(interp.lo, interp.hi),
                              method="bounded", options={"xatol": 1e-6})
        return float(res.x), float(-res.fun)

    lo_b, hi_b = (f * hull.beam_m for f in targets.gyration_search_range_beam)
    r_xx = brentq(lambda r: peak(r)[0] - w_t, lo_b, hi_b, xtol=1e-6)
    w_peak, x_peak = peak(r_xx)
    b_ext = ext_damping(r_xx)
    if b_ext < 0:
        raise RuntimeError("radiation roll damping alone exceeds the target damping ratio")

    # Diagnostics: uncoupled natural frequency and half-power bandwidth.
    def uncoupled_residual(w: float) -> float:
        a, _, _ = interp(np.array([w]))
        return w - math.sqrt(c44 / (rigid.mass_kg * r_xx ** 2 + a[0, 2, 2]))
    try:
        w_n = brentq(uncoupled_residual, interp.lo, interp.hi)
    except ValueError:
        w_n = float("nan")
    grid = np.linspace(interp.lo, interp.hi, 4001)
    a, b, f = interp(grid)
    amp = np.abs(solve_motions(grid, a, b, f, rigid.mass_matrix(r_xx), stiffness, b_ext)[:, 2])
    above = grid[amp >= x_peak / math.sqrt(2.0)]
    zeta_hp = float((above[-1] - above[0]) / (2.0 * w_peak)) if above.size > 1 else float("nan")
    if above.size and (above[0] <= grid[0] or above[-1] >= grid[-1]):
        zeta_hp = float("nan")  # half-power points outside the interpolation band

    return RollTuning(
        roll_gyration_radius_m=r_xx,
        roll_damping_ext_nms_rad=b_ext,
        radiation_roll_damping_nms_rad=b44_t,
        roll_added_inertia_kgm2=a44_t,
        critical_roll_damping_nms_rad=2.0 * math.sqrt((rigid.mass_kg * r_xx ** 2 + a44_t) * c44),
        peak_omega_rad_s=w_peak,
        peak_roll_deg_per_m=math.degrees(x_peak),
        uncoupled_natural_omega_rad_s=w_n,
        half_power_damping_ratio=zeta_hp,
    )


def heave_natural_omega(rigid: RigidBodyData, hydro: HydroCoefficients) -> float:
    """Undamped heave natural frequency sqrt(C33 / (m + A33(w))), solved on the BEM grid."""
    w = hydro.omegas_rad_s
    residual = w ** 2 * (rigid.mass_kg + hydro.added_mass[:, 1, 1]) - rigid.heave_stiffness_n_m
    crossing = np.nonzero(np.diff(np.sign(residual)) > 0)[0]
    if crossing.size == 0:
        return float("nan")
    i = int(crossing[0])
    return float(w[i] - residual[i] * (w[i + 1] - w[i]) / (residual[i + 1] - residual[i]))


# --------------------------------------------------------------------------
# Table
# --------------------------------------------------------------------------
@dataclass
class RaoTable:
    omegas_rad_s: NDArray[np.float64]
    amplitude: NDArray[np.float64]   # (n, 3): m/m, m/m, deg/m
    phase_deg: NDArray[np.float64]   # (n, 3): leads on the wave at the CoG, cos convention


def to_project_convention(omegas: NDArray[np.float64], motions: NDArray[np.complex128]) -> RaoTable:
    """Capytaine exp(-i w t) amplitudes -> project amplitude and phase lead (alpha = -arg X)."""
    amp = np.abs(motions).copy()
    amp[:, 2] = np.degrees(amp[:, 2])
    phase = -np.degrees(np.unwrap(np.angle(motions), axis=0))
    # Put the lowest frequency's phases in (-180, 180] and keep the rest continuous.
    shift = 360.0 * np.round(phase[0] / 360.0)
    return RaoTable(omegas, amp, phase - shift)


@dataclass(frozen=True)
class SanityCheck:
    name: str
    value: float
    expected: float
    tolerance: float
    unit: str

    @property
    def ok(self) -> bool:
        return abs(self.value - self.expected) <= self.tolerance

    def line(self) -> str:
        return (f"{self.name}: {self.value:.4g} {self.unit} (expected {self.expected:.4g} "
                f"+/- {self.tolerance:.3g}) {'OK' if self.ok else 'FAILED'}")


def sanity_checks(table: RaoTable, hull: HullParameters) -> list[SanityCheck]:
    """Long-wave limits that pin the sign conventions (at the lowest frequency)."""
    w = float(table.omegas_rad_s[0])
    k = w ** 2 / hull.g_m_s2
    amp, ph = table.amplitude[0], table.phase_deg[0]

    def wrap(p: float) -> float:
        return (p + 180.0) % 360.0 - 180.0

    return [
        SanityCheck(f"heave amplitude at {w:g} rad/s", amp[1], 1.0, 0.03, "m/m"),
        SanityCheck(f"heave phase at {w:g} rad/s", wrap(ph[1]), 0.0, 3.0, "deg"),
        SanityCheck(f"sway amplitude at {w:g} rad/s", amp[0], 1.0, 0.10, "m/m"),
        SanityCheck(f"sway phase at {w:g} rad/s", wrap(ph[0]), 90.0, 5.0, "deg"),
        SanityCheck(f"roll amplitude / wave slope k at {w:g} rad/s",
                    math.radians(amp[2]) / k, 1.0, 0.10, "(rad/m)/(rad/m)"),
        SanityCheck(f"roll phase at {w:g} rad/s", wrap(ph[2]), 90.0, 5.0, "deg"),
    ]


def write_table(path: Path, table: RaoTable, comments: list[str]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [f"# {c}".rstrip() if c else "#" for c in comments]
    lines.append(HEADER)
    for i, w in enumerate(table.omegas_rad_s):
        a, p = table.amplitude[i], table.phase_deg[i]
        lines.append(" ".join(f"{v:.6g}" for v in (w, a[0], p[0], a[1], p[1], a[2], p[2])))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


# --------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------
def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=None,
                   help=f"output table (default: {DEFAULT_OUT.relative_to(REPO_ROOT)}; "
                        "with --quick: rao_quick.rao in the current directory)")
    p.add_argument("--quick", action="store_true",
                   help="coarse mesh and few frequencies (smoke test; not the shipped table)")
    p.add_argument("--no-lid", action="store_true",
                   help="no lid (shows the irregular frequencies; for comparison only)")
    p.add_argument("--save-coefficients", type=Path, default=None, metavar="NPZ",
                   help="also store the BEM added mass, damping and excitation in this .npz file")
    p.add_argument("--load-coefficients", type=Path, default=None, metavar="NPZ",
                   help="skip the BEM and re-use coefficients stored by --save-coefficients "
                        "(to redo the tuning and the table only)")
    p.add_argument("--roll-damping-ratio", type=float, default=TuningTargets.roll_damping_ratio,
                   metavar="ZETA", help="total roll damping at the roll peak, fraction of critical "
                                        "(default 0.10; the sensitivity study's alternative table uses 0.05)")
    p.add_argument("-v", "--verbose", action="store_true", help="log every frequency")
    return p.parse_args(argv)


def configure_logging(verbose: bool) -> None:
    """Capytaine installs its own root handler on import: replace it, and keep its own
    messages at WARNING (its wavelength checks are replaced by ours, see solve_bem)."""
    logging.basicConfig(level=logging.INFO if verbose else logging.WARNING,
                        format="%(asctime)s %(message)s", force=True)
    logging.getLogger("capytaine").setLevel(logging.WARNING)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    configure_logging(args.verbose)
    out = args.out if args.out is not None else (Path("rao_quick.rao") if args.quick else DEFAULT_OUT)
    t_start = time.perf_counter()

    hull = HullParameters()
    targets = TuningTargets(roll_damping_ratio=args.roll_damping_ratio)
    settings = default_settings(args.quick)
    if args.no_lid:
        settings = RunSettings(settings.omegas_rad_s, settings.mesh_bands, use_lid=False,
                               lid_z_m=settings.lid_z_m, label=settings.label + "-nolid")
    rigid = RigidBodyData.of_box(hull)
    LOG.info("box %.0f x %.0f x %.0f m, V = %.0f m3, m = %.4g kg, GM = %.3f m",
             hull.length_m, hull.beam_m, hull.draft_m, rigid.displaced_volume_m3,
             rigid.mass_kg, rigid.metacentric_height_m)

    if args.load_coefficients is not None:
        hydro = load_coefficients(args.load_coefficients)
    else:
        hydro = solve_bem(hull, settings)
        if args.save_coefficients is not None:
            save_coefficients(args.save_coefficients, hydro)
    tuning = tune_roll(hull, rigid, hydro, targets)
    motions = solve_motions(hydro.omegas_rad_s, hydro.added_mass, hydro.radiation_damping,
                            hydro.excitation, rigid.mass_matrix(tuning.roll_gyration_radius_m),
                            rigid.stiffness_matrix(), tuning.roll_damping_ext_nms_rad)
    table = to_project_convention(hydro.omegas_rad_s, motions)
    checks = sanity_checks(table, hull)
    runtime_s = time.perf_counter() - t_start

    i_peak = int(np.argmax(table.amplitude[:, 2]))
    i_heave = int(np.argmax(table.amplitude[:, 1]))
    unresolved = hydro.omegas_rad_s[~hydro.resolved]
    r_xx = tuning.roll_gyration_radius_m
    i44 = rigid.mass_kg * r_xx ** 2
    r_total = math.sqrt((i44 + tuning.roll_added_inertia_kgm2) / rigid.mass_kg)
    w_heave = heave_natural_omega(rigid, hydro)
    command = "python scripts/make_rao_table.py" + "".join(
        f" {shlex.quote(a)}" for a in (argv if argv is not None else sys.argv[1:]))

    comments = [
        "Default FPSO RAO table: generic turret-moored VLCC-size FPSO in BEAM seas.",
        f"Made by: {command}   ({'QUICK SMOKE RUN - not for use' if args.quick else 'full run'})",
        f"Date: {_dt.datetime.now(_dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}; "
        f"capytaine {cpt.__version__}, numpy {np.__version__}; runtime {runtime_s:.0f} s. See docs/rao.md.",
        "",
        "Method: Capytaine 3.x linear potential-flow BEM (deep water) of a box barge, sway/heave/roll",
        "radiation + diffraction about the CoG; closed-form hydrostatics and mass; added linear roll",
        "damping; 3-DoF coupled equations solved per frequency. Freely floating (no mooring).",
        f"Hull (box): L = {hull.length_m:g} m (assumption), B = {hull.beam_m:g} m, T = {hull.draft_m:g} m, "
        f"z_G = {hull.z_cog_m:g} m; rho = {hull.rho_kg_m3:g} kg/m3, g = {hull.g_m_s2:g} m/s2.",
        f"V = {rigid.displaced_volume_m3:.6g} m3, mass = {rigid.mass_kg:.6g} kg, KB = {hull.draft_m / 2:g} m, "
        f"BM = {rigid.metacentric_radius_m:.4f} m, GM = {rigid.metacentric_height_m:.4f} m, "
        f"C44 = {rigid.roll_stiffness_nm_rad:.5g} N m/rad.",
        f"Roll radius of gyration about CoG r_xx = {r_xx:.3f} m = {r_xx / hull.beam_m:.4f} B "
        f"(I44 = {i44:.5g} kg m2), tuned for a roll peak at {targets.roll_peak_omega_rad_s:g} rad/s;",
        f"  added inertia A44 = {tuning.roll_added_inertia_kgm2:.4g} kg m2 at that frequency, so "
        f"sqrt((I44+A44)/m) = {r_total:.3f} m = {r_total / hull.beam_m:.4f} B. Uncoupled roll natural "
        f"frequency {tuning.uncoupled_natural_omega_rad_s:.4f} rad/s; heave natural frequency "
        f"{w_heave:.3f} rad/s.",
        f"Added linear roll damping B44_ext = {tuning.roll_damping_ext_nms_rad:.5g} N m s/rad; radiation "
        f"B44 = {tuning.radiation_roll_damping_nms_rad:.5g} N m s/rad at {targets.roll_peak_omega_rad_s:g} rad/s;",
        f"  total = {targets.roll_damping_ratio:.0%} of critical 2 sqrt((I44+A44) C44) = "
        f"{tuning.critical_roll_damping_nms_rad:.5g} N m s/rad "
        f"(about the CoG, at {targets.roll_peak_omega_rad_s:g} rad/s).",
        f"Roll peak: {tuning.peak_roll_deg_per_m:.4g} deg/m at {tuning.peak_omega_rad_s:.4f} rad/s "
        f"(interpolated); tabulated max {table.amplitude[i_peak, 2]:.4g} deg/m at "
        f"{table.omegas_rad_s[i_peak]:g} rad/s. Heave max {table.amplitude[i_heave, 1]:.4g} m/m at "
        f"{table.omegas_rad_s[i_heave]:g} rad/s.",
        "Mesh (double symmetry, lid at z = "
        f"{settings.lid_z_m:g} m for irregular frequencies{'; LID DISABLED' if not settings.use_lid else ''}):",
        *[f"  {s}" for s in hydro.mesh_info],
        (f"Frequencies whose wavelength spans fewer than {PANELS_PER_WAVELENGTH:g} of the largest "
         "cross-ship panels (responses tiny, values only indicative): "
         + (", ".join(f"{w:g}" for w in unresolved) if unresolved.size else "none") + " rad/s."),
        "",
        "Sanity checks (long-wave limit at the lowest frequency; they pin the signs):",
        *[f"  {c.line()}" for c in checks],
        "",
        "Conventions (MODEL.md section 1): y outboard (launch side), z up, waves travel towards -y;",
        "roll positive when the +y side goes up. Motions at the CoG. Wave at the CoG zeta = a cos(w t + eps);",
        "response eta_j = |H_j| a cos(w t + eps + phase_j): phases are LEADS in degrees (any branch).",
        "Units: omega rad/s; sway, heave m per m of wave amplitude; roll deg per m of wave amplitude.",
    ]
    write_table(out, table, comments)

    print(f"wrote {out} ({table.omegas_rad_s.size} frequencies) in {runtime_s:.0f} s")
    print(f"GM = {rigid.metacentric_height_m:.3f} m, r_xx = {r_xx:.3f} m = {r_xx / hull.beam_m:.4f} B, "
          f"B44_ext = {tuning.roll_damping_ext_nms_rad:.4g} N m s/rad "
          f"(radiation {tuning.radiation_roll_damping_nms_rad:.4g}, "
          f"critical {tuning.critical_roll_damping_nms_rad:.4g})")
    print(f"A44(0.48) = {tuning.roll_added_inertia_kgm2:.4g} kg m2, sqrt((I44+A44)/m) = {r_total:.3f} m "
          f"= {r_total / hull.beam_m:.4f} B; heave natural {w_heave:.3f} rad/s; "
          f"tabulated heave max {table.amplitude[i_heave, 1]:.3f} m/m at {table.omegas_rad_s[i_heave]:g} rad/s")
    print(f"roll peak {tuning.peak_roll_deg_per_m:.3f} deg/m at {tuning.peak_omega_rad_s:.4f} rad/s; "
          f"uncoupled natural {tuning.uncoupled_natural_omega_rad_s:.4f} rad/s; "
          f"half-power damping ratio {tuning.half_power_damping_ratio:.4f}")
    for line in hydro.mesh_info:
        print(line)
    for c in checks:
        print(c.line())
    if unresolved.size:
        print("below mesh-resolution limit:", ", ".join(f"{w:g}" for w in unresolved))
    return 0 if all(c.ok for c in checks) else 1


if __name__ == "__main__":
    sys.exit(main())
