"""rotordtf.model: model files (YAML) to a validated, SI-unit `Model`.

    from rotordtf.model import load_model, Model, ModelError
    model = load_model("models/paper/shaft_disk.yaml")   # ModelError on bad input

Nothing here is CLI-specific: a command catches ModelError, prints
``err.errors`` and exits with status 2 (bad input).
"""

from .errors import ModelError
from .loader import dump_model, load_model, loads_model
from .schema import (Bearing, Disk, Integration, InterShaftBearing, Material, Model, Node,
                     Operating, ProfilePoint, Rotor, Segment, Step, Support)
from .units import QuantityError, get_registry, parse_quantity

__all__ = [
    "load_model", "loads_model", "dump_model", "Model", "ModelError",
    "Material", "Node", "Segment", "Step", "ProfilePoint", "Integration", "Rotor", "Disk", "Bearing", "InterShaftBearing",
    "Support", "Operating", "QuantityError", "get_registry", "parse_quantity",
]
