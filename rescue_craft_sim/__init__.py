"""rescue_craft_sim: decision support for launching a rescue craft from an FPSO davit.

The package is a pure core (no rclpy anywhere outside :mod:`rescue_craft_sim.nodes`):
sea states and spectra (:mod:`.sea_states`, :mod:`.spectra`), the random-phase wave
realisation (:mod:`.waves`), FPSO response amplitude operators (:mod:`.rao`), FPSO rigid-body
motion and body-point kinematics (:mod:`.fpso_motion`), and, built on them, the launch
dynamics, limits, prediction and advisory logic.

Frames, signs and units follow MODEL.md §1 and are restated in README.md: planar problem
in the FPSO's transverse plane, ``y`` positive outboard, ``z`` positive up, still water at
``z = 0``, roll positive when the launch side goes up; SI units throughout (angles in rad)
unless a name says otherwise (``_deg``, ``_kn``).
"""

__version__ = '0.1.0'
# the physics it implements: MODEL.md spec v4 (added mass, prescribed boom tip, sail-away,
# PI constant tension, swing restraints, launches in a running sea, v4 decision policy)
MODEL_VERSION = '0.3.0+spec-v4'
