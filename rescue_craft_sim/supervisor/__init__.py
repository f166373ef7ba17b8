"""The process supervisor behind ``rescue-craft-sim graph`` and the governed clock.
"""
