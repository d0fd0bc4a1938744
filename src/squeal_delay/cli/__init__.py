"""The ``squeal-delay`` command line, thin over the library: one module per group of commands.

May import: everything; nothing imports it.
"""
