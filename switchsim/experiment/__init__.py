"""Experiments: many matches, run in parallel, stored in SQLite, then summarised with confidence intervals.

`switchsim experiment table1|versus|boxes` on the command line (README,
"Experiments"). The parts, one concept a module:

- `jobs`: what one match of an experiment is (`MatchJob`) and how to play it.
- `store`: the SQLite results database, one row per finished match; resume.
- `runner`: plays the jobs not yet in the store, in worker processes or on Ray.
- `analysis`: per-match figures from a summary; means, 95 % intervals, tests.
- `table1`, `versus`, `boxes`: the experiments themselves and their printouts.
- `commands`: their command-line options.
"""
