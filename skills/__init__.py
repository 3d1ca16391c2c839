"""Situated skills: py_trees behaviours with pre- and postconditions, and their registry."""
