"""The node list, in one place (pure core; no imports, so setup.py can read it as a file).

- :data:`GRAPH_NODES`: the node set ``rescue-craft-sim graph`` starts, in start order
  (motion first: the others wait for it);
- :data:`WINDOW_NODES`: the launch-window nodes ``graph --windows`` adds;
- :data:`LIFT_WINDOW_NODE`: the lift window ``graph --lift-window`` adds, a second process of the
  ``launch_window`` module under its own node name (:data:`NODE_MODULES`);
- :data:`BRIDGE_NODES`: the bridge-side nodes (``graph --alerts`` adds ``bridge_alerts``);
- :data:`VIEW_NODES`: the picture of the launch (``scene``), which ``graph`` starts unless ``--no-scene``;
- :data:`NODE_EXECUTABLES`: what ``ros2 run rescue_craft_sim <node>`` finds (setup.py);
- :data:`NODE_PROCESSES`: every module of ``rescue_craft_sim.ros.nodes`` that runs as a node process.
"""

GRAPH_NODES = ('fpso_motion', 'launch_dynamics', 'limit_monitor', 'launch_advisor')
WINDOW_NODES = ('wave_radar', 'launch_window')   # ``graph --windows`` adds them
LIFT_WINDOW_NODE = 'lift_window'   # ``graph --lift-window`` adds it: operation recovery, on lift_window
NODE_MODULES = {LIFT_WINDOW_NODE: 'launch_window'}
"""Graph nodes that run another node's module under their own node name (``-r __node:=NAME``)."""
BRIDGE_NODES = ('bridge_display', 'mru_adapter', 'bridge_alerts', 'ship_sensors')
# the bridge's page, a real MRU's input, the bridge alert system, the ship's gyro and MRU sentences
VIEW_NODES = ('scene',)   # MarkerArray for RViz / Foxglove; ``graph`` starts it unless --no-scene
NODE_EXECUTABLES = GRAPH_NODES + ('bag_recorder',) + WINDOW_NODES + BRIDGE_NODES + VIEW_NODES
NODE_PROCESSES = NODE_EXECUTABLES + ('graph_driver',)
