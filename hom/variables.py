"""The one table of dataset variables and coordinates: name, unit and long_name (CF attributes).

Sweep parts, assembled sweep datasets and :func:`hom.batch.simulate`'s trajectories all take
their attributes from here. Model-unit quantities have units "1" and name their scale
(:mod:`hom.cf`); categorical variables carry CF flag_values / flag_meanings.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hom.cf import DIFFUSIVITY, LENGTH, MODEL_UNITS, SPEED, TIME, WAVELENGTH, model_attrs
from hom.classify import flag_attrs
from hom.kernels import status


@dataclass(frozen=True)
class Var:
    """long_name; units: a model-unit kind of :mod:`hom.cf` or a UDUNITS string; flags:
    (values, meanings) of a categorical variable."""

    long_name: str
    units: str = "1"
    flags: tuple | None = None

    def attrs(self) -> dict:
        if self.units in MODEL_UNITS:
            out = model_attrs(self.long_name, self.units)
        else:
            out = {"long_name": self.long_name, "units": self.units}
        if self.flags is not None:
            out["flag_values"] = np.array(self.flags[0], dtype=np.int8)
            out["flag_meanings"] = self.flags[1]
        return out


STATUS_FLAGS = ((status.OK, status.DIVERGED), "ok diverged")

VARIABLES: dict[str, Var] = {
    "outcome": Var("late-time outcome class"),  # flags from hom.classify (attrs())
    "settled": Var("outcome settled over the classifier window", flags=((0, 1), "unsettled settled")),
    "status": Var("integration status", flags=STATUS_FLAGS),
    "decided_at": Var("time at which the pair was stopped as unable to rebind (NaN: stepped to t_end); after it "
                      "the pair continues as two straight free walkers", TIME),
    "noise_onset": Var("time at which the noise started (run.noise_start; NaN: it never did)", TIME),
    "mean_separation": Var("mean droplet separation over the classifier window", LENGTH),
    "min_separation": Var("least droplet separation over the classifier window", LENGTH),
    "max_separation": Var("largest droplet separation over the classifier window", LENGTH),
    "x_final": Var("final x position", LENGTH),
    "y_final": Var("final y position", LENGTH),
    "vx_final": Var("final x velocity", SPEED),
    "vy_final": Var("final y velocity", SPEED),
    "x": Var("droplet x position", LENGTH),
    "y": Var("droplet y position", LENGTH),
    "vx": Var("droplet x velocity", SPEED),
    "vy": Var("droplet y velocity", SPEED),
}

COORDINATES: dict[str, Var] = {
    "point": Var("parameter point index"),
    "point_name": Var("parameter point label", units=""),
    "alpha_model": Var("spatial damping model", units=""),
    "tau": Var("path difference r1 - r2", WAVELENGTH),
    "angle": Var("angle between the two droplets' paths", "degree"),
    "noise": Var("noise strength eps (diffusion coefficient of the stochastic forcing)", DIFFUSIVITY),
    "realisation": Var("global realisation index"),
    "droplet": Var("droplet index"),
    "trajectory": Var("trajectory index"),
    "time": Var("time", TIME),
}

#: Per-point numbers a sweep records (the config's words for the same keys come from here too).
POINT_VARIABLES: dict[str, Var] = {
    "d_hat": Var("droplet diameter / Faraday wavelength d_hat"),
    "diameter_mm": Var("droplet diameter", "mm"),
    "gamma_ratio": Var("forcing Gamma = peak bath acceleration / Faraday threshold"),
    "drag": Var("drag coefficient C"),
    "a_A": Var("wave amplitude prefactor a_A"),
    "kappa": Var("dimensionless mass kappa (mass / drag)"),
    "beta": Var("wave-force strength beta"),
    "alpha_hat": Var("spatial damping alpha_hat"),
    "memory": Var("memory M_e"),
    "speed": Var("free walking speed V", SPEED),
    "diameter_ratio": Var("droplet 2 diameter / droplet 1 diameter d2/d1"),
    "dt": Var("time step of the point's runs", TIME),
}

#: Per-droplet numbers of each point, on (point, droplet) (unequal droplets: docs/model.md 1.1).
DROPLET_VARIABLES: dict[str, Var] = {
    "droplet_diameter_mm": Var("diameter of each droplet", "mm"),
    "droplet_d_hat": Var("diameter / Faraday wavelength of each droplet"),
    "droplet_kappa": Var("dimensionless mass kappa_i of each droplet"),
    "droplet_speed": Var("free walking speed V_i of each droplet", SPEED),
}


def attrs(name: str) -> dict:
    """CF attributes of a dataset variable or coordinate by name."""
    for table in (VARIABLES, COORDINATES, POINT_VARIABLES, DROPLET_VARIABLES):
        if name in table:
            out = table[name].attrs()
            if name == "outcome":
                out.update(flag_attrs())
            if out.get("units") == "":
                out.pop("units")
            return out
    raise KeyError(name)
