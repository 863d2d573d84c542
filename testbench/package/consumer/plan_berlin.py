"""The installed Python module as a user meets it (testbench/package/check_package.cmake): plans
MovingAI scenarios of the shipped street map and checks each path against the map read here from
its text: it starts at the start, ends in the goal cell, stays in free cells and moves less than
a cell per step.

    PYTHONPATH=<prefix>/lib/python3/dist-packages python3 plan_berlin.py MAP SCEN COUNT
"""
import math
import sys

import hfgrid


def read_text_map(path):
    with open(path) as f:
        lines = f.read().split("\n")
    start = lines.index("map") + 1
    return [row for row in lines[start:] if row]


def main():
    map_path, scen_path, count = sys.argv[1], sys.argv[2], int(sys.argv[3])
    rows = read_text_map(map_path)
    free = lambda x, y: 0 <= y < len(rows) and 0 <= x < len(rows[y]) and rows[y][x] in ".GS"
    with open(scen_path) as f:
        scen = [line.split("\t") for line in f.read().split("\n")[1:] if line]
    m = hfgrid.load_map(map_path)
    bad = 0
    for s in scen[:count]:
        start, goal = (int(s[4]), int(s[5])), (int(s[6]), int(s[7]))
        r = hfgrid.Planner(m, [goal]).plan(start)
        path = r.path
        why = []
        if not r.reached:
            why.append("not reached: " + r.reason)
        else:
            if tuple(path[0]) != start:
                why.append("does not start at the start")
            if (round(path[-1][0]), round(path[-1][1])) != goal:
                why.append("does not end in the goal cell")
            if any(not free(round(x), round(y)) for x, y in path):
                why.append("a point in a blocked cell")
            if any(math.hypot(*(path[i] - path[i - 1])) > 1.0 for i in range(1, len(path))):
                why.append("a step longer than a cell")
        if why:
            print("scenario", start, goal, ":", "; ".join(why), file=sys.stderr)
            bad += 1
    print(f"plan_berlin.py: {min(count, len(scen))} scenarios, {bad} failed checks")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
