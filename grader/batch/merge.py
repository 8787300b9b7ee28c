"""``salamander-grader merge``: the outputs of ``batch --shard K/N`` joined into one.

Each shard's folder holds the records and reports of its slice and a manifest
(:mod:`grader.batch.manifest`) naming the whole class. The merge refuses shards of
different classes, tasks, scenario sets or graders, a missing or repeated K, and a shard
that did not finish its slice; then it copies every record and report into OUT and
writes the gradebook, summary and LMS imports from them exactly as an unsharded batch
writes them (same rows, same order, same files).
"""

from __future__ import annotations

import shutil
from pathlib import Path

from grader.batch import cache
from grader.batch.gradebook import gradebook_rows, write_gradebook
from grader.batch.manifest import Manifest
from grader.batch.runner import REPORTS_DIR, BatchResult
from grader.batch.summary import write_summary
from grader.config import load_config
from grader.lms.registry import write_imports


def merge_shards(out: Path, shards: list[Path], scenarios: Path | None = None) -> BatchResult:
    """Join ``shards`` (batch --shard output folders) into ``out``; ValueError if they
    are not the complete shards of one batch."""
    if out.resolve() in {s.resolve() for s in shards}:
        raise ValueError(f"OUT ({out}) must be a folder of its own, not one of the shards")
    manifests = [Manifest.read(s) for s in shards]
    first = manifests[0]
    for folder, m in zip(shards, manifests, strict=True):
        if m.shard is None:
            raise ValueError(f"{folder} is the output of a whole batch, not of a --shard")
        for what in ("submissions", "task_ids", "scenarios_digest", "grader"):
            if getattr(m, what) != getattr(first, what):
                raise ValueError(f"{folder} and {shards[0]} are not shards of one batch: "
                                 f"their {what.replace('_', ' ')} differ")
    count = first.shard[1] if first.shard else 1
    seen = sorted(m.shard[0] for m in manifests if m.shard)
    if any(m.shard and m.shard[1] != count for m in manifests) or \
            seen != list(range(1, count + 1)):
        raise ValueError(f"the shards given are {', '.join(f'{k}/{count}' for k in seen)}; "
                         f"a merge needs each of 1/{count} to {count}/{count} once")
    where = scenarios or Path(first.scenarios)
    if not where.is_dir():
        raise ValueError(f"the scenario set {where} is not on this machine: give it with "
                         f"--scenarios DIR")
    if cache.folder_digest(where) != first.scenarios_digest:
        raise ValueError(f"{where} is not the scenario set the shards were graded with")
    config = load_config(where)
    out.mkdir(parents=True, exist_ok=True)
    records: dict[str, cache.Record] = {}
    for folder, m in zip(shards, manifests, strict=True):
        for name in m.graded:
            record = cache.load_record(folder, name)
            if record is None:
                raise ValueError(f"{folder}: the record of {name} is missing or unreadable")
            records[name] = record
            cache.save_record(out, record)
            _copy_report(folder, out, name)
    missing = [n for n in first.submissions if n not in records]
    if missing:
        raise ValueError(f"the shards have not graded {len(missing)} submissions "
                         f"({', '.join(missing[:5])}): rerun their batch to finish")
    rows = gradebook_rows([records[n] for n in first.submissions], config, first.task_ids)
    result = BatchResult(rows=rows, reused=len(rows))
    result.files = write_gradebook(rows, out, first.task_ids)
    result.files.append(write_summary(rows, out / "summary.html", config, first.task_ids))
    result.files += write_imports(rows, out, first.assignment)
    Manifest(submissions=first.submissions, task_ids=first.task_ids, scenarios=str(where),
             scenarios_digest=first.scenarios_digest, grader=first.grader, shard=None,
             assignment=first.assignment, graded=list(first.submissions)).write(out)
    return result


def _copy_report(shard: Path, out: Path, name: str) -> None:
    """The shard's report folder of ``name`` into ``out``, replacing any older one whole."""
    source = shard / REPORTS_DIR / name
    if not source.is_dir():
        return
    fresh = out / REPORTS_DIR / f".{name}.merge"
    shutil.rmtree(fresh, ignore_errors=True)
    shutil.copytree(source, fresh)
    target = out / REPORTS_DIR / name
    shutil.rmtree(target, ignore_errors=True)
    fresh.rename(target)
