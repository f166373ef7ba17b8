"""The FPSO: RAO tables, rigid-body and body-point motion, the ship frame and sides, MRU kinematics,
plausibility of measured motion, its spectral estimate, and the motion source of fpso_motion.
"""
