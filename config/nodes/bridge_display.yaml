# bridge_display node parameters (ROS 2 params-file format; "/**" matches any node name).
# docs/bridge_display.md explains the page and its STALE rules.
/**:
  ros__parameters:
    host: 127.0.0.1             # read-only; 127.0.0.1 serves this computer only (0.0.0.0: the bridge network)
    port: 8080                  # read-only; TCP port of the page (0: any free port, logged)
    max_connections: 64         # read-only; open TCP connections at most (more: 503, closed)
    max_clients: 16             # read-only; live page feeds (WebSockets) at most (more: 503)
    max_request_bytes: 8192     # read-only; request line, each header, a frame from the page (no body accepted)
    idle_timeout_s: 15.0        # read-only; s, an idle connection or a page answering no ping is closed
    heartbeat_timeout_s: 2.0    # s; STALE when no advisory (or window) arrived for longer; safety setting: (1, 2], read-only at run time
    history_s: 60.0             # s of craft acceleration on the rolling plot
    update_rate_hz: 4.0         # Hz, page updates
    design: conventional        # limits drawn until the advisory names its design
    limits_file: limits.yaml    # limit policy, relative to config/ or absolute
