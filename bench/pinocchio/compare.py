"""The comparison of bench/pinocchio/run.sh: reads the two sides' outputs for one robot and one
build flavour and prints ns per call and the ratios Pinocchio/mmgen, appending them to a
summary file; `compare.py --summary FILE` prints the summary table over every robot.

First the cross-check: the first state's torques of mmgen's full inverse dynamics against
Pinocchio's RNEA must agree (the same robot, the same state, relative 1e-9 with a floor of
1), or the timing compares different things: exit 1 then. The first state's mass matrix
(CRBA) and forward dynamics (ABA) are checked alike.

    compare.py ROBOT FLAVOUR MMGEN.txt PINOCCHIO.txt SUMMARY.tsv
    compare.py --summary SUMMARY.tsv
"""
import sys

ROWS = [
    ("arm_torque vs RNEA", "arm_torque", "rnea"),
    ("inverse_dynamics vs RNEA", "inverse_dynamics", "rnea"),
    ("mass_matrix vs CRBA", "mass_matrix", "crba"),
    ("forward_dynamics vs ABA", "forward_dynamics", "aba"),
]
CHECKS = [("tau0", "torques"), ("h0", "mass matrix"), ("qdd0", "forward dynamics")]
TOLERANCE = 1e-9


def read(path):
    times, values, notes = {}, {}, []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 2 and parts[1] in dict(CHECKS):
                values[parts[1]] = [float(x) for x in parts[2:]]
            elif len(parts) == 4 and parts[3] == "ns":
                times[parts[1]] = float(parts[2])
            elif len(parts) >= 2 and parts[1] == "coordinates":
                notes.append(" ".join(parts[2:]))
    return times, values, notes


def compare(robot, flavour, mm_path, pin_path, summary):
    mm, mm_values, _ = read(mm_path)
    pin, pin_values, notes = read(pin_path)
    ok = True
    for key, what in CHECKS:
        a, b = mm_values.get(key), pin_values.get(key)
        if a is None or b is None or len(a) != len(b):
            print(f"  cross-check: no {what} of the first state from both sides")
            ok = False
            continue
        worst = max(abs(x - y) / max(1.0, abs(y)) for x, y in zip(a, b))
        print(f"  cross-check: first state's {what} differ by {worst:.1e} at most (relative, floor 1)")
        ok = ok and worst <= TOLERANCE
    for note in notes:
        print(f"  Pinocchio's coordinates: {note}")
    print(f"  {'(ns per call)':30} {'mmgen':>10} {'Pinocchio':>10} {'Pinocchio/mmgen':>16}")
    with open(summary, "a") as out:
        for label, ours, theirs in ROWS:
            a, b = mm[ours], pin[theirs]
            print(f"  {label:30} {a:10.1f} {b:10.1f} {b / a:16.2f}")
            out.write(f"{robot}\t{flavour}\t{label}\t{a}\t{b}\n")
    if not ok:
        print(f"error: {robot}: mmgen and Pinocchio disagree", file=sys.stderr)
        sys.exit(1)


def table(summary):
    rows, flavours = {}, []
    with open(summary) as f:
        for line in f:
            robot, flavour, label, a, b = line.rstrip("\n").split("\t")
            if flavour not in flavours:
                flavours.append(flavour)
            rows.setdefault((robot, label), {})[flavour] = (float(a), float(b))
    head = ["robot", "(ns per call)"]
    for flavour in flavours:
        head += [f"{flavour}: mmgen", "Pinocchio", "ratio"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for (robot, label), by in rows.items():
        cells = [f"`{robot}`", label]
        for flavour in flavours:
            a, b = by.get(flavour, (float("nan"), float("nan")))
            cells += [f"{a:.0f}", f"{b:.0f}", f"{b / a:.2f}"]
        print("| " + " | ".join(cells) + " |")


if sys.argv[1] == "--summary":
    table(sys.argv[2])
else:
    compare(*sys.argv[1:6])
