"""The results database of experiments: one SQLite row per finished match.

Open it with `ResultsStore(path)`; it is created when missing. Each row holds
the experiment's name, the key compared (a strategy, or a pairing such as
"switch-vs-noswitch"), the match index and seed, the configuration and the
whole summary as JSON, the main figures as columns (so plain SQL can read
them), whether the match ran to its end, its wall time and when it finished:

    sqlite3 results.sqlite "SELECT key, match_index, goals FROM matches WHERE experiment='table1'"

Behaviour that matters when runs are long:

- Each match is committed as it ends, so an interrupted experiment keeps every
  finished match and a rerun plays only the rest (`is_finished`).
- A finished row is never overwritten; a row of a match that stopped early
  (`complete = 0`) is replaced when the match is played again.
- WAL journaling and a busy timeout let several processes share one file:
  readers never block, writers wait their turn instead of failing.
- The store marks every database it creates: SQLite's `application_id`
  header field holds `APPLICATION_ID` ("SwSt"), set in the same transaction
  that creates the tables. A file without that mark — not an SQLite
  database, damaged, some other program's database even with tables named
  like ours, or one made before the mark existed — is refused with a
  `StoreError` naming it, and left untouched: it is inspected through a
  read-only connection and never opened for writing. So is a database of
  another schema version. Only an empty file or an SQLite database with no
  tables and no mark is taken as new.
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import math
import pathlib
import sqlite3
import time
from typing import Any, Iterable, Mapping

from switchsim.config import ConfigError

SCHEMA_VERSION = 1
APPLICATION_ID = 0x53775374  # "SwSt" in SQLite's header (offset 68): this database was made by this store.
_APPLICATION_ID_OFFSET = 68
BUSY_TIMEOUT_S = 60.0  # How long a writer waits for another process's transaction, seconds.
_LOCK_RETRY_S = 0.02  # Pause between tries when SQLite reports a lock without waiting, seconds.
_SQLITE_HEADER = b"SQLite format 3\x00"  # The first 16 bytes of every SQLite 3 database file.

# Figures kept as columns (the rest stays in the summary JSON). Names match `analysis.METRICS`.
FIGURE_COLUMNS = ("goals", "goals_against", "first_touch_s", "teammate_contact_s", "pushing_calls",
                  "spread_m", "role_switches")

_SCHEMA = ("""
CREATE TABLE IF NOT EXISTS schema_version (
    version INTEGER NOT NULL
)""", f"""
CREATE TABLE IF NOT EXISTS matches (
    experiment  TEXT NOT NULL,     -- e.g. 'table1', 'versus'
    key         TEXT NOT NULL,     -- the strategy, or the pairing 'A-vs-B'
    match_index INTEGER NOT NULL,  -- 0, 1, ...; the seed is base_seed + match_index
    seed        INTEGER NOT NULL,
    complete    INTEGER NOT NULL,  -- 1: ran to its end; 0: stopped early (summary 'error')
    {", ".join(f"{c} REAL" for c in FIGURE_COLUMNS)},
    wall_time_s REAL NOT NULL,     -- seconds the match took in its worker
    finished_at TEXT NOT NULL,     -- ISO 8601, UTC
    config      TEXT NOT NULL,     -- JSON: the match's whole configuration
    summary     TEXT NOT NULL,     -- JSON: the match's whole summary
    PRIMARY KEY (experiment, key, match_index)
)""", """
CREATE TABLE IF NOT EXISTS runs (
    experiment  TEXT NOT NULL,     -- the experiment whose jobs the run played
    finished_at TEXT NOT NULL,     -- ISO 8601, UTC
    speed       TEXT NOT NULL      -- JSON: played, workers, wall_s, game_s, matches_per_hour, game_s_per_wall_s
)""")


class StoreError(ConfigError):
    """The results file cannot be used; the message names it and says why (exit status 2)."""


@dataclasses.dataclass(frozen=True)
class StoredMatch:
    """One row of the `matches` table, its JSON decoded."""

    experiment: str
    key: str
    match_index: int
    seed: int
    complete: bool
    figures: dict[str, float | None]
    wall_time_s: float
    finished_at: str
    config: dict[str, Any]
    summary: dict[str, Any]


def config_json(config: Mapping[str, Any]) -> str:
    """The canonical JSON of a configuration dictionary: equal configurations give equal text."""
    return json.dumps(config, sort_keys=True, separators=(",", ":"))


def _first_difference(a: Any, b: Any, path: str = "") -> str:
    """Where two JSON values first differ, as 'match.minutes 10.0 → 0.1'."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if a.get(k) != b.get(k):
                return _first_difference(a.get(k), b.get(k), f"{path}.{k}" if path else k)
    return f"{path or 'configuration'} {a!r} → {b!r}"


def _number(value: Any) -> float | None:
    if value is None or isinstance(value, bool):
        return None
    try:
        value = float(value)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


class ResultsStore:
    """An experiment results database (module docstring). Use as a context manager or `close()` it.

    Writes come from one process per run (the runner's parent); other
    processes may hold the same file open at the same time.
    """

    def __init__(self, path: str | pathlib.Path):
        self.path = pathlib.Path(path)
        if not str(path).strip():
            raise StoreError(f"results database {str(path)!r}: give a file name, e.g. --db results.sqlite")
        self._check_file()
        self._inspect()  # Read-only: a refused file is never opened for writing.
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            # isolation_level=None: we issue BEGIN/COMMIT ourselves, one transaction per match.
            self._db = sqlite3.connect(self.path, timeout=BUSY_TIMEOUT_S, isolation_level=None)
        except (OSError, sqlite3.Error) as e:
            raise StoreError(f"cannot open results database {str(self.path)!r}: {e}") from None
        try:
            self._db.execute(f"PRAGMA busy_timeout = {int(BUSY_TIMEOUT_S * 1000)}")
            self._check_contents()
            # WAL only once the file is known to be ours: switching writes to the file's header.
            self._retry_locked("PRAGMA journal_mode = WAL")
            self._db.execute("PRAGMA synchronous = NORMAL")  # Durable at each commit in WAL mode, cheaper.
            self._create_schema()
        except sqlite3.OperationalError as e:
            self._db.close()
            if "locked" not in str(e):
                raise StoreError(f"results database {str(self.path)!r} is damaged or unreadable ({e}); "
                                 "it was left untouched — move it aside or pass another --db") from None
            raise StoreError(f"results database {str(self.path)!r} stayed locked by another process for "
                             f"{BUSY_TIMEOUT_S:g} s") from None
        except sqlite3.DatabaseError as e:
            self._db.close()
            raise StoreError(f"results database {str(self.path)!r} is damaged or unreadable ({e}); "
                             "it was left untouched — move it aside or pass another --db") from None
        except StoreError:
            self._db.close()
            raise

    # --- opening -------------------------------------------------------------------------------

    def _check_file(self) -> None:
        """Refuse, without opening it through SQLite, a path that is not a database file."""
        p = self.path
        if p.is_dir():
            raise StoreError(f"results database {str(p)!r} is a directory; pass a file name, "
                             "e.g. --db results.sqlite")
        if not p.exists():
            return
        try:
            with open(p, "rb") as f:
                head = f.read(100)  # SQLite's database header.
        except OSError as e:
            raise StoreError(f"cannot read results database {str(p)!r}: {e.strerror}") from None
        # An empty file is what sqlite3 itself makes of a new database; anything else must say SQLite.
        if head and head[:len(_SQLITE_HEADER)] != _SQLITE_HEADER:
            raise StoreError(f"{str(p)!r} is not an SQLite database; it was left untouched — "
                             "pass another --db or move the file aside")
        if len(head) >= _APPLICATION_ID_OFFSET + 4:
            app_id = int.from_bytes(head[_APPLICATION_ID_OFFSET:_APPLICATION_ID_OFFSET + 4], "big")
            if app_id not in (0, APPLICATION_ID):  # 0: not set, or not yet checkpointed from the WAL.
                raise StoreError(self._foreign(f"its application_id is {app_id:#010x}, not switchsim's"))

    def _foreign(self, why: str) -> str:
        return (f"{str(self.path)!r} is an SQLite database but not a switchsim results store: switchsim did "
                f"not make it ({why}); it was left untouched — pass another --db, or move the file aside")

    def _inspect(self) -> None:
        """Refuse an existing database without our mark, looking through a read-only connection."""
        if not self.path.exists() or self.path.stat().st_size == 0:
            return
        # Without a WAL file beside it the whole database is in the file: read it as immutable, which
        # makes SQLite create nothing beside it (no -shm). With one, its latest pages may be there.
        wal = self.path.with_name(self.path.name + "-wal")
        mode = "ro" if wal.exists() and wal.stat().st_size > 0 else "ro&immutable=1"
        try:
            db = sqlite3.connect(f"{self.path.absolute().as_uri()}?mode={mode}", uri=True, timeout=BUSY_TIMEOUT_S)
        except sqlite3.Error as e:
            raise StoreError(f"cannot open results database {str(self.path)!r}: {e}") from None
        try:
            self._check_mark(db)
        except sqlite3.DatabaseError as e:
            raise StoreError(f"results database {str(self.path)!r} is damaged or unreadable ({e}); "
                             "it was left untouched — move it aside or pass another --db") from None
        finally:
            db.close()

    def _check_mark(self, db: sqlite3.Connection) -> bool:
        """Whether `db` is new (no tables, no mark); raises StoreError unless it is new or marked as ours."""
        # One statement, so one read snapshot: read apart, a process creating the file between the two
        # reads showed its tables without their mark (seen once in a clean clone's suite).
        app_id, names = db.execute(
            "SELECT (SELECT application_id FROM pragma_application_id()), "
            "(SELECT group_concat(name, char(10)) FROM sqlite_master WHERE type='table')").fetchone()
        tables = sorted(names.split("\n")) if names else []
        if app_id == APPLICATION_ID:
            return False
        if app_id != 0:
            raise StoreError(self._foreign(f"its application_id is {app_id:#010x}, not switchsim's"))
        if tables:
            raise StoreError(self._foreign(f"it has tables {', '.join(tables)} but not switchsim's mark "
                                           "(PRAGMA application_id)"))
        return True

    def _check_contents(self) -> None:
        self._check_mark(self._db)
        tables = {name for (name,) in self._db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if "schema_version" in tables:
            versions = [v for (v,) in self._db.execute("SELECT version FROM schema_version")]
            if versions and versions != [SCHEMA_VERSION]:
                raise StoreError(f"results database {str(self.path)!r} has schema version {versions[0]}; "
                                 f"this switchsim writes version {SCHEMA_VERSION}: pass another --db")
        problems = [row[0] for row in self._db.execute("PRAGMA quick_check")]
        if problems != ["ok"]:
            raise StoreError(f"results database {str(self.path)!r} is damaged ({'; '.join(problems[:3])}); "
                             "it was left untouched — move it aside or pass another --db")

    def _retry_locked(self, sql: str) -> None:
        """Execute `sql`, retrying while the file is locked.

        SQLite answers "database is locked" at once, without its busy handler, when
        two connections switch a new file to WAL at the same moment; wait as for any lock.
        """
        deadline = time.monotonic() + BUSY_TIMEOUT_S
        while True:
            try:
                self._db.execute(sql)
                return
            except sqlite3.OperationalError as e:
                if "locked" not in str(e) or time.monotonic() > deadline:
                    raise
                time.sleep(_LOCK_RETRY_S)

    def _create_schema(self) -> None:
        # IMMEDIATE: two processes creating the same new file serialise here instead of racing.
        self._retry_locked("BEGIN IMMEDIATE")
        try:
            # Again inside the transaction: another process may have made the file meanwhile.
            if self._check_mark(self._db):
                self._db.execute(f"PRAGMA application_id = {APPLICATION_ID}")  # The mark, with the tables.
            # One statement at a time: executescript() would commit the open transaction first.
            for statement in _SCHEMA:
                self._db.execute(statement)
            if self._db.execute("SELECT COUNT(*) FROM schema_version").fetchone()[0] == 0:
                self._db.execute("INSERT INTO schema_version (version) VALUES (?)", (SCHEMA_VERSION,))
            self._db.execute("COMMIT")
        except BaseException:
            self._db.execute("ROLLBACK")
            raise

    # --- reading -------------------------------------------------------------------------------

    def get(self, experiment: str, key: str, match_index: int) -> StoredMatch | None:
        row = self._db.execute(f"SELECT {_COLUMNS} FROM matches WHERE experiment=? AND key=? AND match_index=?",
                               (experiment, key, match_index)).fetchone()
        return _decode(row) if row is not None else None

    def rows(self, experiment: str, key: str | None = None) -> list[StoredMatch]:
        """Every stored match of an experiment (of one key), by key then match index."""
        sql = f"SELECT {_COLUMNS} FROM matches WHERE experiment=?"
        params: tuple = (experiment,)
        if key is not None:
            sql += " AND key=?"
            params += (key,)
        return [_decode(r) for r in self._db.execute(sql + " ORDER BY key, match_index", params)]

    def is_finished(self, job) -> bool:
        """Whether `job` (a `MatchJob`) already has a complete row.

        Raises StoreError when that row was played with another configuration:
        resuming would mix two experiments under one name.
        """
        stored = self.get(*job.ident)
        if stored is None or not stored.complete:
            return False
        wanted = json.loads(config_json(job.config.to_dict()))
        if stored.config != wanted:
            raise StoreError(
                f"{str(self.path)!r} already holds {job.label()} played with another configuration "
                f"({_first_difference(stored.config, wanted)}); pass another --db or --experiment name, "
                "or repeat the original options to resume")
        return True

    # --- writing -------------------------------------------------------------------------------

    def put(self, job, summary: Mapping[str, Any], wall_time_s: float,
            figures: Mapping[str, Any] | None = None) -> bool:
        """Store one match, committed at once. False when a complete row was already there (kept)."""
        figures = figures or {}
        values = {
            "experiment": job.experiment, "key": job.key, "match_index": job.index, "seed": job.seed,
            "complete": 1 if summary.get("complete") else 0,
            **{c: _number(figures.get(c)) for c in FIGURE_COLUMNS},
            "wall_time_s": float(wall_time_s),
            "finished_at": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "config": config_json(job.config.to_dict()),
            "summary": json.dumps(summary, allow_nan=False, default=_json_default),
        }
        names = list(values)
        updates = ", ".join(f"{n}=excluded.{n}" for n in names[3:])
        sql = (f"INSERT INTO matches ({', '.join(names)}) VALUES ({', '.join('?' * len(names))}) "
               f"ON CONFLICT (experiment, key, match_index) DO UPDATE SET {updates} "
               "WHERE matches.complete = 0")  # A finished match is never replaced.
        try:
            self._retry_locked("BEGIN IMMEDIATE")
            cursor = self._db.execute(sql, [values[n] for n in names])
            self._db.execute("COMMIT")
        except sqlite3.Error as e:
            if self._db.in_transaction:
                self._db.execute("ROLLBACK")
            raise StoreError(f"cannot write {job.label()} to {str(self.path)!r}: {e}") from None
        return cursor.rowcount > 0

    def put_run(self, experiment: str, speed: Mapping[str, Any]) -> None:
        """Keep one run's speed figures (`runner.RunReport.speed()`): a row of the `runs` table."""
        row = (experiment, datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
               json.dumps(dict(speed), allow_nan=False, default=_json_default))
        try:
            self._retry_locked("BEGIN IMMEDIATE")
            self._db.execute("INSERT INTO runs (experiment, finished_at, speed) VALUES (?, ?, ?)", row)
            self._db.execute("COMMIT")
        except sqlite3.Error as e:
            if self._db.in_transaction:
                self._db.execute("ROLLBACK")
            raise StoreError(f"cannot write the run's speed to {str(self.path)!r}: {e}") from None

    def runs(self, experiment: str) -> list[dict[str, Any]]:
        """The speed figures of every run of `experiment` stored so far, oldest first (each with its
        `finished_at`)."""
        rows = self._db.execute("SELECT finished_at, speed FROM runs WHERE experiment=? ORDER BY rowid",
                                (experiment,))
        return [{"finished_at": f, **json.loads(s)} for f, s in rows]

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> "ResultsStore":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


_FIELDS = ("experiment", "key", "match_index", "seed", "complete", *FIGURE_COLUMNS, "wall_time_s",
           "finished_at", "config", "summary")
_COLUMNS = ", ".join(_FIELDS)


def _decode(row: Iterable[Any]) -> StoredMatch:
    v = dict(zip(_FIELDS, row))
    return StoredMatch(
        experiment=v["experiment"], key=v["key"], match_index=v["match_index"], seed=v["seed"],
        complete=bool(v["complete"]), figures={c: v[c] for c in FIGURE_COLUMNS},
        wall_time_s=v["wall_time_s"], finished_at=v["finished_at"],
        config=json.loads(v["config"]), summary=json.loads(v["summary"]))


def _json_default(value: Any):
    # Summaries are plain JSON already; numpy scalars may slip in from a custom play function.
    if hasattr(value, "item"):
        return value.item()
    if isinstance(value, (set, frozenset, tuple)):
        return list(value)
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")
