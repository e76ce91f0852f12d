"""Reads the scalars of a TensorBoard event file back with TensorBoard's own reader.

For rac-train's TensorBoard test: the run's event file (written by tensorboard-rs) is loaded
with `EventAccumulator` (no TensorFlow needed: tensorboard falls back to its own stub), with no
reservoir sampling (`scalars: 0` keeps every event), and printed to stdout as one JSON object
  {tag: [[step, value], ...]}
in file order. Values are the stored f32s widened to float; a non-finite value (NaN, +-inf) is
written as null, since JSON has no such numbers.

usage: read_tensorboard.py EVENT_FILE_OR_DIR
"""

import json
import math
import sys

from tensorboard.backend.event_processing.event_accumulator import EventAccumulator


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.rstrip().splitlines()[-1].strip())
    acc = EventAccumulator(sys.argv[1], size_guidance={"scalars": 0})
    acc.Reload()
    scalars = {
        tag: [[e.step, e.value if math.isfinite(e.value) else None] for e in acc.Scalars(tag)]
        for tag in acc.Tags()["scalars"]
    }
    json.dump(scalars, sys.stdout, allow_nan=False)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
