"""`Model`: a gear-train model (the TOML model file as an object)."""

import json
import os
from pathlib import Path
from typing import Any, Dict, List, Union

from . import _native

__all__ = ["Model", "presets"]


def presets() -> Dict[str, str]:
    """The built-in presets: ``{name: one-line description}`` (``epicyclic presets``)."""
    return dict(_native.presets())


class Model:
    """A gear-train model in either file form: the two-stage star train (every field of the TOML
    model file, with the paper's values as defaults) or a planetary train as topology data
    (``[[member]]`` and ``[[planet_set]]`` tables, PLANETARY.md; :attr:`form` tells which). Build one with :meth:`preset`, :meth:`from_toml` or :meth:`from_dict`; change
    fields with :meth:`set`, which takes the same dotted paths as the CLI's ``--set``.

    Units are those of the model file: SI except where the field name says otherwise
    (``_deg``, ``_mm``, ``_um``, ``_rpm``). A model is validated when it is run; :meth:`validate`
    checks it without running. Models compare equal when their fields are equal, and pickle
    (they hold their TOML text).
    """

    __slots__ = ("_toml", "_label")

    def __init__(self, _toml: str, label: str = "model") -> None:
        self._toml = _toml
        self._label = label

    # -- construction -------------------------------------------------------------------------
    @classmethod
    def preset(cls, name: str = "paper") -> "Model":
        """The built-in preset ``name`` (see :func:`presets`); raises :class:`ModelError` for an
        unknown name."""
        return cls(_native.preset_toml(name), name)

    @classmethod
    def from_toml(cls, source: Union[str, "os.PathLike[str]"]) -> "Model":
        """A model from a TOML file (a path) or TOML text. A ``str`` is a path when it names an
        existing file or is one line ending in ``.toml``, else TOML text. Omitted keys take the
        ``paper`` values; unknown keys raise :class:`ModelError`; a missing file raises
        ``FileNotFoundError``."""
        if isinstance(source, os.PathLike) or (isinstance(source, str) and _is_file(source)):
            path = os.fspath(source)
            return cls(_native.parse_toml(Path(path).read_text(encoding="utf-8")), str(path))
        return cls(_native.parse_toml(source))

    @classmethod
    def from_dict(cls, data: Dict[str, Any]) -> "Model":
        """A model from a dict with the model file's keys (nested dicts for tables, ``None`` for
        an omitted optional value). Unknown keys raise :class:`ModelError` naming them."""
        return cls(_native.parse_json(json.dumps(data, allow_nan=False)))

    # -- views --------------------------------------------------------------------------------
    @property
    def label(self) -> str:
        """Name in reports: the preset name, the file path, or ``"model"``."""
        return self._label

    @property
    def form(self) -> str:
        """``"star"`` (the two-stage star train) or ``"topology"`` (a planetary train written as
        ``[[member]]`` and ``[[planet_set]]`` tables)."""
        return _native.form(self._toml)

    def to_toml(self) -> str:
        """The model as TOML text (readable by :meth:`from_toml` and the CLI)."""
        return self._toml

    def to_dict(self) -> Dict[str, Any]:
        """The model as nested dicts (readable by :meth:`from_dict`)."""
        return json.loads(_native.to_json(self._toml))

    def resolved(self) -> "Model":
        """The same model with every derived default written out (``epicyclic show-model``)."""
        return Model(_native.resolved(self._toml), self._label)

    def validate(self) -> List[str]:
        """Validates the model; returns its warnings, raises :class:`ModelError` when invalid."""
        return list(_native.check(self._toml))

    # -- changes ------------------------------------------------------------------------------
    def set(self, path: str, value: Any) -> "Model":
        """Sets the field at ``path`` (``"stage1.drive_pressure_angle_deg"``,
        ``"errors.small_star.eccentricity_um[1]"``, ``"star_angles_deg[2]"``; for a planetary model
        ``"planet_set[0].count"``, ``"member[1].teeth"``) to ``value`` in
        place and returns the model (for chaining).

        A ``str`` is read as the CLI reads ``--set PATH=VALUE``: TOML text, or a bare string when
        it is not TOML (``"PaperCompat"``). Numbers, bools, lists and dicts are converted.
        Raises :class:`ModelError` (with ``.field``) for an unknown path or a value of the wrong
        type; values are range-checked when the model is validated or run."""
        self._toml = _native.set_field(self._toml, path, value)
        return self

    def copy(self) -> "Model":
        """An independent copy."""
        return Model(self._toml, self._label)

    # -- protocol -----------------------------------------------------------------------------
    def __eq__(self, other: object) -> bool:
        return isinstance(other, Model) and self._toml == other._toml

    def __hash__(self) -> int:
        return hash(self._toml)

    def __repr__(self) -> str:
        return f"Model(label={self._label!r})"

    def __getstate__(self):
        return (self._toml, self._label)

    def __setstate__(self, state) -> None:
        self._toml, self._label = state


def _is_file(text: str) -> bool:
    """True when ``text`` names a file: an existing one, or any one-line text ending in ``.toml``
    (so that a mistyped path raises FileNotFoundError, not a TOML syntax error)."""
    if "\n" in text or "=" in text or len(text) > 4096:
        return False
    try:
        return Path(text).is_file() or text.strip().endswith(".toml")
    except (OSError, ValueError):
        return False


def as_model(model: Union[Model, str, None]) -> Model:
    """A :class:`Model`, a preset name, or ``None`` (the ``paper`` preset) as a model."""
    if model is None:
        return Model.preset("paper")
    if isinstance(model, Model):
        return model
    if isinstance(model, str):
        return Model.preset(model)
    raise TypeError(f"expected an epicyclic.Model or a preset name, not {type(model).__name__}")
