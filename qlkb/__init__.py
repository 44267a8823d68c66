"""qlkb: Q-learning that writes its navigation policy as a Prolog knowledge base.

The package follows the paper's architecture:

* :mod:`qlkb.learning`    – the state abstraction (eq. 1, 2), the reward (eq. 3), Q-learning (eq. 4);
* :mod:`qlkb.knowledge`   – from a Q-table to a knowledge base of rules with certainty factors;
* :mod:`qlkb.instinctive` – the bridge to the SWI-Prolog engine (``prolog/instinctive.pl``) that decides;
* :mod:`qlkb.cognitive`   – the knowledge-based agent, with the cognitive level's meta-rules;
* :mod:`qlkb.reactive`    – the world, the simulator, the bodies, scenario files;
* :mod:`qlkb.experiments` – the evaluation, the baselines, the figures;
* :mod:`qlkb.cli`         – the ``qlkb`` command, which only wires these together.

The stable API for notebooks and scripts is at the top level (:mod:`qlkb.api`, docs/api.md):
:func:`train`, :func:`load_kb`, :func:`check_kb`, :func:`random_scenario`, :func:`load_scenario`,
:func:`load_mission`, :func:`simulate`, :func:`evaluate`. They are imported on first use, so
``import qlkb`` loads neither numpy nor SWI-Prolog.
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"

#: The top-level API: name -> the module that defines it.
_API = {name: "qlkb.api" for name in (
    "Trained", "train", "load_kb", "check_kb", "random_scenario", "load_scenario", "load_mission", "simulate",
    "evaluate", "CONTROLLERS", "KB_CONTROLLERS")}
_API.update({"KBError": "qlkb.instinctive.engine", "ScenarioError": "qlkb.reactive.scenario_file",
             "Params": "qlkb.params", "SimParams": "qlkb.params"})

__all__ = ["__version__", *_API]


def __getattr__(name: str) -> Any:
    """The API's names, imported when first asked for (PEP 562)."""
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module 'qlkb' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_API))
