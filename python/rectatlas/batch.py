"""Run ``rectatlas batch`` over a Dask cluster.

The per-mesh work, the output names, the hashes and the record format live in the C++ CLI; this
driver only spreads them: it asks ``rectatlas batch --plan`` what to do, runs one
``rectatlas batch ITEM --name NAME --jobs 1`` per mesh that is not done yet as a Dask task, and
writes the same ``OUT/manifest.jsonl`` and ``OUT/summary.json`` that a local ``rectatlas batch``
run writes (the records are equal but for ``seconds``)::

    python3 -m rectatlas.batch [--scheduler tcp://HOST:PORT] [--workers N]
        [--threads-per-worker T] [--rectatlas PATH] INPUT... -o OUT [atlas options]

Without ``--scheduler`` a ``distributed.LocalCluster`` of N worker processes (default: the
cores) is started. The exit code is ``rectatlas batch``'s: 0 when every mesh is done, 4 when
some failed, 2 for a usage error, 130 after Ctrl-C.

Only the standard library is imported with this module; dask and distributed are imported by
:func:`run`, so that ``import rectatlas`` never needs them.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

#: The statuses of a record, in the summary's order (``ok`` first).
STATUSES = ("ok", "usage", "bad_input", "failed", "internal", "crashed", "timeout")

#: The driver's own options that take a value (everything else goes to ``rectatlas batch``).
_OWN_VALUE_OPTIONS = {
    "--scheduler": "scheduler",
    "--workers": "workers",
    "--threads-per-worker": "threads_per_worker",
    "--rectatlas": "rectatlas",
    "-o": "out",
    "--out": "out",
}


class BatchError(Exception):
    """A failure of the driver itself: no CLI, a usage error, a plan that could not be made.

    ``exit_code`` is the code ``main()`` exits with (2 for usage errors, 1 otherwise).
    """

    def __init__(self, message: str, exit_code: int = 1) -> None:
        super().__init__(message)
        self.exit_code = exit_code


def find_cli(rectatlas: Optional[str] = None) -> str:
    """The rectatlas binary: ``rectatlas``, else ``$RECTATLAS_CLI``, else the one bundled in
    this package (``bin/rectatlas``), else ``rectatlas`` on the PATH.

    :raises BatchError: when none of them is an executable file.
    """
    candidates: List[Tuple[str, Optional[str]]] = [
        ("--rectatlas", rectatlas),
        ("RECTATLAS_CLI", os.environ.get("RECTATLAS_CLI")),
        ("the package", str(Path(__file__).resolve().parent / "bin" / "rectatlas")),
        ("PATH", shutil.which("rectatlas")),
    ]
    for where, path in candidates:
        if not path:
            continue
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return os.path.abspath(path)
        # A path the user named that is not there is an error, not a reason to look further.
        if where in ("--rectatlas", "RECTATLAS_CLI"):
            raise BatchError(f"{where} names {path}, which is not an executable file", 2)
    raise BatchError(
        "no rectatlas binary: give --rectatlas PATH, set RECTATLAS_CLI, or put rectatlas on the "
        "PATH",
        2,
    )


def _dumps(record: Dict[str, Any]) -> str:
    """One manifest line, spelled as the C++ CLI writes it (compact, UTF-8)."""
    return json.dumps(record, separators=(",", ":"), ensure_ascii=False)


def read_manifest(path: Path) -> Dict[str, Dict[str, Any]]:
    """The last record of each input in a manifest; lines that do not parse (a torn last line)
    are left out, as the C++ CLI leaves them out. A missing file has none."""
    records: Dict[str, Dict[str, Any]] = {}
    try:
        with open(path, encoding="utf-8") as f:
            for line in f:
                try:
                    record = json.loads(line)
                    records[record["input"]] = record
                except (ValueError, KeyError, TypeError):
                    continue
    except FileNotFoundError:
        pass
    return records


def _write_synced(path: Path, text: str) -> None:
    """Writes ``text`` through a synced temporary file renamed over ``path``."""
    fd, temp = tempfile.mkstemp(prefix=path.name + ".tmp-", dir=str(path.parent))
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(temp, 0o666 & ~_umask())
        os.replace(temp, path)
    except BaseException:
        if os.path.exists(temp):
            os.unlink(temp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _rewrite_manifest(path: Path, records: Iterable[Dict[str, Any]]) -> None:
    _write_synced(path, "".join(_dumps(r) + "\n" for r in records))


def _append_record(path: Path, record: Dict[str, Any]) -> None:
    """Appends one line and syncs it, so that a killed driver leaves complete lines."""
    with open(path, "a", encoding="utf-8") as f:
        f.write(_dumps(record) + "\n")
        f.flush()
        os.fsync(f.fileno())


def summary(
    records: Sequence[Dict[str, Any]], skipped: Sequence[bool], seconds: float, interrupted: bool
) -> Dict[str, Any]:
    """The summary as ``rectatlas batch`` makes it (``OUT/summary.json``): the count of each
    status (``ok`` those made now, ``skipped`` those done before), the seconds of the run, the
    five slowest records made now and the five ok records of lowest texture efficiency (ties in
    input order)."""
    counts: Dict[str, int] = {"ok": 0, "skipped": 0}
    counts.update({s: 0 for s in STATUSES if s != "ok"})
    for r, skip in zip(records, skipped):
        key = "skipped" if skip else r["status"]
        counts[key] = counts.get(key, 0) + 1
    run_now = [r for r, skip in zip(records, skipped) if not skip]
    slowest = sorted(run_now, key=lambda r: -r["seconds"])[:5]
    with_te = [r for r in records if r["status"] == "ok" and isinstance(r.get("metrics"), dict)]
    worst = sorted(with_te, key=lambda r: r["metrics"]["texture_efficiency"])[:5]
    return {
        "inputs": len(records),
        "counts": counts,
        "seconds": seconds,
        "interrupted": interrupted,
        "slowest": [
            {"output": r["output"], "input": r["input"], "seconds": r["seconds"]} for r in slowest
        ],
        "lowest_texture_efficiency": [
            {
                "output": r["output"],
                "input": r["input"],
                "texture_efficiency": r["metrics"]["texture_efficiency"],
            }
            for r in worst
        ],
    }


def summary_text(s: Dict[str, Any]) -> str:
    """The summary's lines on stdout, as ``rectatlas batch`` prints them."""
    c = s["counts"]
    text = "{} inputs in {:.1f} s{}: {} ok, {} skipped (done before)".format(
        s["inputs"],
        s["seconds"],
        " (interrupted)" if s["interrupted"] else "",
        c["ok"],
        c["skipped"],
    )
    for status, n in c.items():
        if status not in ("ok", "skipped") and n > 0:
            text += f", {n} {status}"
    text += "\n"
    for title, key, fmt, rows in (
        ("slowest:", "seconds", "{}{} {:.2f} s", s["slowest"]),
        ("lowest TE:", "texture_efficiency", "{}{} {:.3f}", s["lowest_texture_efficiency"]),
    ):
        if rows:
            text += title + "".join(
                fmt.format(" " if k == 0 else ", ", r["output"], r[key]) for k, r in enumerate(rows)
            )
            text += "\n"
    return text


def _plan(
    cli: str, inputs: Sequence[str], out: str, options: Sequence[str]
) -> List[Dict[str, Any]]:
    """``rectatlas batch --plan``'s lines: input, output, size, hash, skip."""
    proc = subprocess.run(
        [cli, "batch", *inputs, "-o", out, "--plan", *options],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        check=False,
    )
    if proc.returncode != 0:
        message = proc.stderr.strip() or f"rectatlas batch --plan exited {proc.returncode}"
        for prefix in ("rectatlas: usage error: ", "rectatlas: error: "):
            if message.startswith(prefix):
                message = message[len(prefix):]
        raise BatchError(message, 2 if proc.returncode == 2 else 1)
    return [json.loads(line) for line in proc.stdout.splitlines() if line.strip()]


def run_item(
    cli: str, item: Dict[str, Any], out: str, part: str, threads: int, options: Sequence[str]
) -> Dict[str, Any]:
    """One Dask task: ``rectatlas batch`` on one plan item, its record read back from its own
    manifest ``part``. A child that left no record gives an ``internal`` record of its own."""
    args = [cli, "batch", item["input"], "-o", out, "--name", item["output"], "--jobs", "1",
            "--manifest", part, "-q"]
    if not _own_thread_option(options):
        args += ["--threads", str(threads)]
    # Dask's nanny starts its workers with MALLOC_TRIM_THRESHOLD_=65536, which the child would
    # inherit: glibc then returns memory to the system at every free, and the atlas takes 1.4x
    # as long (bunny, 1.72 s against 2.42 s). The child gets the environment it has elsewhere.
    env = {k: v for k, v in os.environ.items() if k != "MALLOC_TRIM_THRESHOLD_"}
    start = time.monotonic()
    proc = subprocess.run(
        [*args, *options], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
        check=False, env=env,
    )
    record = read_manifest(Path(part)).get(item["input"])
    if record is not None:
        return record
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    return {
        "input": item["input"],
        "output": item["output"],
        "size": item["size"],
        "hash": item["hash"],
        "status": "internal",
        "exit": proc.returncode,
        "message": lines[-1] if lines else f"rectatlas batch exited {proc.returncode}, no record",
        "seconds": time.monotonic() - start,
        "metrics": None,
    }


def _own_thread_option(options: Sequence[str]) -> bool:
    return any(o == "--threads" or o.startswith("--threads=") for o in options)


def run(
    inputs: Sequence[str],
    out_dir: str,
    *,
    scheduler: Optional[str] = None,
    workers: Optional[int] = None,
    options: Sequence[str] = (),
    rectatlas: Optional[str] = None,
    threads_per_worker: int = 1,
    quiet: bool = False,
) -> Dict[str, Any]:
    """Runs the batch on Dask and returns its summary (as ``OUT/summary.json``).

    ``inputs`` and ``options`` are ``rectatlas batch``'s (mesh files, folders, lists; atlas
    options as command-line words). ``scheduler`` is a Dask scheduler's address; without it a
    LocalCluster of ``workers`` processes (default: the cores) runs the tasks. Each task's mesh
    is made with ``--threads threads_per_worker`` unless ``options`` sets ``--threads``.

    After Ctrl-C the tasks are cancelled and the summary says ``"interrupted": true``; the
    manifest holds the records of the meshes that had ended.

    :raises BatchError: when the CLI is not found or ``rectatlas batch --plan`` fails.
    """
    start = time.monotonic()
    cli = find_cli(rectatlas)
    out = os.path.abspath(out_dir)
    options = list(options)
    plan = _plan(cli, list(inputs), out, options)
    out_path = Path(out)
    manifest = out_path / "manifest.jsonl"
    old = read_manifest(manifest)
    parts = out_path / ".parts"
    parts.mkdir(parents=True, exist_ok=True)
    records: List[Optional[Dict[str, Any]]] = [
        old[item["input"]] if item["skip"] else None for item in plan
    ]
    _rewrite_manifest(manifest, [r for r in records if r is not None])

    interrupted = False
    if any(not item["skip"] for item in plan):
        interrupted = _run_on_dask(plan, records, manifest, cli, out, options, scheduler, workers,
                                   threads_per_worker, quiet)

    kept = [(r, item["skip"]) for r, item in zip(records, plan) if r is not None]
    _rewrite_manifest(manifest, [r for r, _ in kept])
    if not interrupted:
        shutil.rmtree(parts, ignore_errors=True)
    result = summary([r for r, _ in kept], [s for _, s in kept], time.monotonic() - start,
                     interrupted)
    text = json.dumps(result, indent=2, ensure_ascii=False) + "\n"
    _write_synced(out_path / "summary.json", text)
    return result


def _run_on_dask(
    plan: Sequence[Dict[str, Any]],
    records: List[Optional[Dict[str, Any]]],
    manifest: Path,
    cli: str,
    out: str,
    options: Sequence[str],
    scheduler: Optional[str],
    workers: Optional[int],
    threads_per_worker: int,
    quiet: bool,
) -> bool:
    """Runs the plan's items that are not done as Dask tasks, appending each record to the
    manifest and into ``records`` as it ends; returns whether Ctrl-C stopped it."""
    import distributed  # noqa: PLC0415 (imported here: `import rectatlas` never needs dask)

    parts = Path(out) / ".parts"
    interrupted = False
    cluster = None
    if scheduler is None:
        cluster = distributed.LocalCluster(
            n_workers=workers or os.cpu_count() or 1,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
        )
    client = distributed.Client(cluster if cluster is not None else scheduler)
    try:
        futures = {}
        for k, item in enumerate(plan):
            if item["skip"]:
                continue
            future = client.submit(
                run_item, cli, item, out, str(parts / f"{k}.jsonl"), threads_per_worker, options,
                key=f"rectatlas-batch-{k}-{item['hash']}", pure=False,
            )
            futures[future] = k
        show = not quiet and sys.stderr.isatty()
        done = failed = 0
        started = time.monotonic()
        try:
            for future in distributed.as_completed(futures):
                k = futures[future]
                record = future.result()
                _append_record(manifest, record)
                records[k] = record
                if record["status"] == "ok":
                    done += 1
                else:
                    failed += 1
                if show:
                    sys.stderr.write("\r\033[K" + _progress_line(
                        done, failed, len(futures) - done - failed, time.monotonic() - started))
                    sys.stderr.flush()
        except KeyboardInterrupt:
            interrupted = True
            client.cancel(list(futures))
        if show:
            sys.stderr.write("\r\033[K")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return interrupted


def _progress_line(done: int, failed: int, remaining: int, seconds: float) -> str:
    """The progress line ``rectatlas batch`` shows, for the meshes of this run."""
    per_minute = 60.0 * (done + failed) / seconds if seconds > 0 else 0.0
    eta = f"{60.0 * remaining / per_minute:.0f} s" if per_minute > 0 else "?"
    return (f"done {done} / failed {failed} / remaining {remaining}, {per_minute:.1f} meshes/min, "
            f"ETA {eta}")


def _value_options(cli: str) -> set:
    """The options of ``rectatlas batch`` that take a value, read from its --help (an option's
    names are followed by one space and its type, TEXT, INT, FLOAT, ...; a flag's by the
    description after several spaces)."""
    proc = subprocess.run([cli, "batch", "--help"], stdout=subprocess.PIPE, text=True, check=False)
    names = set()
    for line in proc.stdout.splitlines():
        m = re.match(r"^\s+(-[\w-]+(?:,-[\w-]+)*) [A-Z]{3,}(?=[:\s=]|$)", line)
        if m:
            names.update(m.group(1).split(","))
    return names


_USAGE = """usage: python3 -m rectatlas.batch [--scheduler tcp://HOST:PORT] [--workers N]
    [--threads-per-worker T] [--rectatlas PATH] INPUT... -o OUT [atlas options]

Runs `rectatlas batch` over a Dask cluster (a LocalCluster of N workers without --scheduler):
one task per mesh not yet done, the same OUT/manifest.jsonl and OUT/summary.json as a local run.
The atlas options are `rectatlas batch`'s (see `rectatlas batch --help`)."""


def _parse(argv: Sequence[str]) -> Dict[str, Any]:
    """Splits the command line into the driver's options, the inputs and the atlas options."""
    own: Dict[str, Any] = {"inputs": [], "options": []}
    pending: List[str] = []  # the atlas options' words, sorted out once the CLI is known
    args = list(argv)
    k = 0
    while k < len(args):
        a = args[k]
        name, eq, value = a.partition("=")
        if a in ("-h", "--help"):
            own["help"] = True
        elif a in ("-q", "--quiet"):
            own["quiet"] = True
        elif name in _OWN_VALUE_OPTIONS:
            if not eq:
                if k + 1 >= len(args):
                    raise BatchError(f"{a} needs a value", 2)
                k += 1
                value = args[k]
            own[_OWN_VALUE_OPTIONS[name]] = value
        else:
            pending.append(a)
        k += 1
    if own.get("help"):
        return own
    for key in ("workers", "threads_per_worker"):
        if key in own:
            try:
                own[key] = int(own[key])
                if own[key] < 1:
                    raise ValueError
            except ValueError:
                raise BatchError(f"--{key.replace('_', '-')}: expected a positive integer, got "
                                 f"{own[key]}", 2) from None
    if "out" not in own:
        raise BatchError("-o OUT is required", 2)
    cli = find_cli(own.get("rectatlas"))
    own["rectatlas"] = cli
    takes_value = _value_options(cli)
    k = 0
    while k < len(pending):
        a = pending[k]
        if a.startswith("-") and a != "-":
            own["options"].append(a)
            if "=" not in a and a in takes_value and k + 1 < len(pending):
                k += 1
                own["options"].append(pending[k])
        else:
            own["inputs"].append(a)
        k += 1
    return own


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The command line; returns the exit code."""
    try:
        own = _parse(sys.argv[1:] if argv is None else argv)
        if own.get("help"):
            print(_USAGE)
            return 0
        result = run(
            own["inputs"],
            own["out"],
            scheduler=own.get("scheduler"),
            workers=own.get("workers"),
            options=own["options"],
            rectatlas=own["rectatlas"],
            threads_per_worker=own.get("threads_per_worker", 1),
            quiet=own.get("quiet", False),
        )
    except BatchError as e:
        print(f"rectatlas.batch: {'usage error' if e.exit_code == 2 else 'error'}: {e}",
              file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:
        return 130
    sys.stdout.write(summary_text(result))
    if result["interrupted"]:
        return 130
    failed = sum(n for s, n in result["counts"].items() if s not in ("ok", "skipped"))
    return 4 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
