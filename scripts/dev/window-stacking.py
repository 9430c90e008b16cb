#!/usr/bin/env python3
"""Would a second-stage classifier over manifold distances help? (a developer experiment)

Usage: scripts/dev/window-stacking.py TEST_WORK TRAIN_WORK [TRAIN_WORK ...] [-- TEST_WORK TRAIN_WORK ... ]

Each TEST_WORK and TRAIN_WORK is a folder with WORK/windows.json from
scripts/dev/window-labels.py, made with the SAME evaluation model (the test set's).
The TRAIN_WORK folders hold composite *training* scenes, rendered with
`vidx_composite_dev --set --set-seed S --scene.exclude_files <the test set's takes>`
and indexed with that model, so that nothing of the test set's motion is seen.

Per window the features are each model label's distance minus the nearest one and
the nearest distance (gated labels at 4, the distance's upper bound). A
multinomial logistic regression (scikit-learn; apt-get install python3-sklearn)
is fitted on the training windows with a ground-truth label and scored on the
test windows against the nearest-manifold label. Groups separated by `--` are
pooled into one figure. Standing windows (a rule, not the model) are left out.
"""
import json
import sys

import numpy as np
from sklearn.linear_model import LogisticRegression


def load(work, labels):
    x, y, base, pure = [], [], [], []
    for w in json.load(open(f"{work}/windows.json")):
        if w["label"] == "standing" or w["gtlabel"] not in labels:
            continue
        d = dict(w["cands"])
        f = [d.get(label, 4.0) for label in labels]
        nearest = min(f)
        x.append([v - nearest for v in f] + [nearest])
        y.append(w["gtlabel"])
        base.append(w["label"])
        pure.append(w.get("pure", False))
    return np.array(x), np.array(y), np.array(base), np.array(pure, dtype=bool)


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        sys.exit(__doc__)
    groups, current = [], []
    for a in args + ["--"]:
        if a == "--":
            if current:
                groups.append(current)
            current = []
        else:
            current.append(a)
    totals = dict(n=0, base=0, new=0, pn=0, pbase=0, pnew=0, train=0)
    for group in groups:
        test, trains = group[0], group[1:]
        labels = sorted({l for w in json.load(open(f"{test}/windows.json")) for l, _ in w["cands"]})
        parts = [load(t, labels) for t in trains]
        xt = np.vstack([p[0] for p in parts])
        yt = np.concatenate([p[1] for p in parts])
        clf = LogisticRegression(max_iter=2000, C=1.0).fit(xt, yt)
        x, y, base, pure = load(test, labels)
        pred = clf.predict(x)
        totals["n"] += len(y)
        totals["base"] += int((base == y).sum())
        totals["new"] += int((pred == y).sum())
        totals["pn"] += int(pure.sum())
        totals["pbase"] += int(((base == y) & pure).sum())
        totals["pnew"] += int(((pred == y) & pure).sum())
        totals["train"] += len(yt)
        print(f"{test}: windows right {np.mean(base == y):.3f} (nearest manifold) -> {np.mean(pred == y):.3f} (stacked)")
    print(f"pooled over {len(groups)} test sets ({totals['n']} windows, {totals['train']} training windows): "
          f"{totals['base'] / totals['n']:.3f} -> {totals['new'] / totals['n']:.3f}; inside one segment "
          f"{totals['pbase'] / max(totals['pn'], 1):.3f} -> {totals['pnew'] / max(totals['pn'], 1):.3f}")


if __name__ == "__main__":
    main()
