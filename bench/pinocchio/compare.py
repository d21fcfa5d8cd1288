"""Reads the two sides' outputs of bench/pinocchio/run.sh and prints ns per call and ratios.

Also the cross-check: the first state's torques of mmgen's full inverse dynamics against
Pinocchio's RNEA, which must agree (the same robot, the same state) or the timing compares
different things: exit 1 then.
"""
import sys


def read(path):
    times, tau = {}, None
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 2 and parts[1] == "tau0":
                tau = [float(x) for x in parts[2:]]
            elif len(parts) == 4 and parts[3] == "ns":
                times[parts[1]] = float(parts[2])
    return times, tau


mm, mm_tau = read(sys.argv[1])
pin, pin_tau = read(sys.argv[2])
worst = max(abs(a - b) / max(1.0, abs(b)) for a, b in zip(mm_tau, pin_tau))
print(f"  cross-check: first state's torques agree to {worst:.1e} (relative, floor 1)")
rows = [
    ("arm_torque (arm rows)", "arm_torque", "rnea"),
    ("inverse dynamics (all rows)", "inverse_dynamics", "rnea"),
    ("mass matrix", "mass_matrix", "crba"),
    ("forward dynamics", "forward_dynamics", "aba"),
]
print(f"  {'':30} {'mmgen':>10} {'Pinocchio':>10} {'Pinocchio/mmgen':>16}")
for label, ours, theirs in rows:
    a, b = mm[ours], pin[theirs]
    print(f"  {label:30} {a:8.1f} ns {b:8.1f} ns {b / a:16.2f}   ({theirs})")
if worst > 1e-9:
    print("error: the two models disagree", file=sys.stderr)
    sys.exit(1)
