"""What each node runs around its model, with an injected clock (the live nodes and the replay
harness share it), and the decoding of received messages into core values.
"""
