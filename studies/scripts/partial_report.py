#!/usr/bin/env python3
"""Tables, figures and claims of the points finished so far, for a campaign still running.

    /usr/bin/python3 studies/scripts/partial_report.py [--out studies/results/partial]

For each target, the points of studies/config/campaign.yaml whose point.json exists are
aggregated into OUT/<target>.json/.csv and drawn into OUT/<target>.png (the same scripts as the
workflow), then OUT/claims.json/.md and OUT/progress.json (points done / needed per target) are
written. OUT is not a workflow output: the workflow's own results/<target>.* are made only once
every point of a target is done (Snakemake would otherwise take a partial table for finished).
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "studies"))
import campaign  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=str(ROOT / "studies" / "results" / "partial"))
    ap.add_argument("--config", default=str(ROOT / "studies" / "config" / "campaign.yaml"))
    a = ap.parse_args()
    cfg = yaml.safe_load(Path(a.config).read_text())
    camp = campaign.build(cfg)
    runs = ROOT / cfg["runs"]
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    progress = {}
    py = sys.executable
    for target, pids in camp.targets.items():
        done = [str(runs / p / "point.json") for p in pids if (runs / p / "point.json").exists()]
        progress[target] = {"done": len(done), "needed": len(pids),
                            "missing": [p for p in pids if not (runs / p / "point.json").exists()]}
        for stale in (out / f"{target}.json", out / f"{target}.csv", out / f"{target}.png"):
            stale.unlink(missing_ok=True)
        if not done:
            continue
        subprocess.run([py, str(HERE / "aggregate.py"), "--target", target, "--json",
                        str(out / f"{target}.json"), "--csv", str(out / f"{target}.csv")] + done,
                       check=True)
        subprocess.run([py, str(HERE / "figures.py"), "--target", target, "--table",
                        str(out / f"{target}.json"), "--runs", str(runs), "--png",
                        str(out / f"{target}.png")], check=True)
    (out / "progress.json").write_text(json.dumps(progress, indent=1) + "\n")
    subprocess.run([py, str(HERE / "claims.py"), "--results", str(out), "--json",
                    str(out / "claims.json"), "--md", str(out / "claims.md"), "--progress",
                    str(out / "progress.json")], check=True)
    for t, p in progress.items():
        print(f"partial_report: {t}: {p['done']} of {p['needed']} points")
    return 0


if __name__ == "__main__":
    sys.exit(main())
