"""Launch windows: motion-only and radar prediction, the launch-window search.
"""
