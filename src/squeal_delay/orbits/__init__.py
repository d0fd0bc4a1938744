"""Squeal limit cycles as periodic orbits of the contact-separation model (beyond the paper).

Collocation on a mesh through the switching times, Floquet multipliers, continuation in τ and kn, the edges of the
bounded band and the orbit of every map cell.

May import: :mod:`squeal_delay.model`, :mod:`squeal_delay.stability`, :mod:`squeal_delay.simulation` and the base
modules.
"""
