"""Settings: one schema per setting (the YAML loader, ``--set``, ROS parameter specs), shared names,
the node list and the random streams of a seed.
"""
