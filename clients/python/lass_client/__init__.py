"""A Python client of the LASS simulation service (`lass serve`, docs/api.md) for analysis:
runs, samples and events as pandas DataFrames, live telemetry, abort sweeps and Monte Carlo
studies. docs/operations.md, "The Python client"."""
from .client import Client, scenario_value
from .errors import LassError
from .telemetry import TelemetryClosed

__version__ = "0.1.0"
__all__ = ["Client", "LassError", "TelemetryClosed", "scenario_value", "__version__"]
