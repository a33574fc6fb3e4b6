"""The model's units and their CF-readable attributes (docs/model.md section 1)."""

import math

#: The Faraday wavelength in the model's length unit 1/k_F.
LAMBDA_F = 2.0 * math.pi

#: Model units (docs/model.md section 1). UDUNITS has no k_F or T_F, so a model quantity has
#: units "1" and names its scale in ``long_name`` and in the attribute ``model_unit``.
LENGTH, TIME, SPEED, WAVELENGTH, DIFFUSIVITY = "length", "time", "speed", "wavelength", "diffusivity"
MODEL_UNITS = {
    LENGTH: "1/k_F",
    TIME: "T_F M_e",
    SPEED: "1/(k_F T_F M_e)",
    WAVELENGTH: "lambda_F",
    DIFFUSIVITY: "(1/k_F)^2/(T_F M_e)",
}


def model_attrs(long_name: str, kind: str) -> dict:
    """CF attributes of a quantity in model units: units "1", the scale in long_name."""
    scale = MODEL_UNITS[kind]
    return {"long_name": f"{long_name} [{scale}]", "units": "1", "model_unit": scale}
