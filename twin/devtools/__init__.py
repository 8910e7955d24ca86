"""Tools for developing twin itself (not used by the twin at run time).

``python -m twin.devtools.imports``: the import graph of the twin package and its circles.
"""
