"""The decision: limit policy and judging, ensemble statistics, the advisory and its motion window.
"""
