"""What the paper reports, as data (Valani, Slim & Simula, arXiv:1806.03759; docs/model.md 7):
its six parameter points, the classes and dip positions its text names at each, the statements
the calibration scores, and the trajectory cases held out of the calibration."""

from __future__ import annotations

#: The paper's six parameter points (panels a-f of its dip figure), on its diameter curves: the
#: d_hat it prints are d / lambda_F rounded to two digits (0.9 / 4.75 = 0.1895 -> 0.19, 1.0 / 4.75
#: = 0.2105 -> 0.21, 0.6 / 4.75 = 0.1263 -> 0.13), so a point is defined by its diameter and Gamma.
#: C is not stated there.
PAPER_POINTS: dict[str, dict[str, float]] = {
    "A": {"diameter_mm": 0.9, "gamma_ratio": 0.86},
    "B": {"diameter_mm": 1.0, "gamma_ratio": 0.77},
    "C": {"diameter_mm": 0.6, "gamma_ratio": 0.88},
    "D": {"diameter_mm": 1.0, "gamma_ratio": 0.88},
    "E": {"diameter_mm": 0.9, "gamma_ratio": 0.85},
    "F": {"diameter_mm": 0.9, "gamma_ratio": 0.90},
}
#: The d_hat the paper prints for each point (two digits), for labels and for comparison only.
PAPER_PRINTED_D_HAT = {"A": 0.19, "B": 0.21, "C": 0.13, "D": 0.21, "E": 0.19, "F": 0.19}


#: What the paper reports at its points A-F (docs/model.md section 7), as classes of this classifier.
PAPER_CLASSES = {
    "A": {"promenade_asymmetric"},
    "B": {"promenade_asymmetric", "promenade_symmetric"},
    "C": {"orbit_small", "orbit_large"},
    "D": {"chase_straight", "chase_circular"},
    "E": {"promenade_asymmetric", "orbit_large"},
    "F": {"promenade_symmetric", "chase_circular"},
}
#: Dip locations [lambda_F] the paper names in its text: A "a single dominant dip ... for
#: 0 < tau <~ 1" (centre 0.5);
#: B "at tau ~ 0 and tau ~ 1.2"; C "near tau ~ 1" and "near tau ~ 2.2"; D "a single dip near
#: tau ~ 1.3"; E and F "each have two dips" at unstated positions (None: only their number counts).
PAPER_DIPS = {"A": [0.5], "B": [0.0, 1.2], "C": [1.0, 2.2], "D": [1.3], "E": [None, None], "F": [None, None]}
#: The paper's trajectory figure (its Fig. 3): eight named cases (point, tau [lambda_F], class).
#: They are held out of the calibration score and checked afterwards (:func:`held_out_table`).
PAPER_HELD_OUT = [
    ("B", 2.71, "uncorrelated"), ("B", 1.51, "uncorrelated"), ("F", 0.40, "promenade_symmetric"),
    ("E", 0.16, "promenade_asymmetric"), ("C", 0.95, "orbit_small"), ("C", 1.99, "orbit_large"),
    ("F", 2.71, "chase_circular"), ("D", 1.25, "chase_straight"),
]


#: The paper's statements about its dip figure, as (classes, tau window [lambda_F] or None for
#: an unstated position), per point: (a) "a single dominant dip from the asymmetrical mode ...
#: for 0 < tau <~ 1"; (b) "asymmetrical and symmetrical modes ... at tau ~ 0 and tau ~ 1.2";
#: (c) "the dip near tau ~ 1 comprises both types of orbiting correlations while the dip near
#: tau ~ 2.2 is only from the larger"; (d) "a single dip near tau ~ 1.3 ... dominated by a
#: mixture of both straight-line ... as well as circular-path chasing" (scored together);
#: (e) "asymmetrical mode of promenading ... and larger diameter orbiting"; (f) "symmetrical
#: mode of promenading ... and circular path chasing". A stated position t gets the window
#: t +- 0.3 (clipped at 0).
FEATURES: dict[str, list[tuple[tuple[str, ...], tuple[float, float] | None]]] = {
    "A": [(("promenade_asymmetric",), (0.0, 1.0))],
    "B": [(("promenade_asymmetric",), (0.0, 0.3)), (("promenade_symmetric",), (0.9, 1.5))],
    "C": [(("orbit_small",), (0.7, 1.3)), (("orbit_large",), (0.7, 1.3)), (("orbit_large",), (1.9, 2.5))],
    "D": [(("chase_straight", "chase_circular"), (1.0, 1.6))],
    "E": [(("promenade_asymmetric",), None), (("orbit_large",), None)],
    "F": [(("promenade_symmetric",), None), (("chase_circular",), None)],
}
