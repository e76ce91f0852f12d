"""The learning phase's speed of a rac-train run, as one JSON line.

perf/sps in RUN_DIR/perf.csv is the mean speed since the start, logged every 1000 steps: the
learning phase's speed is (T - WARMUP) / (elapsed(T) - elapsed(WARMUP)) with
elapsed(t) = t / sps(t).
    python benches/learning_sps.py RUN_DIR/perf.csv WARMUP IMPL
"""
import csv
import json
import sys

path, warmup, impl = sys.argv[1], int(sys.argv[2]), sys.argv[3]
sps = {int(r["step"]): float(r["value"]) for r in csv.DictReader(open(path)) if r["tag"] == "perf/sps"}
end = max(sps)
elapsed = (end / sps[end]) - (warmup / sps[warmup])
print(json.dumps({"impl": impl, "steps": end - warmup, "seconds": elapsed,
                  "steps_per_s": (end - warmup) / elapsed}))
