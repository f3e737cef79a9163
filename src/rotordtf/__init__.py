"""rotordtf: exact rotor dynamics by the distributed transfer function method."""

__version__ = "0.1.0"
