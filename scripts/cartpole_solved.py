"""For each CartPole run under the given folders: the first step whose greedy evaluation reached
475 ("solved"; rac's learning runs stop there with --stop-return 475), the best evaluation and
the last step evaluated. Reads only eval.csv (`step,mean_return,std_return`), so it works for
rac's runs and the reference's alike (docs/results.md, "The discrete agent on CartPole").

    python3 scripts/cartpole_solved.py results/discrete-cartpole/*/*
"""
import csv
import glob
import os
import sys

GOAL = 475.0


def main(roots):
    if not roots:
        sys.exit("usage: python3 scripts/cartpole_solved.py RUNS_FOLDER...")
    for root in roots:
        runs = sorted(glob.glob(os.path.join(root, "**", "eval.csv"), recursive=True))
        by_setting = {}
        for path in runs:
            rows = list(csv.reader(open(path)))[1:]
            if not rows:
                continue
            steps = [int(r[0]) for r in rows]
            returns = [float(r[1]) for r in rows]
            solved = next((t for t, r in zip(steps, returns) if r >= GOAL), None)
            run = os.path.basename(os.path.dirname(path))
            by_setting.setdefault(root, []).append((run, solved, max(returns), steps[-1]))
        for setting, rows in by_setting.items():
            n_solved = sum(1 for _, s, _, _ in rows if s is not None)
            print(f"{setting}: {n_solved}/{len(rows)} solved")
            for run, solved, best, last in rows:
                at = f"solved at {solved}" if solved is not None else "not solved"
                print(f"  {run:32s} {at:18s} best {best:6.1f}  evaluated to step {last}")


if __name__ == "__main__":
    main(sys.argv[1:])
