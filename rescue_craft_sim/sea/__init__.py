"""The sea: sea states, spectra, the wave realisation and the simulated wave radar.
"""
