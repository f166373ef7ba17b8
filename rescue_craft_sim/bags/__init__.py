"""rosbag2 bags: reader, writer, verify, compare, and the replay harness (drives live/).
"""
