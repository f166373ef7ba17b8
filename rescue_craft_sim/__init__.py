"""rescue_craft_sim: decision support for launching a rescue craft from an FPSO davit.

The package is a pure core (no rclpy anywhere outside :mod:`rescue_craft_sim.ros`):
sea states and spectra (:mod:`.sea.sea_states`, :mod:`.sea.spectra`), the random-phase wave
realisation (:mod:`.sea.waves`), FPSO response amplitude operators (:mod:`.vessel.rao`), FPSO rigid-body
motion and body-point kinematics (:mod:`.vessel.fpso_motion`), and, built on them, the launch
dynamics, limits, prediction and advisory logic.

Folders name the physics and the layers (ARCHITECTURE.md "Shape"), each importing only the
folders before it in: settings, sea, vessel, craft, decision, windows, live, bags, studies,
supervisor, display, ros, cli
(the contract: .importlinter, test/test_import_layers.py).

Frames, signs and units follow MODEL.md §1 and are restated in README.md: planar problem
in the FPSO's transverse plane, ``y`` positive outboard, ``z`` positive up, still water at
``z = 0``, roll positive when the launch side goes up; SI units throughout (angles in rad)
unless a name says otherwise (``_deg``, ``_kn``).
"""

__version__ = '0.1.0'
# the physics it implements: MODEL.md spec v5 §12.1-12.5 (directional seas with spreading and a
# swell, six-DoF FPSO motion at the davit station, the hull's near field at the craft, wind
# direction and lee shelter) on spec v4 (added mass, prescribed boom tip, sail-away, PI constant
# tension, swing restraints, launches in a running sea, v4 decision policy). Its defaults are
# v4's special case, bit for bit (docs/directional_seas.md).
MODEL_VERSION = '0.4.0+spec-v5'
