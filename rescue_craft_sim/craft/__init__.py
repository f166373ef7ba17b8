"""The rescue craft's launch: dynamics/ (equations, forces, integrator, layout), one launch,
ensembles, the live session, timed entry, the kernel cache and the launch model's parameters.
"""
