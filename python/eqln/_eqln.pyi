"""Type stubs of the native module `eqln._eqln` (wrapped by `eqln`; not a public API)."""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Ranges = Optional[Sequence[Tuple[str, float, float]]]

class NativeModel:
    @property
    def params(self) -> List[str]: ...
    @property
    def time(self) -> str: ...
    @property
    def outputs(self) -> List[str]: ...
    def domain(self) -> Tuple[List[Tuple[float, float]], List[Tuple[float, float]], Tuple[float, float]]: ...
    def workspace(self) -> Optional[List[Tuple[float, float]]]: ...
    def nonzero_count(self) -> int: ...
    def to_json(self) -> str: ...
    def save(self, path: str) -> None: ...
    def predict(self, gamma: npt.NDArray[np.float64], t: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def equations(self, format: str = "text", digits: Optional[int] = None, snap: bool = True, region: Ranges = None) -> str: ...
    def bounds(self, region: Ranges = None) -> List[Tuple[float, float]]: ...
    def front(self) -> List[Dict[str, Any]]: ...
    def pick(self, spec: str) -> "NativeModel": ...
    def export(
        self,
        lang: str,
        *,
        name: str = "traj",
        precision: str = "f64",
        math: str = "std",
        derivatives: bool = False,
        clamp: bool = False,
        header_only: bool = False,
        model_name: str = "model.json",
        path: Optional[str] = None,
    ) -> Tuple[str, Optional[str]]: ...

def fit_table(
    columns: Sequence[Tuple[str, Union[npt.NDArray[np.float64], List[str]]]],
    *,
    params: Sequence[str],
    time: str,
    outputs: Sequence[str],
    demo: Optional[str] = None,
    name: str = "demos",
    origin: str = "demos",
    train_box: Ranges = None,
    feature_box: Ranges = None,
    workspace: Ranges = None,
    preset: str = "default",
    layers: Optional[int] = None,
    units: Optional[int] = None,
    networks: Optional[str] = None,
    config_json: Optional[str] = None,
    epochs: Optional[int] = None,
    batch_size: Optional[int] = None,
    seed: Optional[int] = None,
    restarts: Optional[int] = None,
    lr: Optional[float] = None,
    l1: Optional[float] = None,
    time_budget: Optional[float] = None,
    progress: Optional[Callable[[int, int, Optional[float]], Any]] = None,
) -> NativeModel: ...
def builtin_task(name: str) -> Tuple[Dict[str, List[Any]], Dict[str, Any]]: ...
def load(path: str) -> NativeModel: ...
def from_json(text: str, origin: str = "<string>") -> NativeModel: ...
