"""Studies: workability, Dask scale-out, report plots.
"""
