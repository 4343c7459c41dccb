"""fathom from Python: 6-DOF vehicle models equal to Fossen's MSS, scenes, a steppable
simulation and a Gymnasium environment (``fathom.gym``).

>>> import fathom
>>> auv = fathom.Vehicle("remus100")
>>> trim = auv.trim(1.5)
>>> xdot = auv.xdot(trim["x"], trim["u"])          # one state, or an (N, n) array
>>> result = fathom.run("scenes/demo.toml")          # the same run as `fathom run`
>>> result.signals["steering_psi"]                   # the CSV's columns, as numpy arrays

Errors: a scene that cannot be run raises :class:`SceneError` (a ``ValueError``) with the
CLI's ``file:line`` message; arrays of the wrong shape raise ``ValueError`` naming the
expected shape. See docs/PYTHON.md.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from ._fathom import (
    RunError,
    SceneError,
    Sim,
    Vehicle,
    __version__,
    run_scene as _run_scene,
    vehicle_names,
)

__all__ = [
    "DEFAULT_TASK_SCENE",
    "Result",
    "RunError",
    "SceneError",
    "Sim",
    "Vehicle",
    "__version__",
    "run",
    "vehicle_names",
]

#: The scene of the Gymnasium environment's default task (heading and depth on REMUS 100).
DEFAULT_TASK_SCENE = Path(__file__).parent / "scenes" / "depth_heading.toml"

SceneLike = Union[str, "os.PathLike[str]"]


class Result:
    """What :func:`run` gives.

    Attributes:
        signals: ``{column: numpy array}``, the CSV's columns (``t``, ``steering_psi``, ...,
            ``vehicle_u``, ...), every controller set's rows one after the other; NaN where
            the CSV is empty. ``signals["controller"]`` names the set of each row.
        metrics: the metrics document ``fathom run --metrics`` writes (``scene``,
            ``complete``, ``perturbation``, ``runs``: one dict per controller set).
        events: ``[(controller, t, message)]``: contacts and early stops.
        failures: why runs stopped early (empty when every set ran to its end).
        ok: ``True`` when every controller set ran to its end.
        recording: where the ``.rrd`` went (``NAME.partial.rrd`` for a run that stopped
            early), or None.
    """

    def __init__(self, raw: Dict[str, Any]):
        self.signals: Dict[str, np.ndarray] = {
            "controller": np.array(raw["controller"], dtype=str),
            **raw["signals"],
        }
        self.metrics: Dict[str, Any] = json.loads(raw["metrics"])
        self.events: List[Tuple[str, float, str]] = list(raw["events"])
        self.failures: List[str] = list(raw["failures"])
        self.ok: bool = not self.failures
        self.recording: Optional[str] = raw["recording"]

    @property
    def controllers(self) -> List[str]:
        """The controller sets, in scene order."""
        return [m["controller"] for m in self.metrics["runs"]]

    def of(self, controller: str) -> Dict[str, np.ndarray]:
        """The signals of one controller set."""
        rows = self.signals["controller"] == controller
        if not rows.any():
            raise KeyError(f"no controller set {controller!r}; the run has {self.controllers}")
        return {k: v[rows] for k, v in self.signals.items()}

    def to_pandas(self):
        """The signals as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Result.to_pandas needs pandas: pip install pandas") from e
        return pd.DataFrame(self.signals)

    def __repr__(self) -> str:
        n = len(self.signals["t"])
        return f"fathom.Result({self.metrics['scene']!r}, {n} samples, ok={self.ok})"


def run(
    scene: SceneLike,
    duration: Optional[float] = None,
    recording: Optional[SceneLike] = None,
    seed: Optional[int] = None,
) -> Result:
    """Run a scene as ``fathom run`` does, every controller set in turn.

    Args:
        scene: a scene file's path, or the TOML text of a scene.
        duration: simulated seconds instead of the scene's.
        recording: write a Rerun ``.rrd`` here (committed when the run completes; a run
            that stops early leaves ``NAME.partial.rrd``).
        seed: the seed of the scene's random draws (uncertainty, Gauss-Markov current).

    Raises:
        SceneError: the scene cannot be run (its message names the file, line and key).
        RunError: the recording could not be written.
    """
    return Result(_run_scene(scene, duration, recording, seed))
