"""The only rclpy code: the node executables (:mod:`rescue_craft_sim.ros.nodes`, wiring only),
message conversions, QoS, parameters and their callbacks, the spin loop, the prediction worker,
the bag player and the graph test helper (:mod:`rescue_craft_sim.ros.testing`).

Topics, types, QoS, frames, units, services and parameters: docs/ros_interface.md.
"""
