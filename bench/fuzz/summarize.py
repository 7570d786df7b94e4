#!/usr/bin/env python3
"""Summarises a bench/fuzz/run.sh campaign: per target the run time, executions, coverage (PCs
covered, libFuzzer's "cov"), features ("ft"), the working corpus size and the findings (crash,
timeout, oom and leak artifacts saved, with the distinct sanitizer summaries of the log). Reads
OUT_DIR/logs/TARGET.log (libFuzzer fork mode), OUT_DIR/corpus/TARGET and OUT_DIR/findings/TARGET;
prints a table and writes it and a JSON file."""
import argparse
import json
import os
import re
import sys

STATUS = re.compile(r"^#(\d+): cov: (\d+) ft: (\d+) corp: (\d+) exec/s:? (\d+) "
                    r"oom/timeout/crash: (\d+)/(\d+)/(\d+) time: (\d+)s")
SUMMARY = re.compile(r"^SUMMARY: (\w+Sanitizer|libFuzzer): (.*)$")


def summarise(out_dir, target):
    log_path = os.path.join(out_dir, "logs", f"{target}.log")
    row = {"target": target, "seconds": 0, "executions": 0, "exec_per_s": 0, "coverage": 0,
           "features": 0, "corpus": 0, "ooms": 0, "timeouts": 0, "crashes": 0,
           "findings": [], "summaries": []}
    if not os.path.exists(log_path):
        row["error"] = f"no log {log_path}"
        return row
    summaries = []
    with open(log_path, errors="replace") as log:
        for line in log:
            m = STATUS.match(line)
            if m:
                (row["executions"], row["coverage"], row["features"], _, row["exec_per_s"],
                 row["ooms"], row["timeouts"], row["crashes"], row["seconds"]) = map(int, m.groups())
            s = SUMMARY.match(line.strip())
            if s and s.group(0) not in summaries:
                summaries.append(s.group(0))
    row["summaries"] = summaries
    corpus = os.path.join(out_dir, "corpus", target)
    row["corpus"] = len(os.listdir(corpus)) if os.path.isdir(corpus) else 0
    findings = os.path.join(out_dir, "findings", target)
    if os.path.isdir(findings):
        row["findings"] = sorted(f for f in os.listdir(findings)
                                 if re.match(r"(crash|timeout|oom|leak|slow-unit)-", f))
    return row


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--out-dir", required=True)
    p.add_argument("--seconds", type=int, required=True, help="the time asked for per target")
    p.add_argument("--json", required=True)
    p.add_argument("--table", required=True)
    p.add_argument("targets", nargs="+")
    a = p.parse_args()
    rows = [summarise(a.out_dir, t) for t in a.targets]
    header = f"{'target':<16}{'seconds':>8}{'executions':>12}{'exec/s':>8}{'cov':>7}{'ft':>8}" \
             f"{'corpus':>8}{'findings':>10}"
    lines = [f"fuzz campaign, {a.seconds} s per target asked (libFuzzer fork mode, ASan+UBSan)",
             header]
    for r in rows:
        lines.append(f"{r['target']:<16}{r['seconds']:>8}{r['executions']:>12}{r['exec_per_s']:>8}"
                     f"{r['coverage']:>7}{r['features']:>8}{r['corpus']:>8}{len(r['findings']):>10}")
    for r in rows:  # the artifact names are in the JSON; the table gives the distinct reports
        for s in r["summaries"]:
            lines.append(f"  {r['target']}: {s}")
        if "error" in r:
            lines.append(f"  {r['target']}: {r['error']}")
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    with open(a.table, "w") as f:
        f.write(text)
    with open(a.json, "w") as f:
        json.dump({"seconds_per_target": a.seconds, "targets": rows}, f, indent=1)


if __name__ == "__main__":
    main()
