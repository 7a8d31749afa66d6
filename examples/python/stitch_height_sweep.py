#!/usr/bin/env python3
"""A stitch-height sweep of the paper's hemisphere with the Python module: rows, warp lengths and the
machine time per height, as a plot when matplotlib is installed, else as a table.

    PYTHONPATH=build/python python3 examples/python/stitch_height_sweep.py [RECIPE] [--plot OUT.png]
"""
import argparse
from pathlib import Path

import weave

HERE = Path(__file__).resolve().parent


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("recipe", nargs="?", default=str(HERE.parent / "table1" / "hemisphere_72.weave"))
    ap.add_argument("--heights", type=float, nargs="+", default=[0.8, 1.0, 1.04, 1.2, 1.5, 2.0])
    ap.add_argument("--plot", help="write the plot here (needs matplotlib)")
    args = ap.parse_args()

    rows = []
    for h in args.heights:
        [job] = weave.compile(args.recipe, stitch_height_mm=h)
        run = weave.run(job.wcode)  # the simulator's dry run of the same W-code
        lengths = job.warp_lengths_mm
        rows.append((h, job.weaving_map.shape[0], lengths.max(), lengths.mean(), run["estimated_minutes"]))

    print(f"{'height mm':>9} {'rows':>5} {'longest warp mm':>15} {'mean warp mm':>12} {'minutes':>8}")
    for h, n, longest, mean, minutes in rows:
        print(f"{h:9.2f} {n:5d} {longest:15.1f} {mean:12.1f} {minutes:8.1f}")

    if args.plot:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib is not installed: no plot (apt install python3-matplotlib)")
            return
        fig, ax = plt.subplots()
        ax.plot([r[0] for r in rows], [r[1] for r in rows], marker="o")
        ax.set_xlabel("stitch height (mm)")
        ax.set_ylabel("weft rows")
        ax.twinx().plot([r[0] for r in rows], [r[4] for r in rows], marker="s", color="tab:red")
        fig.savefig(args.plot, dpi=120)
        print(f"plot: {args.plot}")


if __name__ == "__main__":
    main()
