"""scoopcell: a cell controller for soft-rigid scoop grippers (the DSG and the SSG) running the
thesis's systems as tasks, with a PyBullet simulation of the cell behind the same interfaces.

The repository's root is this package: ``app/`` is ``scoopcell.app``, ``config/`` ships inside
it (see ARCHITECTURE.md).
"""
