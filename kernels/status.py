"""Integration status codes of a trajectory, shared by the kernels and the host (plain ints)."""

OK = 0  # stepping normally
DIVERGED = 1  # speed above the limit or NaN: frozen
DECIDED = 2  # stopped by the early stop (host only; reported as OK with its decided_at)
