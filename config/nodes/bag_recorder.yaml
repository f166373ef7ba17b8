# bag_recorder node parameters (ROS 2 params-file format; "/**" matches any node name).
# All are read-only: they are fixed for one recording. docs/bags.md explains them.
/**:
  ros__parameters:
    # output: required, the bag folder to create (never overwritten), e.g. -p output:=bags/session_1
    storage: mcap                 # mcap | sqlite3
    # topics: a list of topic names to record; leave it out to record every topic the graph
    # publishes (new ones are picked up while recording), minus exclude_topics.
    exclude_topics: ["/rosout", "/parameter_events", "/clock", "/sim_progress"]   # /sim_progress: the sim-time pace, not data
    max_file_size_mb: 0.0         # MB, start a new storage file beyond this (0 = never)
    max_file_duration_s: 0.0      # s of message time per storage file (0 = no limit)
    flush_period_s: 0.5           # s (wall clock), <= 1: a SIGKILL loses at most this much
    discovery_period_s: 0.5       # s (wall clock), how often new topics are looked for
