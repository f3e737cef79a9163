"""``python -m rotordtf``: the command line, as the ``rotordtf`` console script."""

from .cli import app

app(prog_name="rotordtf")
