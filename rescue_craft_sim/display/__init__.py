"""The bridge display: what the page shows (pure) and the page itself (web/).
"""
