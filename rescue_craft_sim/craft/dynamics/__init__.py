"""Launch dynamics: one model for both davit designs (MODEL.md §5-§7, §9).

- :mod:`.layout`    — the flat parameter vector, state, control, diagnostic and peak indices
                      shared by the compiled kernel and Python (one definition).
- :mod:`.forces`    — the force library: wire law (series springs, shock absorber preload,
                      tension only), luffing wire, swing damping, wind, hull contact,
                      buoyancy, hydrodynamic damping, slamming, roll restoring and damping.
- :mod:`.equations` — kinematics and the nonlinear equations of motion ``M(q) q̈ = Q(q, q̇, t)``
                      for q = [β, u, φ, θ] (the conventional davit is the concept with a rigid,
                      massless zero-length boom at the nock: β is frozen there).
- :mod:`.integrator`— the one fixed-step RK4 integrator with the launch sequence, events,
                      peaks, fail-safe stops and the ensemble loop.

The kernel is compiled with numba (``cache=True``: compiled once per machine, then loaded).
Each module with compiled code imports :mod:`rescue_craft_sim.craft._numba_cache` before numba, so
importing this package (or :mod:`.layout`, pure Python) does not load numba.
"""
