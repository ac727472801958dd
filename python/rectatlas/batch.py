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

The manifest, the summary and the progress line are the CLI's own code (``rectatlas batch``'s
``batch_manifest``, compiled into the module); dask and distributed are imported by :func:`run`
alone, so that ``import rectatlas`` never needs them.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

from . import _rectatlas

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


def _line(record: Dict[str, Any]) -> str:
    return json.dumps(record, ensure_ascii=False)


def read_manifest(path: Path) -> Dict[str, Dict[str, Any]]:
    """The last record of each input in a manifest, as the C++ CLI reads it (a torn last line
    is left out; a missing file has none)."""
    return {k: json.loads(v) for k, v in _rectatlas._batch_read_manifest(str(path)).items()}


def _plan(
    cli: str, inputs: Sequence[str], out: str, options: Sequence[str]
) -> List[Dict[str, Any]]:
    """``rectatlas batch --plan``'s lines: input, output, size, hash, skip and the atlas options
    as the CLI parsed them."""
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


def run_item(cli: str, item: Dict[str, Any], out: str, part: str, threads: int) -> Dict[str, Any]:
    """One Dask task: ``rectatlas batch`` on one plan item, its record read back from its own
    manifest ``part``. A child that left no record gives an ``internal`` record of its own."""
    args = [cli, "batch", item["input"], "-o", out, "--name", item["output"], "--jobs", "1",
            "--manifest", part, "-q"]
    options = item["options"]
    if "--threads" not in options:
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

    ``inputs`` and ``options`` are ``rectatlas batch``'s words (mesh files, folders, lists; atlas
    options), which it parses: the tasks get the options as it read them. ``scheduler`` is a Dask scheduler's address; without it a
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
    plan = _plan(cli, list(inputs), out, list(options))
    out_path = Path(out)
    manifest = out_path / "manifest.jsonl"
    old = read_manifest(manifest)
    parts = out_path / ".parts"
    parts.mkdir(parents=True, exist_ok=True)
    records: List[Optional[Dict[str, Any]]] = [
        old[item["input"]] if item["skip"] else None for item in plan
    ]
    _rectatlas._batch_rewrite_manifest(str(manifest), [_line(r) for r in records if r is not None])

    interrupted = False
    if any(not item["skip"] for item in plan):
        interrupted = _run_on_dask(plan, records, manifest, cli, out, scheduler, workers,
                                   threads_per_worker, quiet)

    kept = [(r, item["skip"]) for r, item in zip(records, plan) if r is not None]
    result = json.loads(_rectatlas._batch_finish(
        str(manifest), out, [_line(r) for r, _ in kept], [s for _, s in kept],
        time.monotonic() - start, interrupted))
    if not interrupted:
        shutil.rmtree(parts, ignore_errors=True)
    return result


def _run_on_dask(
    plan: Sequence[Dict[str, Any]],
    records: List[Optional[Dict[str, Any]]],
    manifest: Path,
    cli: str,
    out: str,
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
                run_item, cli, item, out, str(parts / f"{k}.jsonl"), threads_per_worker,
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
                _rectatlas._batch_append_record(str(manifest), _line(record))
                records[k] = record
                if record["status"] == "ok":
                    done += 1
                else:
                    failed += 1
                if show:
                    sys.stderr.write("\r\033[K" + _rectatlas._batch_progress_line(
                        done, failed, len(futures) - done - failed, done + failed,
                        time.monotonic() - started))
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


_USAGE = """usage: python3 -m rectatlas.batch [--scheduler tcp://HOST:PORT] [--workers N]
    [--threads-per-worker T] [--rectatlas PATH] INPUT... -o OUT [atlas options]

Runs `rectatlas batch` over a Dask cluster (a LocalCluster of N workers without --scheduler):
one task per mesh not yet done, the same OUT/manifest.jsonl and OUT/summary.json as a local run.
The atlas options are `rectatlas batch`'s (see `rectatlas batch --help`)."""


def _parse(argv: Sequence[str]) -> Dict[str, Any]:
    """Splits the command line into the driver's options and the words for ``rectatlas batch``
    (the inputs and the atlas options, which ``--plan`` tells apart)."""
    own: Dict[str, Any] = {}
    pending: List[str] = []  # the inputs and the atlas options, for `rectatlas batch`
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
    own["rectatlas"] = find_cli(own.get("rectatlas"))
    # `rectatlas batch --plan` tells the inputs from the atlas options.
    own["words"] = pending
    return own


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The command line; returns the exit code."""
    try:
        own = _parse(sys.argv[1:] if argv is None else argv)
        if own.get("help"):
            print(_USAGE)
            return 0
        result = run(
            own["words"],
            own["out"],
            scheduler=own.get("scheduler"),
            workers=own.get("workers"),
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
    sys.stdout.write(_rectatlas._batch_summary_text(json.dumps(result)))
    if result["interrupted"]:
        return 130
    failed = sum(n for s, n in result["counts"].items() if s not in ("ok", "skipped"))
    return 4 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
