"""The former name of :mod:`rescue_craft_sim.simulation` (renamed so that it does not read as a
ROS ``launch`` file to ROS users). ``import rescue_craft_sim.launch`` keeps working and gives
the very same module object, so existing code and pickles see one set of classes."""
import sys

from . import simulation as _simulation

sys.modules[__name__] = _simulation
