"""Ensemble stepping on Warp: the solver class that owns the arrays (batches of runs and
:func:`simulate` are in :mod:`hom.batch`).

Units: lengths in 1/k_F, time in T_F * M_e, velocities in 1/(k_F T_F M_e).
"""

from __future__ import annotations

import math

import numpy as np
import warp as wp

from hom.classify import UNBOUND_SEPARATION
from hom.device import init_warp
from hom.errors import ParameterError
from hom.kernels import multistep as multistep_kernels
from hom.kernels import walker
from hom.multistep import etd_tables, ou_increments
from hom.numerics import ETD_DEPTH, SHARED_GUARD, SPEED_LIMIT_FACTOR, Numerics
from hom.params import ModelParams
from hom.history import quadrature_struct


__all__ = ["Ensemble", "Numerics", "quadrature_struct", "noise_onset_step", "history_ring", "ENCOUNTER_DISTANCE",
           "RING_LAYOUTS"]

#: [1/k_F] "encounter": noise starts the step after the droplets first come within this
#: distance, the classifier's UNBOUND_SEPARATION (30, 4.8 lambda_F): every bound state lies
#: inside it (the straight chasers, the widest, at 3-4 lambda_F), and two lambda_F, tried first,
#: missed F's circular chasers, which form without coming that close.
ENCOUNTER_DISTANCE = UNBOUND_SEPARATION
#: Noise onset step standing for "not yet" (an encounter still to come).
_NEVER = 2**31 - 1
#: How the history ring lies in memory: "auto" (by device), "trajectory" (one trajectory's lags
#: contiguous: a CPU thread walks its own ring) or "slot" (trajectory fastest: the threads of a
#: GPU warp, one trajectory each, read neighbouring addresses at every lag).
RING_LAYOUTS = ("auto", "trajectory", "slot")


def history_ring(n_traj: int, n_drop: int, cap: int, device: str, layout: str = "auto"):
    """The zeroed history ring hist[trajectory, droplet, slot] of vec2d in ``layout``
    (RING_LAYOUTS; "auto": "trajectory" on the CPU, "slot" on a GPU). The kernels index it
    through its strides, so either layout gives the same numbers bit for bit."""
    if layout not in RING_LAYOUTS:
        raise ParameterError(f"ring_layout = {layout!r} is not allowed; allowed: {', '.join(RING_LAYOUTS)}")
    if layout == "auto":
        layout = "trajectory" if wp.get_device(device).is_cpu else "slot"
    if layout == "trajectory":
        return wp.zeros((n_traj, n_drop, cap), dtype=wp.vec2d, device=device)
    return wp.zeros((n_drop, cap, n_traj), dtype=wp.vec2d, device=device).transpose((2, 0, 1))


def noise_onset_step(noise_start, dt: float, step0: int, n_drop: int) -> tuple[int, float]:
    """(absolute step from which the noise acts, squared encounter distance or 0) of a noise
    start: "launch", "encounter" or a time [T_F M_e] >= 0 (a multiple of dt is not needed: the
    noise starts at the first step at or after it)."""
    if noise_start == "launch":
        return step0, 0.0
    if noise_start == "encounter":
        if n_drop != 2:
            raise ParameterError(f"noise_start = 'encounter' needs a pair of droplets, got {n_drop}")
        return _NEVER, ENCOUNTER_DISTANCE**2
    try:
        t = float(noise_start)
    except (TypeError, ValueError):
        raise ParameterError(f"noise_start = {noise_start!r} is not allowed; allowed: launch, encounter, "
                             "or a time >= 0") from None
    if not (math.isfinite(t) and t >= 0):
        raise ParameterError(f"noise_start = {noise_start!r} is out of range; allowed: launch, encounter, or a time >= 0")
    return step0 + int(math.ceil(t / dt - 1e-9)), 0.0


class Ensemble:
    """A batch of independent trajectories of n droplets on one Warp device (the solver state).

    Args:
        params: the model's kappa, beta, alpha_hat, M_e.
        positions: droplet positions [1/k_F], shape [trajectory, droplet, 2].
        velocities: droplet velocities [1/(k_F T_F M_e)], same shape; the past is a straight line
            at these velocities (the droplets are already walking).
        numerics: time step, history window and quadrature (:class:`hom.numerics.Numerics`).
        device: Warp device, "cpu" or "cuda:N".
        split_flip: [trajectory, droplet] 0/1, the beam splitter's draw for each droplet;
        split_halfwidth: half width [1/k_F] of the splitter's strip (0: no splitter).
        phase: bounce sign of each droplet [droplet] (+1 in phase, the default; -1 half a
            Faraday period later).
        noise: eps [(1/k_F)^2 / (T_F M_e)], a number or one per trajectory: the diffusion
            coefficient of the stochastic forcing eta, <eta_a(t) eta_b(t')> = 2 eps delta_ab
            delta(t - t') for each droplet and component (docs/model.md section 5.6; 0: none).
        noise_key: [trajectory] integer key of each trajectory's random numbers (with noise).
        noise_start: when the noise starts: "launch" (t = 0), "encounter" (the step after the
            droplets first come within ENCOUNTER_DISTANCE of each other; pairs only) or a time
            [T_F M_e]. Before it the runs are noise-free; after it each step's draws are those
            of the same step with noise from the launch.
        ring_layout: how the history ring lies in memory (RING_LAYOUTS, :func:`history_ring`;
            the numbers are the same in each).

    Step with :meth:`advance`; read with :meth:`state`, :meth:`force` and :meth:`wavefield`.
    """

    def __init__(
        self,
        params: ModelParams,
        positions: np.ndarray,
        velocities: np.ndarray,
        *,
        numerics: Numerics = Numerics(),
        device: str = "cpu",
        split_flip: np.ndarray | None = None,
        split_halfwidth: float = 0.0,
        phase=None,
        noise=0.0,
        noise_key: np.ndarray | None = None,
        noise_start="launch",
        ring_layout: str = "auto",
    ):
        init_warp(device)
        positions = np.ascontiguousarray(positions, dtype=np.float64)
        velocities = np.ascontiguousarray(velocities, dtype=np.float64)
        if positions.ndim != 3 or positions.shape[2] != 2 or positions.shape[1] < 1:
            raise ParameterError(f"positions must have shape [trajectory, droplet>=1, 2], got {positions.shape}")
        if velocities.shape != positions.shape:
            raise ParameterError(f"velocities shape {velocities.shape} must equal positions shape {positions.shape}")
        self.params = params
        self.droplets = params.per_droplet(positions.shape[1])
        self.numerics = numerics
        self.device = device
        self.plan = numerics.plan(params)
        n_traj, n_drop, _ = positions.shape
        self.n_traj, self.n_drop = n_traj, n_drop
        cap = self.plan.capacity
        self.step = cap  # absolute step index of t = 0 (keeps ring indices non-negative)
        self.step0 = cap
        self._kernel = walker.advance_heun
        self._step_cmd = None
        dev = device
        self.pos = wp.array(positions, dtype=wp.vec2d, device=dev)
        self.vel = wp.array(velocities, dtype=wp.vec2d, device=dev)
        self.hist = history_ring(n_traj, n_drop, cap, dev, ring_layout)
        self.force0 = wp.zeros((n_traj, n_drop), dtype=wp.vec2d, device=dev)
        self.pos_pred = wp.zeros_like(self.force0)
        self.vel_pred = wp.zeros_like(self.force0)
        # the corrector's far sums, their Jacobians and where they were taken (shared predictor)
        self.far_sum = wp.zeros_like(self.force0)
        self.far_jac = wp.zeros((n_traj, n_drop), dtype=wp.mat22d, device=dev)
        self.far_at = wp.zeros_like(self.force0)
        self.far_valid = wp.zeros(n_traj, dtype=int, device=dev)
        # the shared predictor is written for pairs (the HOM experiment); other counts sum in full
        self.share = int(numerics.shares and n_drop == 2)
        self.status = wp.zeros(n_traj, dtype=int, device=dev)
        flips = np.zeros((n_traj, n_drop), dtype=np.int32) if split_flip is None else split_flip
        self.split_flip = wp.array(np.asarray(flips, dtype=np.int32), dtype=int, device=dev)
        self.split_done = wp.zeros((n_traj, n_drop), dtype=int, device=dev)
        self.split_halfwidth = float(split_halfwidth)
        eps = np.broadcast_to(np.asarray(noise, dtype=np.float64), (n_traj,))
        if not np.all(np.isfinite(eps) & (eps >= 0.0)):
            raise ParameterError(f"noise = {noise!r} is out of range; allowed >= 0")
        if np.any(eps > 0) and noise_key is None:
            raise ParameterError("noise > 0 needs noise_key: one integer key per trajectory")
        keys = np.zeros(n_traj, dtype=np.int32) if noise_key is None else np.asarray(noise_key, dtype=np.int32)
        self.noise_key = wp.array(keys, dtype=int, device=dev)
        self.noise_sigma = wp.array(np.sqrt(2.0 * eps * numerics.dt), dtype=wp.float64, device=dev)
        onset, self.encounter2 = noise_onset_step(noise_start, numerics.dt, cap, n_drop)
        self.noise_on = wp.array(np.full(n_traj, onset, dtype=np.int32), dtype=int, device=dev)
        self.phase = None if phase is None else np.asarray(phase, dtype=np.float64)
        self._quadrature = quadrature_struct(self.plan, numerics, params, dev, phase=self.phase, n_drop=n_drop)
        speed = params.speed if params.walks else 1.0
        self.speed_limit = SPEED_LIMIT_FACTOR * max(speed, 1.0)
        self._kappa = wp.array(np.array(self.droplets.kappa, dtype=np.float64), dtype=wp.float64, device=dev)
        self._beta = wp.array(np.array([self.droplets.beta[i][i] for i in range(n_drop)], dtype=np.float64),
                              dtype=wp.float64, device=dev)
        if numerics.integrator == "etd5":
            self._kernel = multistep_kernels.advance_etd
            # the past forces / kappa of the multistep scheme, and how many of them are known
            self.accel = wp.zeros((n_traj, n_drop, ETD_DEPTH), dtype=wp.vec2d, device=dev)
            self.known = wp.zeros(n_traj, dtype=int, device=dev)
            tables = (*etd_tables(numerics.dt, self.droplets.kappa, ETD_DEPTH + 1),
                      ou_increments(numerics.dt, self.droplets.kappa))
            self._etd = [wp.array(x, dtype=wp.float64, device=dev) for x in tables]
        wp.launch(walker.fill_straight_history, dim=(n_traj, n_drop, cap),
                  inputs=[self.pos, self.vel, numerics.dt, self.hist], device=dev)

    @property
    def time(self) -> float:
        """Time since the start [T_F M_e]."""
        return (self.step - self.step0) * self.numerics.dt

    def advance(self, n_steps: int) -> None:
        """Advance every trajectory by n_steps time steps (one kernel launch)."""
        if n_steps <= 0:
            return
        if self._step_cmd is None:  # recorded once: a replay skips packing the arguments again
            if self.numerics.integrator == "etd5":
                inputs = [self.pos, self.vel, self.hist, self.accel, self.known, self.status, self.split_flip,
                          self.split_done, self.step, n_steps, self._kappa, self._beta, *self._etd, self._quadrature,
                          self.speed_limit, self.split_halfwidth, self.noise_key, self.noise_sigma, self.noise_on,
                          self.encounter2]
            else:
                inputs = [self.pos, self.vel, self.hist, self.force0, self.pos_pred, self.vel_pred,
                          self.far_sum, self.far_jac, self.far_at, self.far_valid,
                          self.status, self.split_flip, self.split_done, self.step, n_steps,
                          self._kappa, self._beta, self._quadrature, self.share, SHARED_GUARD, self.speed_limit,
                          self.split_halfwidth, self.noise_key, self.noise_sigma, self.noise_on, self.encounter2]
            self._step_cmd = wp.launch(self._kernel, dim=self.n_traj, inputs=inputs, device=self.device,
                                       record_cmd=True)
        self._step_cmd.set_param_by_name("step0", self.step)
        self._step_cmd.set_param_by_name("n_steps", n_steps)
        self._step_cmd.launch()
        self.step += n_steps

    def _quadrature_for(self, numerics: Numerics | None):
        """A quadrature over this ensemble's stored history: its own, or that of ``numerics``."""
        if numerics is None:
            return self._quadrature
        plan = numerics.plan(self.params)
        if plan.capacity > self.plan.capacity:
            raise ParameterError("numerics: that quadrature needs a longer history than is stored")
        return quadrature_struct(plan, numerics, self.params, self.device, phase=self.phase, n_drop=self.n_drop)

    @property
    def quadrature(self):
        """This ensemble's :class:`hom.kernels.walker.HistoryQuadrature` (on its device)."""
        return self._quadrature

    def stamp_now(self) -> None:
        """The positions now into the ring's lag-0 slot, which the history sums read."""
        wp.launch(walker.stamp_now, dim=(self.n_traj, self.n_drop), inputs=[self.pos, self.hist, self.step],
                  device=self.device)

    def force(self, numerics: Numerics | None = None) -> np.ndarray:
        """Wave force [trajectory, droplet, 2] on each droplet now, from the stored history,
        with this ensemble's quadrature or another one (``numerics``) over the same history."""
        out = wp.zeros((self.n_traj, self.n_drop), dtype=wp.vec2d, device=self.device)
        self.stamp_now()
        wp.launch(walker.evaluate_force, dim=(self.n_traj, self.n_drop),
                  inputs=[self.pos, self.hist, self.step, self._beta, self._quadrature_for(numerics), out],
                  device=self.device)
        return out.numpy()

    def predictor_force(self) -> np.ndarray:
        """Wave force [trajectory, droplet, 2] now as the next (shared) predictor takes it: the
        previous corrector's far nodes with their Jacobian, the near nodes afresh (in full where
        those are not valid or the position moved beyond the guard)."""
        out = wp.zeros((self.n_traj, self.n_drop), dtype=wp.vec2d, device=self.device)
        self.stamp_now()
        wp.launch(walker.evaluate_predictor_push, dim=(self.n_traj, self.n_drop),
                  inputs=[self.pos, self.hist, self.step, self._quadrature, self.far_sum, self.far_jac, self.far_at,
                          self.far_valid, SHARED_GUARD, out], device=self.device)
        return out.numpy() * self._beta.numpy()[None, :, None]

    def wavefield(self, x, y, *, trajectory: int = 0, numerics: Numerics | None = None) -> np.ndarray:
        """Wave height h(x, y) [len(y), len(x)] of one trajectory now; x, y [1/k_F] 1-D grids."""
        xx, yy = np.meshgrid(np.asarray(x, float), np.asarray(y, float))
        pts = wp.array(np.stack([xx.ravel(), yy.ravel()], -1), dtype=wp.vec2d, device=self.device)
        out = wp.zeros(pts.shape[0], dtype=wp.float64, device=self.device)
        self.stamp_now()
        wp.launch(walker.evaluate_height, dim=pts.shape[0],
                  inputs=[pts, int(trajectory), self.hist, self.step, self._quadrature_for(numerics), out],
                  device=self.device)
        return out.numpy().reshape(xx.shape)

    def noise_onset(self) -> np.ndarray:
        """The time [T_F M_e] each trajectory's noise started (NaN: not yet)."""
        on = self.noise_on.numpy().astype(float)
        return np.where(on <= self.step, (on - self.step0) * self.numerics.dt, np.nan)

    def state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(positions, velocities [trajectory, droplet, 2], status [trajectory]) as numpy."""
        return self.pos.numpy(), self.vel.numpy(), self.status.numpy()

    @property
    def memory_bytes_per_trajectory(self) -> int:
        """Device memory per trajectory: the history ring dominates (16 bytes per droplet-step)."""
        return 16 * self.n_drop * (self.plan.capacity + 12) + 4 * (2 + 2 * self.n_drop)
