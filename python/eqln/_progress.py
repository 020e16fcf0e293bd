"""The progress bar of a running ``fit``: tqdm when it is installed, nothing otherwise."""

from __future__ import annotations

import contextlib
from typing import Any, Callable, Iterator, Optional, Union

Callback = Callable[[int, int, Optional[float]], Any]


@contextlib.contextmanager
def progress_callback(progress: Union[bool, Callback, None], preset: str) -> Iterator[Optional[Callback]]:
    """The callback ``fit`` passes to the native trainer, and the bar it drives.

    ``progress`` is ``True`` (a tqdm bar, which must be installed), ``False`` (none), a
    callable ``(done, total, best)`` called about every 0.1 s, or ``None`` (a bar when tqdm is
    installed, none otherwise).
    """
    if callable(progress):
        yield progress
        return
    if progress is False:
        yield None
        return
    try:
        from tqdm.auto import tqdm
    except ImportError:
        if progress is True:
            raise ImportError("progress=True needs tqdm: pip install tqdm") from None
        yield None
        return
    unit = "candidate" if preset == "default" else "epoch"
    bar = tqdm(total=0, unit=unit, desc="eqln " + preset, leave=True, dynamic_ncols=True)

    def update(done: int, total: int, best: Optional[float]) -> None:
        if total and bar.total != total:
            bar.total = total
            bar.refresh()
        if done > bar.n:
            bar.update(done - bar.n)
        if best is not None:
            bar.set_postfix_str(f"best {best:.3e}", refresh=False)

    try:
        yield update
    finally:
        bar.close()
