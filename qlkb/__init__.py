"""qlkb: Q-learning that writes its navigation policy as a Prolog knowledge base.

The package follows the paper's architecture:

* :mod:`qlkb.learning`    – the state abstraction (eq. 1, 2), the reward (eq. 3), Q-learning (eq. 4);
* :mod:`qlkb.knowledge`   – from a Q-table to a knowledge base of rules with certainty factors;
* :mod:`qlkb.instinctive` – the bridge to the SWI-Prolog engine (``prolog/instinctive.pl``) that decides;
* :mod:`qlkb.cli`         – the ``qlkb`` command, which only wires these together.
"""

__version__ = "0.1.0"
