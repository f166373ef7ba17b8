"""Feed a live LaunchSession a RigidMotion sample by sample, as launch_dynamics does, advancing
it every ``advance_every`` samples (a node advances on each motion callback; in pieces here to
show the result does not depend on how the stream is cut). Shared by the dynamics tests."""
from __future__ import annotations

from typing import Any, List


def feed_in_pieces(session: Any, motion: Any, advance_every: int) -> List[Any]:
    """All craft samples the session returns, until it finishes or the motion ends."""
    samples: List[Any] = []
    for i in range(motion.time_s.size):
        session.push_motion(motion.time_s[i], motion.displacement[:, i], motion.velocity[:, i],
                            motion.acceleration[:, i])
        if i % advance_every == 0:
            samples += session.advance()
        if session.finished:
            break
    samples += session.advance()
    return samples
