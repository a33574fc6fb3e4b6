"""Warp device code only: @wp.func helpers and @wp.kernel launches; no host logic."""
